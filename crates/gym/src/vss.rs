//! rSoccer's `VSS-v0` (PyPI `rsoccer-gym` 1.4, `rsoccer_gym/vss/env_vss/vss_gym.py` and
//! `vss_gym_base.py`) on hymas's physics: blue robot 0 is the agent, the other five robots
//! drive on Ornstein-Uhlenbeck noise, 3 a side on the 1.50 x 1.30 m field, 25 ms a step.
//!
//! What is rSoccer's, kept as its code has it: the observation (ball, then each blue robot's
//! x, y, sin θ, cos θ, vx, vy, ω, then each yellow robot's x, y, vx, vy, ω; positions over
//! 0.9 m, speeds over rSoccer's top wheel speed, turn rates over that speed on a 0.04 m
//! radius, each clipped to ±1.2), the actions (fractions of rSoccer's 1.198 m/s at the rim,
//! with its 0.05 m/s dead zone), the rewards (±10 for a goal; otherwise 0.2 x moving to the
//! ball + 0.8 x the ball potential's gradient + 2e-4 x the energy penalty, the penalty in
//! rSoccer's wheel units, rad/s on its 0.026 m wheels), the goal rule (the ball's centre past
//! x = ±0.75), 1200 steps, random starts 0.1 m from the walls and apart, and its noise.
//! What is hymas's: the physics, and the robot's own top wheel speed (1.2 m/s), to which a
//! command is clamped.

use hymas_sim::{
    FieldGeometry, League, Lineup, PlayerId, Pose, SimConfig, Team, WheelCommand, World,
    WorldState, wrap_angle,
};
use rand::{Rng, RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

use crate::error::{GymError, Result};
use crate::render::{Frame, render};

/// Values in an observation.
pub const OBSERVATIONS: usize = 40;
/// Simulated seconds per step.
pub const STEP_SECONDS: f64 = 0.025;
/// Steps in an episode (30 s), after which it is truncated.
pub const MAX_STEPS: u32 = 1200;
/// rSoccer's top wheel speed at the rim (m/s): 440 rpm on wheels of 0.026 m.
pub const RSOCCER_MAX_V: f64 = 440.0 / 60.0 * 2.0 * std::f64::consts::PI * RSOCCER_WHEEL_RADIUS;

/// rSoccer's wheel radius (m), in which its energy penalty counts.
pub(crate) const RSOCCER_WHEEL_RADIUS: f64 = 0.026;
/// rSoccer's robot radius plus wheel thickness (m): its turn rates are over `max_v` on it.
const TURN_RADIUS: f64 = 0.04;
/// Every observed value is clipped to this.
const NORM_BOUNDS: f64 = 1.2;
/// Wheel speeds below this (m/s) are sent as 0.
const DEAD_ZONE: f64 = 0.05;
/// The Ornstein-Uhlenbeck noise of the other robots: mean reversion and spread.
const OU_THETA: f64 = 0.17;
const OU_SIGMA: f64 = 0.5;
/// Random starts keep this far from the walls and from each other (m).
pub(crate) const START_MARGIN: f64 = 0.1;
pub(crate) const TEAM_SIZE: usize = 3;

/// The shaping rewards so far in the episode, and its goals, as rSoccer's `info`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Shaping {
    /// Goals for blue minus goals for yellow.
    pub goal_score: i32,
    /// The weighted move-to-ball rewards.
    pub moving: f64,
    /// The weighted ball-potential gradients.
    pub ball_grad: f64,
    /// The weighted energy penalties.
    pub energy: f64,
    /// Blue's goals.
    pub goals_blue: u32,
    /// Yellow's goals.
    pub goals_yellow: u32,
}

/// What one step gave.
#[derive(Debug, Clone, PartialEq)]
pub struct VssStep {
    /// The observation after the step.
    pub observation: [f32; OBSERVATIONS],
    /// Its reward.
    pub reward: f64,
    /// A goal ended the episode.
    pub terminated: bool,
    /// The episode reached [`MAX_STEPS`] without a goal.
    pub truncated: bool,
    /// The episode's shaping so far.
    pub shaping: Shaping,
}

/// rSoccer's `VSS-v0` on hymas's world. `reset` starts an episode, `step` plays 25 ms.
pub struct VssTask {
    config: SimConfig,
    rng: ChaCha8Rng,
    world: World,
    blue: [PlayerId; TEAM_SIZE],
    yellow: [PlayerId; TEAM_SIZE],
    /// The other five robots' noise: blue 1, 2, then yellow 0, 1, 2.
    noise: [[f64; 2]; 2 * TEAM_SIZE - 1],
    previous_potential: Option<f64>,
    shaping: Shaping,
    steps: u32,
    /// Blue robot 0's wheel speeds sent in the last step (m/s).
    sent: [f64; 2],
    over: Option<&'static str>,
}

impl VssTask {
    /// A task whose first episode starts from `seed`; call [`reset`](Self::reset) before
    /// stepping.
    pub fn new(seed: u64) -> Result<Self> {
        let config = vss_config();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let world = new_world(&config, &mut rng)?;
        let ids = |team| std::array::from_fn(|k| PlayerId::new(team, k as u8));
        let task = Self {
            config,
            rng,
            world,
            blue: ids(Team::Blue),
            yellow: ids(Team::Yellow),
            noise: [[0.0; 2]; 2 * TEAM_SIZE - 1],
            previous_potential: None,
            shaping: Shaping::default(),
            steps: 0,
            sent: [0.0; 2],
            over: Some("not started"),
        };
        for id in task.blue.iter().chain(&task.yellow) {
            task.world.robot_type(*id)?;
        }
        Ok(task)
    }

    /// Starts an episode: from `seed` when given, else where the last one's randomness
    /// left off. Returns the first observation.
    pub fn reset(&mut self, seed: Option<u64>) -> Result<[f32; OBSERVATIONS]> {
        if let Some(seed) = seed {
            self.rng = ChaCha8Rng::seed_from_u64(seed);
        }
        self.world = new_world(&self.config, &mut self.rng)?;
        let robots = self.blue.into_iter().chain(self.yellow);
        place_start(&mut self.world, &mut self.rng, robots)?;
        self.noise = [[0.0; 2]; 2 * TEAM_SIZE - 1];
        self.previous_potential = None;
        self.shaping = Shaping::default();
        self.steps = 0;
        self.sent = [0.0; 2];
        self.over = None;
        Ok(self.observe(&self.world.state()))
    }

    /// Plays 25 ms with blue robot 0's wheels at `action` (fractions of rSoccer's top
    /// speed, left then right) and the others on their noise.
    pub fn step(&mut self, action: [f64; 2]) -> Result<VssStep> {
        may_step(self.over, action)?;
        let sent = wheel_speeds(action);
        let mut commands = Vec::with_capacity(2 * TEAM_SIZE);
        commands.push((self.blue[0], command(sent)));
        let others = self.blue[1..].iter().chain(&self.yellow);
        for (noise, id) in self.noise.iter_mut().zip(others) {
            drift(noise, &mut self.rng);
            commands.push((*id, command(wheel_speeds(*noise))));
        }
        let state = self.world.step(&commands)?.state;
        self.steps += 1;
        self.sent = sent;
        let observation = self.observe(&state);
        let (reward, terminated) = self.reward(&state, sent);
        let (truncated, over) = episode_end(terminated, self.steps);
        self.over = over;
        Ok(VssStep {
            observation,
            reward,
            terminated,
            truncated,
            shaping: self.shaping,
        })
    }

    /// The steps played in this episode.
    pub fn steps(&self) -> u32 {
        self.steps
    }

    /// The world's true state now.
    pub fn state(&self) -> WorldState {
        self.world.state()
    }

    /// Blue robot 0's wheel speeds (m/s, left then right) sent in the last step, after
    /// rSoccer's clipping and dead zone: what its energy penalty counts.
    pub fn sent(&self) -> [f64; 2] {
        self.sent
    }

    /// The other five robots' Ornstein-Uhlenbeck noise now (fractions of rSoccer's top
    /// wheel speed, left then right): blue 1, blue 2, yellow 0, 1, 2.
    pub fn noise(&self) -> [[f64; 2]; 2 * TEAM_SIZE - 1] {
        self.noise
    }

    /// The world now, from above.
    pub fn render(&self) -> Frame {
        render(&self.world.state(), self.field(), &self.config)
    }

    /// The robots of `team`, in the observation's order.
    pub fn team(&self, team: Team) -> [PlayerId; 3] {
        match team {
            Team::Blue => self.blue,
            Team::Yellow => self.yellow,
        }
    }

    fn field(&self) -> &FieldGeometry {
        &self.config.small.field
    }

    fn observe(&self, state: &WorldState) -> [f32; OBSERVATIONS] {
        observe_blue(state, self.field())
    }

    /// rSoccer's `_calculate_reward_and_done` after a step whose agent wheels were `sent`.
    fn reward(&mut self, state: &WorldState, sent: [f64; 2]) -> (f64, bool) {
        let field = self.field().clone();
        let ball = state.ball.position;
        if ball[0] > field.length / 2.0 {
            self.shaping.goal_score += 1;
            self.shaping.goals_blue += 1;
            return (10.0, true);
        }
        if ball[0] < -field.length / 2.0 {
            self.shaping.goal_score -= 1;
            self.shaping.goals_yellow += 1;
            return (-10.0, true);
        }
        let potential = ball_potential(&field, ball);
        let gradient = potential_gradient(self.previous_potential.replace(potential), potential);
        let robot = state
            .robot(self.blue[0])
            .expect("every robot is in the world");
        let moving = move_reward(ball, [robot.pose.x, robot.pose.y], robot.velocity);
        let terms = RewardTerms::of(moving, gradient, sent);
        self.shaping.moving += terms.moving;
        self.shaping.ball_grad += terms.ball_grad;
        self.shaping.energy += terms.energy;
        (terms.total(), false)
    }
}

/// Whether a one-robot task may step with `action`: its episode not `over`, and both wheel
/// speeds numbers.
pub(crate) fn may_step(over: Option<&'static str>, action: [f64; 2]) -> Result<()> {
    if let Some(why) = over {
        return Err(GymError::EpisodeOver(why));
    }
    if let Some(index) = action.iter().position(|a| !a.is_finite()) {
        return Err(GymError::NotAnAction {
            index,
            value: action[index],
        });
    }
    Ok(())
}

/// The change of the ball's potential over a step, from `previous` to `now`, scaled and
/// clipped as rSoccer's; 0 on an episode's first step.
pub(crate) fn potential_gradient(previous: Option<f64>, now: f64) -> f64 {
    previous.map_or(0.0, |previous| {
        ((now - previous) * 3.0 / STEP_SECONDS).clamp(-5.0, 5.0)
    })
}

/// rSoccer's shaping terms of one robot's reward, weighted: 0.2 x moving to the ball, 0.8 x
/// the ball potential's gradient, 2e-4 x the energy of the wheel speeds `sent` (m/s),
/// counted in rSoccer's rad/s.
pub(crate) struct RewardTerms {
    pub(crate) moving: f64,
    pub(crate) ball_grad: f64,
    pub(crate) energy: f64,
}

impl RewardTerms {
    pub(crate) fn of(moving: f64, gradient: f64, sent: [f64; 2]) -> Self {
        let energy = -(sent[0].abs() + sent[1].abs()) / RSOCCER_WHEEL_RADIUS;
        Self {
            moving: 0.2 * moving,
            ball_grad: 0.8 * gradient,
            energy: 2e-4 * energy,
        }
    }

    /// Their sum, in rSoccer's order.
    pub(crate) fn total(&self) -> f64 {
        self.moving + self.ball_grad + self.energy
    }
}

/// Whether an episode that played `steps` is truncated after a step that `terminated` it
/// or not, and why no step may follow, if none may.
pub(crate) fn episode_end(terminated: bool, steps: u32) -> (bool, Option<&'static str>) {
    let truncated = !terminated && steps >= MAX_STEPS;
    let over = if terminated {
        Some("a goal ended it")
    } else if truncated {
        Some("it reached its 1200 steps")
    } else {
        None
    };
    (truncated, over)
}

/// The simulator as VSS-v0 runs it: the small league, 40 steps a second of three 120 Hz
/// substeps, no camera (the agents see the true state).
pub fn vss_config() -> SimConfig {
    let mut config = SimConfig {
        league: League::Small,
        ..SimConfig::default()
    };
    config.physics.control_hz = 1.0 / STEP_SECONDS;
    config.physics.substeps = 3;
    config.vision.enabled = false;
    config
}

pub(crate) fn new_world(config: &SimConfig, rng: &mut ChaCha8Rng) -> Result<World> {
    let lineup = Lineup::uniform(TEAM_SIZE);
    Ok(World::new(config, League::Small, &lineup, rng.random())?)
}

/// rSoccer's random start: the ball, then each of `robots` in turn, uniform 0.1 m from the
/// walls and at least 0.1 m from everything placed before, headings uniform.
pub(crate) fn place_start(
    world: &mut World,
    rng: &mut ChaCha8Rng,
    robots: impl Iterator<Item = PlayerId>,
) -> Result<()> {
    let field = world.field().clone();
    let (hl, hw) = (field.length / 2.0, field.width / 2.0);
    let mut placed: Vec<[f64; 2]> = Vec::with_capacity(1 + 2 * TEAM_SIZE);
    let ball = random_point(rng, hl, hw);
    placed.push(ball);
    world.place_ball(ball, [0.0, 0.0])?;
    for id in robots {
        let point = loop {
            let point = random_point(rng, hl, hw);
            if placed.iter().all(|p| distance(*p, point) >= START_MARGIN) {
                break point;
            }
        };
        placed.push(point);
        let theta = rng.random_range(0.0..360.0f64).to_radians();
        world.place_robot(id, Pose::new(point[0], point[1], theta))?;
    }
    Ok(())
}

/// rSoccer's `VSSEnv` observation (blue's view): the ball, each blue robot, then each
/// yellow one, by number.
pub(crate) fn observe_blue(state: &WorldState, field: &FieldGeometry) -> [f32; OBSERVATIONS] {
    let scale = Scale::of(field);
    let mut out = Vec::with_capacity(OBSERVATIONS);
    scale.push_ball(&mut out, seen_ball(state, Team::Blue));
    for (team, push) in [
        (
            Team::Blue,
            Scale::push_mate as fn(&Scale, &mut Vec<f64>, Seen),
        ),
        (Team::Yellow, Scale::push_opponent),
    ] {
        for k in 0..TEAM_SIZE as u8 {
            push(
                &scale,
                &mut out,
                seen_robot(state, PlayerId::new(team, k), Team::Blue),
            );
        }
    }
    std::array::from_fn(|k| out[k] as f32)
}

/// A body as a team sees it: x, y, θ, vx, vy, ω. Yellow sees the field turned half a turn
/// about the centre, so that it too attacks towards +x.
pub(crate) type Seen = [f64; 6];

/// Robot `id` as `team` sees it.
pub(crate) fn seen_robot(state: &WorldState, id: PlayerId, team: Team) -> Seen {
    let robot = state.robot(id).expect("every robot is in the world");
    let (p, v) = (robot.pose, robot.velocity);
    match team {
        Team::Blue => [p.x, p.y, p.theta, v[0], v[1], robot.angular_velocity],
        Team::Yellow => [
            -p.x,
            -p.y,
            wrap_angle(p.theta + std::f64::consts::PI),
            -v[0],
            -v[1],
            robot.angular_velocity,
        ],
    }
}

/// The ball as `team` sees it: x, y, vx, vy.
pub(crate) fn seen_ball(state: &WorldState, team: Team) -> [f64; 4] {
    let ([x, y], [vx, vy]) = (state.ball.position, state.ball.velocity);
    match team {
        Team::Blue => [x, y, vx, vy],
        Team::Yellow => [-x, -y, -vx, -vy],
    }
}

/// rSoccer's normalisation of the observed values.
pub(crate) struct Scale {
    max_pos: f64,
    max_w: f64,
}

impl Scale {
    pub(crate) fn of(field: &FieldGeometry) -> Self {
        Self {
            max_pos: (field.width / 2.0).max(field.length / 2.0 + field.penalty_area.depth),
            max_w: RSOCCER_MAX_V / TURN_RADIUS,
        }
    }

    fn pos(&self, v: f64) -> f64 {
        (v / self.max_pos).clamp(-NORM_BOUNDS, NORM_BOUNDS)
    }

    fn speed(&self, v: f64) -> f64 {
        (v / RSOCCER_MAX_V).clamp(-NORM_BOUNDS, NORM_BOUNDS)
    }

    fn turn(&self, w: f64) -> f64 {
        (w / self.max_w).clamp(-NORM_BOUNDS, NORM_BOUNDS)
    }

    /// The ball's x, y, vx, vy.
    pub(crate) fn push_ball(&self, out: &mut Vec<f64>, [x, y, vx, vy]: [f64; 4]) {
        out.extend([self.pos(x), self.pos(y), self.speed(vx), self.speed(vy)]);
    }

    /// A teammate's x, y, sin θ, cos θ, vx, vy, ω.
    pub(crate) fn push_mate(&self, out: &mut Vec<f64>, [x, y, theta, vx, vy, w]: Seen) {
        out.extend([
            self.pos(x),
            self.pos(y),
            theta.sin(),
            theta.cos(),
            self.speed(vx),
            self.speed(vy),
            self.turn(w),
        ]);
    }

    /// An opponent's x, y, vx, vy, ω.
    pub(crate) fn push_opponent(&self, out: &mut Vec<f64>, [x, y, _, vx, vy, w]: Seen) {
        out.extend([
            self.pos(x),
            self.pos(y),
            self.speed(vx),
            self.speed(vy),
            self.turn(w),
        ]);
    }
}

/// One step of rSoccer's Ornstein-Uhlenbeck noise for a robot's two wheels.
pub(crate) fn drift(noise: &mut [f64; 2], rng: &mut ChaCha8Rng) {
    for value in noise.iter_mut() {
        let normal: f64 = rng.sample(StandardNormal);
        *value += OU_THETA * -*value * STEP_SECONDS + OU_SIGMA * STEP_SECONDS.sqrt() * normal;
    }
}

pub(crate) fn random_point(rng: &mut impl Rng, hl: f64, hw: f64) -> [f64; 2] {
    let x = rng.random_range(-hl + START_MARGIN..hl - START_MARGIN);
    let y = rng.random_range(-hw + START_MARGIN..hw - START_MARGIN);
    [x, y]
}

pub(crate) fn distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// rSoccer's `_actions_to_v_wheels` in m/s: a fraction of its top speed, clipped to it,
/// with its dead zone.
pub(crate) fn wheel_speeds(action: [f64; 2]) -> [f64; 2] {
    action.map(|a| {
        let v = (a * RSOCCER_MAX_V).clamp(-RSOCCER_MAX_V, RSOCCER_MAX_V);
        if -DEAD_ZONE < v && v < DEAD_ZONE {
            0.0
        } else {
            v
        }
    })
}

pub(crate) fn command([left, right]: [f64; 2]) -> WheelCommand {
    WheelCommand::new(left, right)
}

/// rSoccer's ball potential: how much nearer the ball is to the yellow goal than to the
/// blue one, in its units (cm, over the field's length).
pub(crate) fn ball_potential(field: &FieldGeometry, ball: [f64; 2]) -> f64 {
    let length_cm = field.length * 100.0;
    let half_length = field.length / 2.0 + field.goal_depth;
    let dx_defence = (half_length + ball[0]) * 100.0;
    let dx_attack = (half_length - ball[0]) * 100.0;
    let dy = ball[1] * 100.0;
    let to_attack = -(dx_attack.powi(2) + 2.0 * dy.powi(2)).sqrt();
    let to_defence = (dx_defence.powi(2) + 2.0 * dy.powi(2)).sqrt();
    ((to_attack + to_defence) / length_cm - 1.0) / 2.0
}

/// rSoccer's move-to-ball reward: the robot's velocity along the direction to the ball,
/// over 0.4 m/s, clipped to ±5. 0 with the robot on the ball's centre, where rSoccer
/// divides by zero.
pub(crate) fn move_reward(ball: [f64; 2], robot: [f64; 2], velocity: [f64; 2]) -> f64 {
    let to_ball = [ball[0] - robot[0], ball[1] - robot[1]];
    let norm = to_ball[0].hypot(to_ball[1]);
    if norm == 0.0 {
        return 0.0;
    }
    let along = (to_ball[0] * velocity[0] + to_ball[1] * velocity[1]) / norm;
    (along / 0.4).clamp(-5.0, 5.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_top_speed_and_dead_zone_are_rsoccers() {
        assert!((RSOCCER_MAX_V - 1.198).abs() < 1e-3);
        assert_eq!(wheel_speeds([1.0, -2.0]), [RSOCCER_MAX_V, -RSOCCER_MAX_V]);
        assert_eq!(wheel_speeds([0.04, -0.04]), [0.0, 0.0]);
        assert_eq!(wheel_speeds([0.05, 0.0])[0], 0.05 * RSOCCER_MAX_V);
    }

    #[test]
    fn the_potential_rises_towards_the_yellow_goal() {
        let field = FieldGeometry::small_league();
        let centre = ball_potential(&field, [0.0, 0.0]);
        assert!(ball_potential(&field, [0.5, 0.0]) > centre);
        assert!(ball_potential(&field, [-0.5, 0.0]) < centre);
        // Level with both goals: rSoccer's potential is -1/2 there.
        assert!((centre + 0.5).abs() < 1e-12);
    }

    #[test]
    fn moving_to_the_ball_is_rewarded_and_standing_on_it_is_not_a_nan() {
        assert!((move_reward([1.0, 0.0], [0.0, 0.0], [0.4, 0.0]) - 1.0).abs() < 1e-12);
        assert!(move_reward([1.0, 0.0], [0.0, 0.0], [-0.4, 0.0]) < 0.0);
        assert_eq!(move_reward([1.0, 0.0], [1.0, 0.0], [0.4, 0.0]), 0.0);
    }
}
