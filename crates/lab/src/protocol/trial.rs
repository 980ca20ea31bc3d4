//! One shooting trial, Steps 1 to 5 of the paper, on the simulator.
//!
//! Step 1: with everyone at rest, the policy sees a camera frame and picks theta_s; the
//! attacker lines up behind the ball on that line (rotating its start about the ball by
//! theta_s, under a centimetre) and drives through the ball at top speed, braking once it
//! has touched it, as a MiroSot robot shoots. Step 2: while the ball is more than 1 m from
//! the goal centre, the defenders turn in place to face it. Step 3: when it comes within
//! 1 m (the referee's true distance) the features are recorded and each defender turns by
//! its random A. Step 4: each defender drives to the best reachable point of the ball's
//! path predicted from the camera. Step 5: success when the whole ball is in the goal;
//! failure when a defender touches it, it hits a wall outside the posts, stops, or time runs
//! out. Robots steer by the camera (noisy, sometimes missing frames); the referee judges
//! by the true state.

use hymas_geom::heading_to;
use hymas_geom::{distance, norm};
use hymas_sim::{
    League, Lineup, PlayerId, Pose, RefereeEvent, RobotType, Side, SimConfig, Team, VisionFrame,
    WheelCommand, World, WorldState,
};
use hymas_team::action::DriveLimits;
use hymas_team::perception::{BallTracker, intercept_point};
use rand::RngExt;
use serde::{Deserialize, Serialize};

use crate::error::{LabError, Result};
use crate::protocol::{Purpose, Scenario, ShootConfig, Split, stream};

const ATTACKER: PlayerId = PlayerId {
    team: Team::Blue,
    number: 0,
};
const DEFENDERS: [PlayerId; 2] = [
    PlayerId {
        team: Team::Yellow,
        number: 0,
    },
    PlayerId {
        team: Team::Yellow,
        number: 1,
    },
];
const DEFENDER_TYPE: &str = "shoot-defender";
/// How many lost frames Step 1 waits through before giving up.
const FRAME_WAIT: usize = 120;
/// A ball this close to a wall (m) has hit it.
const WALL_CONTACT: f64 = 0.003;
/// The ball is judged stopped only after this long in flight (s).
const STOP_GRACE: f64 = 0.2;

/// What the policy sees at Step 1, all from the camera frame.
use hymas_team::shooting::{ShotFeatures, ShotSituation, shot_heading};

/// Where the camera saw the ball and the defenders at Step 1.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SeenAtStep1 {
    /// The ball (m).
    pub ball: [f64; 2],
    /// The defenders, defender 1 first.
    pub defenders: [Pose; 2],
}

/// Why a trial ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Reason {
    /// The whole ball entered the goal.
    Goal,
    /// Defender 1 touched the ball.
    InterceptedBy1,
    /// Defender 2 touched the ball.
    InterceptedBy2,
    /// The ball hit a wall outside the goal, or a post turned it back.
    Missed,
    /// The ball stopped on the field.
    Stopped,
    /// Time ran out.
    TimeUp,
}

impl Reason {
    /// How the shot ended, for the success model: defender 1 is the situation's first.
    pub fn end(self) -> hymas_team::shooting::ShotEnd {
        use hymas_team::shooting::ShotEnd;
        match self {
            Reason::Goal => ShotEnd::Goal,
            Reason::InterceptedBy1 => ShotEnd::Intercepted(Some(0)),
            Reason::InterceptedBy2 => ShotEnd::Intercepted(Some(1)),
            Reason::Missed => ShotEnd::Missed,
            Reason::Stopped | Reason::TimeUp => ShotEnd::Failed,
        }
    }

    /// The reason's stored name.
    pub fn name(self) -> &'static str {
        match self {
            Reason::Goal => "goal",
            Reason::InterceptedBy1 => "intercepted_by_1",
            Reason::InterceptedBy2 => "intercepted_by_2",
            Reason::Missed => "missed",
            Reason::Stopped => "stopped",
            Reason::TimeUp => "time_up",
        }
    }

    /// The reason called `name`, as stored.
    pub fn from_name(name: &str) -> Option<Self> {
        [
            Reason::Goal,
            Reason::InterceptedBy1,
            Reason::InterceptedBy2,
            Reason::Missed,
            Reason::Stopped,
            Reason::TimeUp,
        ]
        .into_iter()
        .find(|r| r.name() == name)
    }
}

/// A defender's stage of the protocol.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DefenderPhase {
    /// Step 2: facing the ball.
    Facing,
    /// Step 3: turning by A.
    Turning,
    /// Step 4: intercepting.
    Intercepting,
}

/// The true state at one control step, for replays and tests.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TraceFrame {
    /// Simulated time (s).
    pub time: f64,
    /// The ball's centre (m).
    pub ball: [f64; 2],
    /// The attacker.
    pub attacker: Pose,
    /// The two defenders.
    pub defenders: [Pose; 2],
    /// Each defender's stage.
    pub phases: [DefenderPhase; 2],
}

/// Everything a trial produced.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrialRecord {
    /// The trial's split.
    pub split: Split,
    /// Its index in the split.
    pub index: u64,
    /// The shot angle chosen at Step 1 (rad).
    pub theta_s: f64,
    /// The features the policy saw at Step 1.
    pub step1: ShotFeatures,
    /// The goal mouth the policy saw at Step 1: the shot angles of the two inset posts.
    pub mouth: [f64; 2],
    /// The positions and headings the policy saw at Step 1; `None` in trials stored before
    /// hymas kept them (database schema 1).
    pub seen: Option<SeenAtStep1>,
    /// The features recorded at Step 3 (true positions); `None` if the ball never came
    /// within the trigger distance.
    pub step3: Option<ShotFeatures>,
    /// The defenders' turn angles A (rad).
    pub turns: [f64; 2],
    /// Whether the ball went in.
    pub success: bool,
    /// Why the trial ended.
    pub reason: Reason,
    /// Simulated seconds from the shot to the end.
    pub duration: f64,
    /// The step-by-step true state, when asked for.
    pub trace: Option<Vec<TraceFrame>>,
    /// The referee's events, when a trace was asked for.
    pub events: Option<Vec<RefereeEvent>>,
}

impl TrialRecord {
    /// What the policy saw at Step 1, if the record keeps the positions.
    pub fn view(&self) -> Option<ShotSituation> {
        self.seen.map(|seen| ShotSituation {
            ball: seen.ball,
            defenders: seen.defenders,
            features: self.step1,
            mouth: (self.mouth[0], self.mouth[1]),
        })
    }
}

/// The world a shooting trial is played in, prepared once for many trials.
#[derive(Debug, Clone)]
pub struct ShootArena {
    sim: SimConfig,
    shoot: ShootConfig,
    lineup: Lineup,
    shot_speed: f64,
}

impl ShootArena {
    /// Checks both configs and prepares the defenders' robot type.
    pub fn new(sim: &SimConfig, shoot: &ShootConfig) -> Result<Self> {
        shoot.check()?;
        sim.check().map_err(hymas_sim::SimError::from)?;
        let mut sim = sim.clone();
        let standard = sim.robot_type(RobotType::STANDARD)?.clone();
        sim.robot_types
            .insert(DEFENDER_TYPE.to_owned(), shoot.defender_type(&standard));
        sim.referee.time_limit = None;
        let lineup = Lineup {
            blue: vec![RobotType::STANDARD.to_owned()],
            yellow: vec![DEFENDER_TYPE.to_owned(); 2],
        };
        let shot_speed = measure_shot_speed(&sim, shoot)?;
        Ok(Self {
            sim,
            shoot: shoot.clone(),
            lineup,
            shot_speed,
        })
    }

    /// The ball's speed just after a shot on an empty field (m/s), measured once.
    pub fn shot_speed(&self) -> f64 {
        self.shot_speed
    }

    /// The defenders' robot type.
    pub fn defender_type(&self) -> RobotType {
        self.sim.robot_types[DEFENDER_TYPE].clone()
    }

    /// The protocol's parameters.
    pub fn shoot_config(&self) -> &ShootConfig {
        &self.shoot
    }

    /// The simulator's parameters, with the defenders' type added.
    pub fn sim_config(&self) -> &SimConfig {
        &self.sim
    }

    /// The field trials are played on.
    pub fn field(&self) -> &hymas_sim::FieldGeometry {
        &self.sim.middle.field
    }

    /// What the protocol's physics is in this arena, for the gap rule and rbf-success.
    pub fn physics(&self) -> hymas_team::shooting::ShotPhysics {
        let sim = self.sim_config();
        let shoot = self.shoot_config();
        let defender = self.defender_type();
        hymas_team::shooting::ShotPhysics {
            shot_speed: self.shot_speed(),
            deceleration: sim.ball.rolling_deceleration,
            reach: defender.size / 2.0 + sim.ball.radius,
            trigger: shoot.trigger_distance,
            max_turn: shoot.max_turn,
            defender: hymas_team::action::DriveLimits::of(&defender),
            field: self.field().clone(),
            faces_ball: true,
        }
    }

    /// The scenario of trial `index` of `split` under `seed`.
    pub fn scenario(&self, seed: u64, split: Split, index: u64) -> Result<Scenario> {
        let size = self.sim.robot_type(RobotType::STANDARD)?.size;
        Scenario::draw(
            &self.shoot,
            self.field(),
            size,
            self.sim.ball.radius,
            seed,
            split,
            index,
        )
    }

    /// Plays trial `index` of `split` under `seed`, the shot angle chosen by `decide` from
    /// what the camera shows at Step 1. With `trace`, every step's true state is kept.
    pub fn run(
        &self,
        seed: u64,
        split: Split,
        index: u64,
        decide: impl FnOnce(&ShotSituation) -> f64,
        trace: bool,
    ) -> Result<TrialRecord> {
        let mut at = self.step1(seed, split, index)?;
        self.play_from(&mut at, (split, index), decide, trace)
    }

    /// Plays trial `index` of `split` under `seed` once for each of `policies` shot
    /// angles, `decide(k, view)` choosing the `k`-th: the records [`run`](Self::run) gives
    /// one by one, bit for bit, with the world set up to Step 1 once, saved and restored
    /// for each.
    pub fn run_each(
        &self,
        (seed, split, index): (u64, Split, u64),
        policies: usize,
        decide: impl Fn(usize, &ShotSituation) -> f64,
    ) -> Result<Vec<TrialRecord>> {
        let mut at = self.step1(seed, split, index)?;
        // One policy plays the world as set up; only more need it saved.
        let saved = (policies > 1).then(|| at.world.snapshot());
        (0..policies)
            .map(|k| {
                if let (true, Some(saved)) = (k > 0, &saved) {
                    at.world.restore(saved);
                }
                self.play_from(&mut at, (split, index), |view| decide(k, view), false)
            })
            .collect()
    }

    /// Plays the trial set up in `at` on from Step 1.
    fn play_from(
        &self,
        at: &mut Step1,
        (split, index): (Split, u64),
        decide: impl FnOnce(&ShotSituation) -> f64,
        trace: bool,
    ) -> Result<TrialRecord> {
        let field = self.field().clone();
        let radius = self.sim.ball.radius;
        let chosen = decide(&at.view);
        if !chosen.is_finite() {
            return Err(LabError::NotAnAngle(chosen));
        }
        // Not clamped to the mouth: a policy that aims outside it misses.
        let theta_s = chosen;
        let heading = shot_heading(&field, at.scenario.ball, theta_s);
        let attacker_type = at.world.robot_type(ATTACKER)?.clone();
        let behind = attacker_type.size / 2.0 + radius + self.shoot.ball_gap;
        let start = Pose::new(
            at.scenario.ball[0] - behind * heading.cos(),
            at.scenario.ball[1] - behind * heading.sin(),
            heading,
        );
        at.world.place_robot(ATTACKER, start)?;
        let speed = attacker_type.max_wheel_speed;
        at.world.set_robot_velocity(
            ATTACKER,
            [speed * heading.cos(), speed * heading.sin()],
            0.0,
        )?;

        let mut run = Run {
            arena: self,
            attacker: DriveLimits::of(&attacker_type),
            defender: DriveLimits::of(at.world.robot_type(DEFENDERS[0])?),
            heading,
            shot_time: at.world.time(),
            tracker: BallTracker::default(),
            seen: at.frame.clone(),
            kicked: false,
            phases: [DefenderPhase::Facing; 2],
            turn_targets: [0.0; 2],
            turn_started: 0.0,
            step3: None,
            trace: trace.then(Vec::new),
            events: trace.then(Vec::new),
        };
        run.tracker.observe(run.seen.time, run.seen.ball);
        let (reason, duration) = run.play(&mut at.world, &at.scenario)?;
        Ok(TrialRecord {
            split,
            index,
            theta_s,
            step1: at.view.features,
            mouth: [at.view.mouth.0, at.view.mouth.1],
            seen: Some(SeenAtStep1 {
                ball: at.view.ball,
                defenders: at.view.defenders,
            }),
            step3: run.step3,
            turns: at.scenario.turns,
            success: reason == Reason::Goal,
            reason,
            duration,
            trace: run.trace,
            events: run.events,
        })
    }

    /// What the attacker sees at Step 1 of trial `index` of `split` under `seed`, when it
    /// chooses its angle: the situation [`run`](Self::run) passes to its `decide`.
    pub fn situation(&self, seed: u64, split: Split, index: u64) -> Result<ShotSituation> {
        Ok(self.step1(seed, split, index)?.view)
    }

    /// [`situation`](Self::situation), and the world's true state then.
    pub fn situation_and_state(
        &self,
        seed: u64,
        split: Split,
        index: u64,
    ) -> Result<(ShotSituation, WorldState)> {
        let at = self.step1(seed, split, index)?;
        Ok((at.view, at.world.state()))
    }

    /// Trial `index`'s world set up and played to Step 1: its scenario, the world, the
    /// first camera frame and what the attacker sees in it.
    fn step1(&self, seed: u64, split: Split, index: u64) -> Result<Step1> {
        let scenario = self.scenario(seed, split, index)?;
        let world_seed = stream(seed, split, index, Purpose::Vision).random::<u64>();
        let mut world = World::new(&self.sim, League::Middle, &self.lineup, world_seed)?;
        world.place_ball(scenario.ball, [0.0, 0.0])?;
        world.place_robot(ATTACKER, scenario.attacker)?;
        for (id, pose) in DEFENDERS.into_iter().zip(scenario.defenders) {
            world.place_robot(id, pose)?;
        }
        let frame = wait_for_frame(&mut world)?;
        let view = self.view(&frame, self.sim.ball.radius);
        Ok(Step1 {
            scenario,
            world,
            frame,
            view,
        })
    }

    fn view(&self, frame: &VisionFrame, radius: f64) -> ShotSituation {
        let seen = |id: PlayerId| {
            frame
                .robots
                .iter()
                .find(|r| r.id == id)
                .map(|r| r.pose)
                .unwrap_or_default()
        };
        let defenders = [seen(DEFENDERS[0]), seen(DEFENDERS[1])];
        ShotSituation::seen(self.field(), frame.ball, defenders, radius)
    }
}

/// A trial's world set up and played to Step 1: its scenario, the world, the first camera
/// frame and what the attacker sees in it.
struct Step1 {
    scenario: Scenario,
    world: World,
    frame: VisionFrame,
    view: ShotSituation,
}

/// Shoots once on an empty field with an exact camera and reads the ball's speed a few
/// steps after the impact.
fn measure_shot_speed(sim: &SimConfig, shoot: &ShootConfig) -> Result<f64> {
    let mut exact = sim.clone();
    exact.vision.enabled = false;
    let lineup = Lineup {
        blue: vec![RobotType::STANDARD.to_owned()],
        yellow: vec![],
    };
    let mut world = World::new(&exact, League::Middle, &lineup, 0)?;
    let robot = world.robot_type(ATTACKER)?.clone();
    let ball = [-0.5, 0.0];
    let behind = robot.size / 2.0 + exact.ball.radius + shoot.ball_gap;
    world.place_ball(ball, [0.0, 0.0])?;
    world.place_robot(ATTACKER, Pose::new(ball[0] - behind, 0.0, 0.0))?;
    world.set_robot_velocity(ATTACKER, [robot.max_wheel_speed, 0.0], 0.0)?;
    let mut command = WheelCommand::new(robot.max_wheel_speed, robot.max_wheel_speed);
    let mut after_impact = None;
    for _ in 0..120 {
        let output = world.step(&[(ATTACKER, command)])?;
        if output
            .events
            .iter()
            .any(|e| matches!(e, RefereeEvent::BallTouched { .. }))
        {
            command = WheelCommand::STOP;
            after_impact.get_or_insert(0);
        }
        if let Some(steps) = &mut after_impact {
            *steps += 1;
            if *steps == 3 {
                let v = output.state.ball.velocity;
                return Ok(norm(v));
            }
        }
    }
    Err(LabError::Protocol(
        "the attacker never reached the ball when measuring the shot speed".into(),
    ))
}

fn wait_for_frame(world: &mut World) -> Result<VisionFrame> {
    for _ in 0..FRAME_WAIT {
        if let Some(frame) = world.step(&[])?.vision {
            return Ok(frame);
        }
    }
    Err(LabError::Protocol(format!(
        "no camera frame in {FRAME_WAIT} steps: sim.vision.drop_probability must be below 1"
    )))
}

/// The state of one trial after the shot.
struct Run<'a> {
    arena: &'a ShootArena,
    attacker: DriveLimits,
    defender: DriveLimits,
    heading: f64,
    shot_time: f64,
    tracker: BallTracker,
    seen: VisionFrame,
    kicked: bool,
    phases: [DefenderPhase; 2],
    turn_targets: [f64; 2],
    turn_started: f64,
    step3: Option<ShotFeatures>,
    trace: Option<Vec<TraceFrame>>,
    events: Option<Vec<RefereeEvent>>,
}

impl Run<'_> {
    fn play(&mut self, world: &mut World, scenario: &Scenario) -> Result<(Reason, f64)> {
        let shoot = &self.arena.shoot;
        let field = self.arena.field().clone();
        let radius = self.arena.sim.ball.radius;
        let goal = field.goal_center(Side::Right);
        let deceleration = self.arena.sim.ball.rolling_deceleration;
        let reach = self.arena.sim.robot_types[DEFENDER_TYPE].size / 2.0 + radius;
        loop {
            let commands = self.commands(&field, deceleration, reach);
            let output = world.step(&commands)?;
            let state = output.state;
            if let Some(frame) = output.vision {
                self.tracker.observe(frame.time, frame.ball);
                self.seen = frame;
            }
            let elapsed = state.time - self.shot_time;
            self.record(&state);
            if let Some(events) = &mut self.events {
                events.extend(output.events.iter().copied());
            }
            for event in &output.events {
                match *event {
                    RefereeEvent::Goal { .. } => return Ok((Reason::Goal, elapsed)),
                    RefereeEvent::BallTouched { robot, .. } if robot == DEFENDERS[0] => {
                        return Ok((Reason::InterceptedBy1, elapsed));
                    }
                    RefereeEvent::BallTouched { robot, .. } if robot == DEFENDERS[1] => {
                        return Ok((Reason::InterceptedBy2, elapsed));
                    }
                    RefereeEvent::BallTouched { robot, .. } if robot == ATTACKER => {
                        self.kicked = true;
                    }
                    _ => {}
                }
            }
            let ball = state.ball.position;
            let (hl, hw) = (field.length / 2.0, field.width / 2.0);
            let at_end_wall = ball[0].abs() >= hl - radius - WALL_CONTACT
                && ball[1].abs() >= field.goal_width / 2.0;
            let at_side_wall = ball[1].abs() >= hw - radius - WALL_CONTACT;
            if at_end_wall || at_side_wall {
                return Ok((Reason::Missed, elapsed));
            }
            if self.kicked && state.ball.velocity[0] < 0.0 {
                // Turned back by a post or a wall: it can no longer go in.
                return Ok((Reason::Missed, elapsed));
            }
            let speed = norm(state.ball.velocity);
            if elapsed >= STOP_GRACE && speed < shoot.stop_speed {
                return Ok((Reason::Stopped, elapsed));
            }
            if elapsed >= shoot.time_limit {
                return Ok((Reason::TimeUp, elapsed));
            }
            let to_goal = distance(goal, ball);
            if self.step3.is_none() && to_goal <= shoot.trigger_distance {
                self.step3 = Some(ShotFeatures::measure(
                    &field,
                    ball,
                    [
                        defender_pose(&state, 0).position(),
                        defender_pose(&state, 1).position(),
                    ],
                ));
                for (k, id) in DEFENDERS.into_iter().enumerate() {
                    self.turn_targets[k] = self.seen_pose(id).theta + scenario.turns[k];
                }
                self.phases = [DefenderPhase::Turning; 2];
                self.turn_started = state.time;
            }
        }
    }

    fn commands(
        &mut self,
        field: &hymas_sim::FieldGeometry,
        deceleration: f64,
        reach: f64,
    ) -> Vec<(PlayerId, WheelCommand)> {
        let attacker = if self.kicked {
            WheelCommand::STOP
        } else {
            let top = self.attacker.max_wheel_speed;
            self.attacker
                .hold_heading(self.seen_pose(ATTACKER), self.heading, top)
        };
        let mut commands = vec![(ATTACKER, attacker)];
        let path = self.tracker.path(deceleration);
        for (k, id) in DEFENDERS.into_iter().enumerate() {
            let pose = self.seen_pose(id);
            if self.phases[k] == DefenderPhase::Turning {
                let error = hymas_sim::wrap_angle(self.turn_targets[k] - pose.theta);
                let late = self.seen.time - self.turn_started >= self.arena.shoot.turn_timeout;
                if error.abs() <= self.arena.shoot.turn_tolerance || late {
                    self.phases[k] = DefenderPhase::Intercepting;
                }
            }
            let command = match (self.phases[k], path) {
                (DefenderPhase::Facing, _) | (_, None) => self
                    .defender
                    .turn_in_place(pose, heading_to(pose.position(), self.seen.ball)),
                (DefenderPhase::Turning, _) => {
                    self.defender.turn_in_place(pose, self.turn_targets[k])
                }
                (DefenderPhase::Intercepting, Some(path)) => {
                    let horizon = path
                        .time_to_x(field.length / 2.0)
                        .unwrap_or(path.stop_time())
                        .min(self.arena.shoot.time_limit);
                    let target = intercept_point(pose, &path, reach, horizon, &self.defender);
                    self.defender.go_to(pose, target.point)
                }
            };
            commands.push((id, command));
        }
        commands
    }

    fn seen_pose(&self, id: PlayerId) -> Pose {
        self.seen
            .robots
            .iter()
            .find(|r| r.id == id)
            .map(|r| r.pose)
            .unwrap_or_default()
    }

    fn record(&mut self, state: &WorldState) {
        if let Some(trace) = &mut self.trace {
            let attacker = state.robot(ATTACKER).map(|r| r.pose).unwrap_or_default();
            trace.push(TraceFrame {
                time: state.time,
                ball: state.ball.position,
                attacker,
                defenders: [defender_pose(state, 0), defender_pose(state, 1)],
                phases: self.phases,
            });
        }
    }
}

fn defender_pose(state: &WorldState, k: usize) -> Pose {
    state
        .robot(DEFENDERS[k])
        .map(|r| r.pose)
        .unwrap_or_default()
}
