//! rSoccer's `VSSGk-v0` (its `rSimVSSGK`, `rsoccer_gym/vss/env_gk/vss_gk.py`): blue robot 0
//! keeps the blue goal (x = -0.75) against an attacker, 25 ms a step, 1200 steps at most.
//!
//! What is rSoccer's, kept as its code has it: the observation (VSS-v0's 40 values), the
//! actions (VSS-v0's), the start (the keeper at (-0.70, 0) facing +x, the ball and the other
//! robots uniform 0.1 m from the walls, blue facing +x and yellow -x), the rewards and when
//! an episode ends:
//! - the keeper past x = -0.63 or |y| = 0.4: -5, the episode ends;
//! - a goal (the ball's centre past x = -0.75): -2, the episode ends;
//! - the ball leaving the goal area (x < -0.6, |y| < 0.35) after entering it: +2, the
//!   episode ends;
//! - otherwise 0.3 x moving along y towards the ball's y (clipped to ±0.35) + 0.1 x
//!   (-0.6 - the keeper's x) + 1.8 x a defence: the ball came within 8 cm of the keeper and
//!   then its velocity's signs changed, as rSoccer computes them (its y sign divides by
//!   |vx|, so nearly any step after the ball came near counts, and its signs of 0 are 1).
//!
//! rSoccer's attacker is a torch model its package does not ship (`vss_gk.py` cannot be
//! imported from rSoccer 1.4's wheel). Here yellow robot 0 plays hymas's attacker skill
//! (dribble to the goal, the geometric shot within range) on the true state. Blue robots 1
//! and 2 drive on Ornstein-Uhlenbeck noise; yellow robots 1 and 2 stand still, as in
//! rSoccer, whose commands for them are addressed to blue robots.
//!
//! Where hymas differs, on purpose: the bodies start at least 0.1 m apart (rSoccer draws
//! them independently, and overlapping bodies are thrown apart by a solver); the keeper's
//! memory (ball near, ball in the area) starts afresh each episode (rSoccer carries it over
//! between episodes); moving along y while level with the ball is 0 (rSoccer's is a NaN).

use hymas_sim::{FieldGeometry, PlayerId, Pose, SimConfig, Team, World, WorldState};
use hymas_team::action::{DriveLimits, drive_to};
use hymas_team::decision::skills::attack;
use hymas_team::perception::{BallPath, GameView, Mate, RobotEstimate};
use hymas_team::shooting::GeometricShot;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::error::Result;
use crate::render::{Frame, render};
use crate::vss::{
    MAX_STEPS, OBSERVATIONS, START_MARGIN, TEAM_SIZE, command, distance, drift, may_step,
    new_world, observe_blue, random_point, vss_config, wheel_speeds,
};

/// Where the keeper starts: 0.05 m in front of the goal line, facing +x.
const KEEPER_START: [f64; 2] = [-0.70, 0.0];

/// rSoccer's shaping totals and goals of a `VSSGk-v0` episode, under its keys' meanings.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct KeeperShaping {
    /// Minus the goals conceded.
    pub goal_score: i32,
    /// The goals conceded.
    pub goals_yellow: u32,
    /// The weighted moves along y towards the ball.
    pub move_y: f64,
    /// The weighted distances from the keeper to 0.15 m in front of its goal line.
    pub distance_own_goal_bar: f64,
    /// The weighted defences.
    pub defense: f64,
    /// The weighted rewards for the ball leaving the goal area.
    pub ball_leave_area: f64,
}

/// What one step gave.
#[derive(Debug, Clone, PartialEq)]
pub struct KeeperStep {
    /// The observation after it.
    pub observation: [f32; OBSERVATIONS],
    /// Its reward.
    pub reward: f64,
    /// A goal, the keeper leaving its area or the ball leaving the goal area ended it.
    pub terminated: bool,
    /// The episode reached its 1200 steps.
    pub truncated: bool,
    /// The totals so far.
    pub shaping: KeeperShaping,
}

/// What the reward remembers between steps, as rSoccer's environment does.
#[derive(Debug, Clone, Default, PartialEq)]
struct Memory {
    /// The ball's velocity signs when it came within 8 cm (rSoccer's `isInside`).
    near: Option<[f64; 2]>,
    /// The ball is in the goal area (rSoccer's `ballInsideArea`).
    ball_in_area: bool,
}

/// rSoccer's `VSSGk-v0` on hymas's world: blue robot 0 keeps goal against hymas's attacker.
pub struct VssKeeper {
    config: SimConfig,
    rng: ChaCha8Rng,
    world: World,
    /// Blue robots 1 and 2's noise.
    noise: [[f64; 2]; TEAM_SIZE - 1],
    memory: Memory,
    shaping: KeeperShaping,
    steps: u32,
    over: Option<&'static str>,
}

impl VssKeeper {
    /// A task whose first episode starts from `seed`; call [`reset`](Self::reset) first.
    pub fn new(seed: u64) -> Result<Self> {
        let config = vss_config();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let world = new_world(&config, &mut rng)?;
        Ok(Self {
            config,
            rng,
            world,
            noise: [[0.0; 2]; TEAM_SIZE - 1],
            memory: Memory::default(),
            shaping: KeeperShaping::default(),
            steps: 0,
            over: Some("not started"),
        })
    }

    /// Starts an episode: from `seed` when given, else where the last one's randomness
    /// left off. Returns the first observation.
    pub fn reset(&mut self, seed: Option<u64>) -> Result<[f32; OBSERVATIONS]> {
        if let Some(seed) = seed {
            self.rng = ChaCha8Rng::seed_from_u64(seed);
        }
        self.world = new_world(&self.config, &mut self.rng)?;
        self.place_start()?;
        self.noise = [[0.0; 2]; TEAM_SIZE - 1];
        self.memory = Memory::default();
        self.shaping = KeeperShaping::default();
        self.steps = 0;
        self.over = None;
        Ok(observe_blue(&self.world.state(), self.field()))
    }

    /// Plays 25 ms with the keeper's wheels at `action` (fractions of rSoccer's top speed,
    /// left then right).
    pub fn step(&mut self, action: [f64; 2]) -> Result<KeeperStep> {
        may_step(self.over, action)?;
        let before = self.world.state();
        let mut commands = Vec::with_capacity(TEAM_SIZE + 1);
        commands.push((keeper(), command(wheel_speeds(action))));
        for (k, noise) in self.noise.iter_mut().enumerate() {
            drift(noise, &mut self.rng);
            let id = PlayerId::new(Team::Blue, k as u8 + 1);
            commands.push((id, command(wheel_speeds(*noise))));
        }
        commands.push((attacker(), self.attack(&before)?));
        let state = self.world.step(&commands)?.state;
        self.steps += 1;
        let (reward, ended) = self.reward(&state);
        let truncated = ended.is_none() && self.steps >= MAX_STEPS;
        self.over = ended.or(truncated.then_some("it reached its 1200 steps"));
        Ok(KeeperStep {
            observation: observe_blue(&state, self.field()),
            reward,
            terminated: ended.is_some(),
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

    /// The world now, from above.
    pub fn render(&self) -> Frame {
        render(&self.world.state(), self.field(), &self.config)
    }

    fn field(&self) -> &FieldGeometry {
        &self.config.small.field
    }

    /// rSoccer's start, its bodies at least 0.1 m apart: the keeper, then the ball, then
    /// blue 1, 2 and yellow 0, 1, 2.
    fn place_start(&mut self) -> Result<()> {
        let field = self.world.field().clone();
        let (hl, hw) = (field.length / 2.0, field.width / 2.0);
        let mut placed = vec![KEEPER_START];
        let rng = &mut self.rng;
        let mut draw = || loop {
            let point = random_point(rng, hl, hw);
            if placed.iter().all(|p| distance(*p, point) >= START_MARGIN) {
                placed.push(point);
                break point;
            }
        };
        let ball = draw();
        self.world.place_ball(ball, [0.0, 0.0])?;
        let [x, y] = KEEPER_START;
        self.world.place_robot(keeper(), Pose::new(x, y, 0.0))?;
        for k in 1..TEAM_SIZE as u8 {
            let [x, y] = draw();
            let id = PlayerId::new(Team::Blue, k);
            self.world.place_robot(id, Pose::new(x, y, 0.0))?;
        }
        for k in 0..TEAM_SIZE as u8 {
            let [x, y] = draw();
            let id = PlayerId::new(Team::Yellow, k);
            self.world
                .place_robot(id, Pose::new(x, y, std::f64::consts::PI))?;
        }
        Ok(())
    }

    /// The attacker's wheels: hymas's attacker skill on the true state.
    fn attack(&self, state: &WorldState) -> Result<hymas_sim::WheelCommand> {
        let robot_type = self.world.robot_type(attacker())?;
        let limits = DriveLimits::of(robot_type);
        let mut view = GameView::new(
            self.field().clone(),
            self.config.ball.radius,
            Team::Yellow,
            self.world.defended_side(Team::Yellow),
        );
        let ball = &state.ball;
        let deceleration = self.config.ball.rolling_deceleration;
        view.ball = Some(BallPath::new(ball.position, ball.velocity, deceleration));
        for robot in &state.robots {
            if robot.id.team == Team::Yellow {
                view.mates.push(Mate {
                    number: robot.id.number,
                    estimate: RobotEstimate {
                        pose: robot.pose,
                        velocity: robot.velocity,
                        turn_rate: robot.angular_velocity,
                        unseen_for: 0.0,
                    },
                    limits,
                    battery: 1.0,
                    powered: true,
                });
            } else {
                view.opponents.push(robot.pose);
            }
        }
        let pose = state
            .robot(attacker())
            .expect("every robot is in the world")
            .pose;
        let target = attack(&view, pose, &limits, &GeometricShot);
        Ok(drive_to(&limits, pose, target.pose, target.speed))
    }

    /// rSoccer's `_calculate_reward_and_done` after a step, and why it ended the episode if
    /// it did.
    fn reward(&mut self, state: &WorldState) -> (f64, Option<&'static str>) {
        let keeper = state.robot(keeper()).expect("every robot is in the world");
        let (kx, ky) = (keeper.pose.x, keeper.pose.y);
        if kx > -0.63 || !(-0.4..=0.4).contains(&ky) {
            self.memory = Memory::default();
            return (-5.0, Some("the keeper left its area"));
        }
        let [bx, by] = state.ball.position;
        let in_area = bx < -0.6 && by < 0.35 && by > -0.35;
        let mut left_area = 0.0;
        let mut ended = None;
        if !self.memory.ball_in_area && in_area {
            self.memory.ball_in_area = true;
        }
        if self.memory.ball_in_area && (bx > -0.6 || !(-0.35..=0.35).contains(&by)) {
            left_area = 1.0;
            self.memory.ball_in_area = false;
            ended = Some("the ball left the goal area");
        }
        let half_length = self.field().length / 2.0;
        if bx < -half_length {
            self.shaping.goals_yellow += 1;
            self.shaping.goal_score -= 1;
            self.memory.ball_in_area = false;
            return (-2.0, Some("a goal ended it"));
        }
        let move_y = move_along_y(by, ky, keeper.velocity[1]);
        let defense = self.defended(state, half_length);
        let to_bar = -half_length + 0.15 - kx;
        let reward = 0.3 * move_y + 0.1 * to_bar + 1.8 * defense + 2.0 * left_area;
        self.shaping.move_y += 0.3 * move_y;
        self.shaping.distance_own_goal_bar += 0.1 * to_bar;
        self.shaping.defense += 1.8 * defense;
        self.shaping.ball_leave_area += 2.0 * left_area;
        (reward, ended)
    }

    /// rSoccer's defence: 1 when the ball, having come within 8 cm of the keeper, moves
    /// with other velocity signs (as it computes them) outside the goal's first 0.1 m.
    fn defended(&mut self, state: &WorldState, half_length: f64) -> f64 {
        let keeper = state.robot(keeper()).expect("every robot is in the world");
        let ([bx, _], [vx, vy]) = (state.ball.position, state.ball.velocity);
        let near = distance(keeper.pose.position(), state.ball.position) * 100.0 < 8.0;
        const E: f64 = 0.000001;
        match self.memory.near {
            None if near => {
                self.memory.near = Some([(vx + E) / (vx.abs() + E), (vy + E) / (vy.abs() + E)]);
                0.0
            }
            Some(signs) => {
                let now = [(vx + E) / (vx.abs() + E), (vy + E) / (vx.abs() + E)];
                if (signs[0] != now[0] || signs[1] != now[1]) && bx > -half_length + 0.1 {
                    self.memory.near = None;
                    1.0
                } else {
                    0.0
                }
            }
            None => 0.0,
        }
    }
}

/// rSoccer's move along y: the keeper's y velocity towards the ball's y (clipped to the
/// goal area's ±0.35), over 0.4 m/s, clipped to ±5; 0 when level with it.
fn move_along_y(ball_y: f64, keeper_y: f64, keeper_vy: f64) -> f64 {
    let gap = ball_y.clamp(-0.35, 0.35) - keeper_y;
    if gap == 0.0 {
        return 0.0;
    }
    (gap.signum() * keeper_vy / 0.4).clamp(-5.0, 5.0)
}

fn keeper() -> PlayerId {
    PlayerId::new(Team::Blue, 0)
}

fn attacker() -> PlayerId {
    PlayerId::new(Team::Yellow, 0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moving_along_y_is_towards_the_balls_clipped_y() {
        assert!((move_along_y(0.1, 0.0, 0.4) - 1.0).abs() < 1e-12);
        assert!((move_along_y(0.9, 0.3, 0.4) - 1.0).abs() < 1e-12);
        assert!((move_along_y(0.9, 0.36, 0.4) + 1.0).abs() < 1e-12);
        assert_eq!(move_along_y(0.2, 0.2, 0.4), 0.0);
        assert_eq!(move_along_y(0.3, 0.0, 9.0), 5.0);
    }
}
