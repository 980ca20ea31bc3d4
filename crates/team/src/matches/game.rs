//! The match loop: two sides on the simulator, kick-offs after goals, two halves, the
//! timetable of breakdowns and joins, and the statistics of the report.

use std::collections::BTreeMap;
use std::sync::{Arc, RwLock};

use hymas_geom::norm;
use hymas_sim::{
    Annotations, Fault, Lineup, PlayerId, Pose, REPLAY_FORMAT_VERSION, RefereeEvent, ReplayFrame,
    ReplayHeader, Side, SimConfig, StepOutput, Team, World, WorldState, kickoff_pose,
};

use crate::action::DriveLimits;
use crate::error::{Result, parameter};
use crate::learning::{DecidedShot, Explore, ShotBook, ShotLog, ShotOutcome};
use crate::master::Role;
use crate::matches::hymas_side::HymasSide;
use crate::matches::report::{MatchReport, SideReport};
use crate::matches::schedule::Schedule;
use crate::matches::setup::{
    MatchSetup, TeamKind, ValidTeamConfig, match_lineup, match_sim_config,
};
use crate::matches::side::{
    BlueKnowledge, ExternalSide, LearningStart, MatchSide, SideContext, SideInput, external_refused,
};
use crate::matches::simple_side::SimpleSide;
use crate::perception::{GameView, Mate, SharedView, WorldModel};
use crate::shooting::ShotDecision;

/// One side as the match keeps it: who plays it, what it sees, and what it scored.
struct SideSlot {
    team: Team,
    kind: TeamKind,
    view: SharedView,
    play: Box<dyn MatchSide>,
    limits: BTreeMap<u8, DriveLimits>,
    goals: u32,
    shots: u32,
    shot_armed: bool,
    failed: Vec<u8>,
    /// Its robots' shooting decisions, as the sides take them ...
    shot_log: ShotLog,
    /// ... each robot's latest, with when it was taken ...
    decided: BTreeMap<u8, (f64, DecidedShot)>,
    /// ... and the shots they committed to.
    book: ShotBook,
}

/// A match in progress.
pub struct Match {
    setup: MatchSetup,
    world: World,
    model: WorldModel,
    sides: [SideSlot; 2],
    cycle: u64,
    cycles: u64,
    dt: f64,
    last_touch: Option<Team>,
    possession: [u64; 2],
    goals: Vec<(f64, Team)>,
    half_time_done: bool,
    lineup: Lineup,
    notes: Vec<String>,
    join_type: String,
    schedule: Schedule,
    ball_radius: f64,
    shot_timeout: f64,
}

fn side_index(team: Team) -> usize {
    match team {
        Team::Blue => 0,
        Team::Yellow => 1,
    }
}

impl Match {
    /// Sets up a match; `shot` is the attackers' shooting decision.
    pub fn new(
        sim: &SimConfig,
        team: &ValidTeamConfig,
        setup: &MatchSetup,
        shot: Arc<dyn ShotDecision>,
    ) -> Result<Self> {
        Self::build(sim, team, setup, shot, None, None, None)
    }

    /// [`Match::new`] with blue playing by `blue`, its own knowledge, when given.
    pub fn with_blue(
        sim: &SimConfig,
        team: &ValidTeamConfig,
        setup: &MatchSetup,
        shot: Arc<dyn ShotDecision>,
        blue: Option<&BlueKnowledge>,
    ) -> Result<Self> {
        Self::build(sim, team, setup, shot, None, None, blue)
    }

    /// Sets up a match in which `colour`, whose kind in `setup` is
    /// [`TeamKind::External`], is played by the side `external` builds from its context:
    /// code outside hymas (a Python object), which then plays through the match's loop
    /// like any side.
    pub fn with_external(
        sim: &SimConfig,
        team: &ValidTeamConfig,
        setup: &MatchSetup,
        shot: Arc<dyn ShotDecision>,
        (colour, external): (Team, ExternalSide<'_>),
    ) -> Result<Self> {
        let kind = match colour {
            Team::Blue => setup.blue,
            Team::Yellow => setup.yellow,
        };
        if kind != TeamKind::External {
            return Err(parameter(
                &colour.to_string(),
                format!("{colour} is {kind} in the setup; an external side needs external"),
            ));
        }
        Self::build(sim, team, setup, shot, None, Some((colour, external)), None)
    }

    /// Sets up a match in which blue, a hymas side, learns to shoot while it plays,
    /// starting from `start` and from `shot` until it has a model of its own.
    pub fn learning(
        sim: &SimConfig,
        team: &ValidTeamConfig,
        setup: &MatchSetup,
        shot: Arc<dyn ShotDecision>,
        start: &LearningStart,
    ) -> Result<Self> {
        if setup.blue != TeamKind::Hymas {
            return Err(parameter(
                "blue",
                format!("a {} side does not learn; blue must be hymas", setup.blue),
            ));
        }
        Self::build(sim, team, setup, shot, Some(start), None, None)
    }

    fn build(
        sim: &SimConfig,
        team: &ValidTeamConfig,
        setup: &MatchSetup,
        shot: Arc<dyn ShotDecision>,
        learning: Option<&LearningStart>,
        external: Option<(Team, ExternalSide<'_>)>,
        blue: Option<&BlueKnowledge>,
    ) -> Result<Self> {
        setup.check()?;
        setup.check_joins(team)?;
        let sim = match_sim_config(sim, team, setup);
        let lineup = match_lineup(team, setup);
        sim.robot_type(&team.join_type).map_err(|_| {
            parameter(
                "team.join_type",
                format!("unknown robot type \"{}\"", team.join_type),
            )
        })?;
        let world = World::new(&sim, setup.league, &lineup, setup.seed)?;
        let mut filter = team.filter;
        filter.rolling_deceleration = sim.ball.rolling_deceleration;
        let dt = sim.control_dt();
        let (mut blue_external, mut yellow_external) = match external {
            Some((Team::Blue, make)) => (Some(make), None),
            Some((Team::Yellow, make)) => (None, Some(make)),
            None => (None, None),
        };
        let mut make_side = |colour: Team, kind: TeamKind| {
            let (team, shot) = match blue.filter(|_| colour == Team::Blue) {
                Some(own) => (&own.team, &own.shot),
                None => (team, &shot),
            };
            let learning = learning.filter(|_| colour == Team::Blue);
            let shooting = learning.filter(|_| team.learning.shots);
            let shot_log = shooting.map_or_else(ShotLog::default, |start| {
                let explore = Explore {
                    schedule: team.learning.exploration,
                    seed: start.seed,
                };
                ShotLog::exploring(explore, start.experience.len() as u64)
            });
            let view = GameView::new(
                world.field().clone(),
                sim.ball.radius,
                colour,
                world.defended_side(colour),
            );
            let context = SideContext {
                world: &world,
                team,
                setup,
                colour,
                dt,
                view: Arc::new(RwLock::new(view)),
                shot: shot.clone(),
                shot_log,
                learning,
            };
            let external = match colour {
                Team::Blue => blue_external.take(),
                Team::Yellow => yellow_external.take(),
            };
            Self::side(&context, kind, external)
        };
        let sides = [
            make_side(Team::Blue, setup.blue)?,
            make_side(Team::Yellow, setup.yellow)?,
        ];
        Ok(Self {
            setup: setup.clone(),
            model: WorldModel::new(filter),
            world,
            sides,
            cycle: 0,
            cycles: (setup.minutes * 60.0 / dt).round() as u64,
            dt,
            last_touch: None,
            possession: [0, 0],
            goals: Vec::new(),
            half_time_done: false,
            lineup,
            notes: Vec::new(),
            join_type: team.join_type.clone(),
            schedule: Schedule::new(setup.failures.clone(), setup.joins.clone()),
            ball_radius: sim.ball.radius,
            shot_timeout: team.shot_timeout,
        })
    }

    /// The side of `context.colour`, played by `kind` (built by `external` when external).
    fn side(
        context: &SideContext<'_>,
        kind: TeamKind,
        external: Option<ExternalSide<'_>>,
    ) -> Result<SideSlot> {
        let mut limits = BTreeMap::new();
        for k in 0..context.setup.team_size {
            let id = PlayerId::new(context.colour, k as u8);
            limits.insert(k as u8, DriveLimits::of(context.world.robot_type(id)?));
        }
        let play: Box<dyn MatchSide> = match (kind, external) {
            (TeamKind::Hymas, _) => Box::new(HymasSide::new(context)?),
            (TeamKind::Simple, _) => Box::new(SimpleSide::new(context)),
            (TeamKind::External, Some(make)) => make(context)?,
            (TeamKind::External, None) => return Err(external_refused(context.colour)),
        };
        Ok(SideSlot {
            team: context.colour,
            kind,
            view: context.view.clone(),
            play,
            limits,
            goals: 0,
            shots: 0,
            shot_armed: false,
            failed: Vec::new(),
            shot_log: context.shot_log.clone(),
            decided: BTreeMap::new(),
            book: ShotBook::new(context.shot_log.clone()),
        })
    }

    /// The replay's first line for this match.
    pub fn replay_header(&self, program: &str) -> ReplayHeader {
        ReplayHeader {
            format_version: REPLAY_FORMAT_VERSION,
            program: program.to_owned(),
            title: format!(
                "match {} (blue) vs {} (yellow), seed {}",
                self.setup.blue, self.setup.yellow, self.setup.seed
            ),
            league: self.setup.league,
            field: self.world.field().clone(),
            lineup: self.lineup.clone(),
            blue_defends: Side::Left,
            control_hz: 1.0 / self.dt,
            seed: self.setup.seed,
        }
    }

    /// Goals so far: blue's, then yellow's.
    pub fn score(&self) -> (u32, u32) {
        (self.sides[0].goals, self.sides[1].goals)
    }

    /// Whether the match is over.
    pub fn is_over(&self) -> bool {
        self.cycle >= self.cycles
    }

    /// The simulator.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The shared world model.
    pub fn world_model(&self) -> &WorldModel {
        &self.model
    }

    /// The current roles of `team`'s robots (none for a side without roles).
    pub fn roles(&self, team: Team) -> Vec<(u8, Role)> {
        self.sides[side_index(team)].play.roles()
    }

    /// The master's current assignment of `team` (none for a side without a master).
    pub fn assignment(&self, team: Team) -> Vec<(u8, Role)> {
        self.sides[side_index(team)].play.assignment()
    }

    /// Plays the whole match.
    pub fn play(mut self) -> Result<MatchReport> {
        while !self.is_over() {
            self.step(false)?;
        }
        Ok(self.report())
    }

    /// The statistics so far.
    pub fn report(&self) -> MatchReport {
        let cycles = self.cycle.max(1) as f64;
        let minutes = self.cycle as f64 * self.dt / 60.0;
        let side = |k: usize| {
            let slot = &self.sides[k];
            let tally = slot.play.tally();
            SideReport {
                team: slot.kind,
                goals: slot.goals,
                possession: self.possession[k] as f64 / cycles,
                shots: slot.shots,
                role_changes: tally.role_changes,
                role_changes_per_minute: if minutes > 0.0 {
                    f64::from(tally.role_changes) / minutes
                } else {
                    0.0
                },
                reassignment_latencies: tally.reassignment_latencies,
                joined: tally.joined,
                shot_records: slot.book.records_at(self.cycle as f64 * self.dt),
                attack_records: slot.play.attacks(),
                learning: slot.play.learning(),
            }
        };
        MatchReport {
            seed: self.setup.seed,
            seconds: self.cycle as f64 * self.dt,
            blue: side(0),
            yellow: side(1),
            goals: self.goals.clone(),
        }
    }

    /// Writes each side's view of the world model, the score and the clock.
    fn refresh_views(&mut self) {
        let state = self.world.state();
        let time = self.cycle as f64 * self.dt;
        let time_left = (self.cycles as f64 * self.dt - time).max(0.0);
        let score = [
            self.goals.iter().filter(|g| g.1 == Team::Blue).count() as u32,
            self.goals.iter().filter(|g| g.1 == Team::Yellow).count() as u32,
        ];
        for (k, side) in self.sides.iter().enumerate() {
            let mut view = side
                .view
                .write()
                .unwrap_or_else(std::sync::PoisonError::into_inner);
            view.time = time;
            view.time_left = time_left;
            view.defends = self.world.defended_side(side.team);
            view.ball = self.model.ball();
            view.score = (score[k], score[1 - k]);
            view.mates.clear();
            view.opponents.clear();
            for (id, estimate) in self.model.robots() {
                if id.team != side.team {
                    view.opponents.push(estimate.pose);
                    continue;
                }
                let (Some(truth), Some(&limits)) = (state.robot(id), side.limits.get(&id.number))
                else {
                    continue;
                };
                view.mates.push(Mate {
                    number: id.number,
                    estimate,
                    limits,
                    battery: truth.condition.battery,
                    powered: truth.condition.powered && !side.failed.contains(&id.number),
                });
            }
        }
    }

    /// Fires the breakdowns and joins due at `time`.
    fn apply_schedule(&mut self, time: f64) -> Result<()> {
        let (failures, joins) = self.schedule.due(time);
        for f in failures {
            let id = PlayerId::new(f.team, f.number);
            self.world.inject_fault(id, Fault::SwitchedOff)?;
            let side = &mut self.sides[side_index(f.team)];
            side.failed.push(f.number);
            self.notes.push(format!("{id} breaks down"));
            side.play.robot_failed(f.number, time);
        }
        for j in joins {
            self.join(j.team)?;
        }
        Ok(())
    }

    /// A robot of the team's join type enters the field for `team`.
    fn join(&mut self, team: Team) -> Result<()> {
        let defends = self.world.defended_side(team);
        let field = self.world.field();
        let count = self
            .world
            .state()
            .robots
            .iter()
            .filter(|r| r.id.team == team)
            .count();
        // Enter from the touchline of the own half, away from the other robots.
        let x = defends.sign() * field.length * 0.25;
        let y = if count % 2 == 0 { 1.0 } else { -1.0 } * (field.width / 2.0 - 0.08);
        let pose = Pose::new(x, y, -y.signum() * std::f64::consts::FRAC_PI_2);
        let id = self.world.add_robot(team, &self.join_type, pose)?;
        let robot_type = self.world.robot_type(id)?.clone();
        self.notes.push(format!("{id} joins"));
        let side = &mut self.sides[side_index(team)];
        side.limits.insert(id.number, DriveLimits::of(&robot_type));
        side.play.robot_joined(id.number, &robot_type, pose)
    }

    /// Every working robot to its kick-off spot and the ball to the centre.
    fn kickoff(&mut self) -> Result<()> {
        let field = self.world.field().clone();
        let state = self.world.state();
        for side in &self.sides {
            let defends = self.world.defended_side(side.team);
            let n = state
                .robots
                .iter()
                .filter(|r| r.id.team == side.team)
                .count();
            for r in state.robots.iter().filter(|r| r.id.team == side.team) {
                if side.failed.contains(&r.id.number) {
                    continue;
                }
                let k = usize::from(r.id.number);
                let pose = kickoff_pose(&field, defends, k.min(10), n.max(k + 1));
                self.world.place_robot(r.id, pose)?;
            }
        }
        self.world.place_ball([0.0, 0.0], [0.0, 0.0])?;
        self.world.reset_referee();
        let time = self.cycle as f64 * self.dt;
        for side in &mut self.sides {
            side.book.end(ShotOutcome::PlayedOn, time);
        }
        // The world model is kept: each placed robot and the ball jump, and a jump restarts
        // that track alone.
        self.last_touch = None;
        Ok(())
    }

    /// At half the cycles: the teams change ends and kick off again.
    fn half_time(&mut self) -> Result<()> {
        self.half_time_done = true;
        let blue = self.world.defended_side(Team::Blue);
        self.world.set_blue_defends(blue.opposite());
        for side in &mut self.sides {
            side.play.ends_changed();
        }
        self.notes.push("half time: ends changed".to_owned());
        self.kickoff()
    }

    /// The first frame: the camera's view of the placement.
    fn first_look(&mut self, time: f64) {
        self.model.update(time, None);
        let state = self.world.state();
        let frame = hymas_sim::VisionFrame {
            frame_number: 0,
            time,
            ball: state.ball.position,
            robots: state
                .robots
                .iter()
                .map(|r| hymas_sim::RobotObservation {
                    id: r.id,
                    pose: r.pose,
                })
                .collect(),
        };
        self.model.update(time, Some(&frame));
    }

    /// Plays one control cycle; returns its replay frame when `want_frame`.
    pub fn step(&mut self, want_frame: bool) -> Result<Option<ReplayFrame>> {
        let time = self.cycle as f64 * self.dt;
        self.notes.clear();
        if !self.half_time_done && self.cycle >= self.cycles / 2 && self.cycles > 1 {
            self.half_time()?;
        }
        self.apply_schedule(time)?;
        if self.cycle == 0 {
            self.first_look(time);
        }
        self.refresh_views();
        let input = SideInput {
            time,
            model: &self.model,
            want_frame,
        };
        let mut commands = Vec::new();
        let mut annotations = Annotations::default();
        for side in &mut self.sides {
            let mut output = side.play.play(&input)?;
            for (robot, decision) in side.shot_log.take() {
                side.decided.insert(robot, (time, decision));
            }
            commands.append(&mut output.commands);
            annotations.roles.append(&mut output.roles);
            annotations.paths.append(&mut output.paths);
            annotations.notes.append(&mut output.notes);
        }
        for &(id, wheels) in &commands {
            let track = self.world.robot_type(id)?.track_width;
            self.model.command(id, wheels, track);
        }
        let output = self.world.step(&commands)?;
        self.cycle += 1;
        let now = self.cycle as f64 * self.dt;
        self.model.update(now, output.vision.as_ref());
        let goal = self.referee(&output)?;
        if let Some(team) = self.last_touch {
            self.possession[side_index(team)] += 1;
        }
        self.count_shots(&output.state);
        self.follow_shots(&output.state, now);
        if goal {
            self.kickoff()?;
        }
        if !want_frame {
            return Ok(None);
        }
        annotations.notes.append(&mut self.notes);
        Ok(Some(ReplayFrame {
            state: output.state,
            vision: output.vision,
            events: output.events,
            annotations,
        }))
    }

    /// Takes in the referee's events of a step; true when a goal was scored.
    fn referee(&mut self, output: &StepOutput) -> Result<bool> {
        let mut goal = false;
        for event in &output.events {
            match *event {
                RefereeEvent::Goal {
                    time, scored_by, ..
                } => {
                    self.goals.push((time, scored_by));
                    self.sides[side_index(scored_by)].goals += 1;
                    self.sides[side_index(scored_by)]
                        .book
                        .end(ShotOutcome::Goal, time);
                    self.sides[side_index(scored_by.opponent())]
                        .book
                        .end(ShotOutcome::PlayedOn, time);
                    self.notes.push(format!("goal for {scored_by}"));
                    goal = true;
                }
                RefereeEvent::BallTouched { robot, time } => {
                    self.shot_touched(robot, time);
                    self.last_touch = Some(robot.team);
                    self.sides[side_index(robot.team)].shot_armed = true;
                    self.sides[side_index(robot.team.opponent())].shot_armed = false;
                }
                RefereeEvent::BallStuck { .. } => {
                    let clear = output
                        .state
                        .robots
                        .iter()
                        .all(|r| norm(r.pose.position()) > 0.1);
                    if clear {
                        self.world.place_ball([0.0, 0.0], [0.0, 0.0])?;
                        self.world.reset_referee();
                        self.notes
                            .push("ball stuck: replaced on the centre spot".to_owned());
                    }
                }
                RefereeEvent::Timeout { .. } => {}
            }
        }
        Ok(goal)
    }

    /// `robot` touched the ball at `time`: an opponent's touch stops its opponents' shot;
    /// a teammate's ends the side's shot under way, and commits a new one when the robot
    /// decided on a shot in the last two cycles.
    fn shot_touched(&mut self, robot: PlayerId, time: f64) {
        self.sides[side_index(robot.team.opponent())]
            .book
            .end(ShotOutcome::Touched, time);
        let side = &mut self.sides[side_index(robot.team)];
        match side.decided.get(&robot.number) {
            Some((decided, decision)) if time - decided <= 2.0 * self.dt + 1e-9 => {
                let decision = decision.clone();
                side.book.commit(robot.number, *decided, decision, time);
            }
            _ => side.book.end(ShotOutcome::PlayedOn, time),
        }
    }

    /// Ends the shots under way whose ball lies against the end wall outside the posts of
    /// the goal they attack (missed), or that have run out of time.
    fn follow_shots(&mut self, state: &WorldState, time: f64) {
        let field = self.world.field();
        let p = state.ball.position;
        for side in &mut self.sides {
            if !side.book.is_open() {
                continue;
            }
            let target = self.world.defended_side(side.team.opponent());
            let line = field.goal_line_x(target);
            let at_wall = (line - p[0]).abs() <= self.ball_radius + 0.01;
            if at_wall && p[1].abs() > field.goal_width / 2.0 {
                side.book.end(ShotOutcome::Missed, time);
            }
            side.book.time_out(time, self.shot_timeout);
        }
    }

    /// Counts a shot for the side that touched the ball last when the ball leaves at speed
    /// toward the goal mouth it attacks.
    fn count_shots(&mut self, state: &WorldState) {
        let field = self.world.field();
        let v = state.ball.velocity;
        let speed = norm(v);
        if speed < 0.8 {
            return;
        }
        for side in &mut self.sides {
            if !side.shot_armed {
                continue;
            }
            let target = self.world.defended_side(side.team.opponent());
            let line = field.goal_line_x(target);
            let p = state.ball.position;
            let toward = (line - p[0]) * v[0] > 0.0;
            if !toward {
                continue;
            }
            let t = (line - p[0]) / v[0];
            let y = p[1] + v[1] * t;
            if y.abs() < field.goal_width / 2.0 + 0.05 {
                side.shots += 1;
                side.shot_armed = false;
            }
        }
    }
}
