//! The world facade: field, robots and ball on rapier2d, stepped at a fixed rate.
//!
//! Rapier keeps its state in many sets so callers can borrow them apart; the world bundles
//! them with our own state (motors, batteries, referee, camera noise stream) in one
//! cloneable core, so a [`Snapshot`] is a plain copy and restoring it resumes the exact same
//! run. Only rapier's pipeline, a scratch workspace, stays outside the core.

use std::sync::Arc;

use hymas_geom::{Pose, norm};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rapier2d::prelude::{ColliderHandle, PhysicsPipeline, RigidBodyHandle, Vector};

use crate::check::{check_range, finite, finite_named};
use crate::config::{RobotType, SimConfig};
use crate::error::{Result, SimError};
use crate::field::{FieldGeometry, League, Side};
use crate::lineup::{Lineup, MAX_TEAM_SIZE, kickoff_pose};
use crate::physics::{BallBody, Physics, apply_traction, roll_ball, to_array, to_vector};
use crate::player::{PlayerId, Team};
use crate::referee::{Referee, RefereeEvent};
use crate::robot::{Fault, Motors, RobotCondition, WheelCommand, drain_battery};
use crate::state::{BallState, RobotState, WorldState};
use crate::vision::{Camera, VisionFrame};

/// Noise-stream purpose for the camera, so later purposes can be added without shifting it.
const VISION_STREAM: u64 = 1;

/// What one control step produced.
#[derive(Debug, Clone, PartialEq)]
pub struct StepOutput {
    /// The true state after the step.
    pub state: WorldState,
    /// The camera frame of the step, `None` when it was lost.
    pub vision: Option<VisionFrame>,
    /// The referee's events during the step, in order.
    pub events: Vec<RefereeEvent>,
}

/// A saved world: restoring it resumes the run exactly where it was saved.
#[derive(Clone)]
pub struct Snapshot(Core);

/// The simulated robot-soccer world.
///
/// ```
/// use hymas_sim::{League, Lineup, PlayerId, SimConfig, Team, WheelCommand, World};
///
/// let config = SimConfig::default();
/// let mut world = World::new(&config, League::Middle, &Lineup::uniform(5), 7)?;
/// let forward = WheelCommand::new(0.5, 0.5);
/// let output = world.step(&[(PlayerId::new(Team::Blue, 1), forward)])?;
/// assert_eq!(output.state.robots.len(), 10);
/// # Ok::<(), hymas_sim::SimError>(())
/// ```
pub struct World {
    pipeline: PhysicsPipeline,
    core: Core,
}

#[derive(Clone)]
struct Core {
    config: Arc<SimConfig>,
    league: League,
    physics: Physics,
    ball: BallBody,
    robots: Vec<RobotBody>,
    referee: Referee,
    camera: Camera,
    step: u64,
    blue_defends: Side,
}

#[derive(Clone)]
struct RobotBody {
    id: PlayerId,
    type_name: String,
    spec: RobotType,
    body: RigidBodyHandle,
    collider: ColliderHandle,
    motors: Motors,
    command: WheelCommand,
    condition: RobotCondition,
}

impl World {
    /// A world for `league` with `lineup` in the kick-off formation, blue defending the
    /// left goal, the ball on the centre spot. `seed` drives the camera noise.
    pub fn new(config: &SimConfig, league: League, lineup: &Lineup, seed: u64) -> Result<Self> {
        config.check()?;
        for team in [&lineup.blue, &lineup.yellow] {
            if team.len() > MAX_TEAM_SIZE {
                return Err(SimError::TeamSize {
                    size: team.len(),
                    max: MAX_TEAM_SIZE,
                });
            }
            for name in team {
                config.robot_type(name)?;
            }
        }
        let config = Arc::new(config.clone());
        let mut physics = Physics::new(&config);
        let field = config.league_spec(league).field.clone();
        physics.add_walls(&field, &config);
        let ball = physics.add_ball(&config);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(VISION_STREAM);
        let mut world = World {
            pipeline: PhysicsPipeline::new(),
            core: Core {
                league,
                physics,
                ball,
                robots: Vec::new(),
                referee: Referee::new(0),
                camera: Camera::new(rng),
                step: 0,
                blue_defends: Side::Left,
                config,
            },
        };
        for (team, types) in [(Team::Blue, &lineup.blue), (Team::Yellow, &lineup.yellow)] {
            let side = world.defended_side(team);
            for (number, name) in types.iter().enumerate() {
                let pose = kickoff_pose(&field, side, number, types.len());
                world.insert_robot(PlayerId::new(team, number as u8), name, pose)?;
            }
        }
        Ok(world)
    }

    /// Advances one control step. Robots not named in `commands` keep their last command.
    /// Every command is checked before anything moves: a NaN, an unknown robot or a robot
    /// commanded twice is an error and the world is left as it was.
    pub fn step(&mut self, commands: &[(PlayerId, WheelCommand)]) -> Result<StepOutput> {
        let mut indices = Vec::with_capacity(commands.len());
        for &(id, command) in commands {
            let index = self.robot_index(id)?;
            finite_named(|| format!("left wheel speed of robot {id}"), command.left)?;
            finite_named(|| format!("right wheel speed of robot {id}"), command.right)?;
            if indices.contains(&index) {
                return Err(SimError::DuplicateCommand(id));
            }
            indices.push(index);
        }
        for (&index, &(_, command)) in indices.iter().zip(commands) {
            self.core.robots[index].command = command;
        }
        let mut events = Vec::new();
        let substeps = self.core.config.physics.substeps;
        for substep in 1..=substeps {
            let time = (self.core.step as f64 + f64::from(substep) / f64::from(substeps))
                * self.core.config.control_dt();
            self.substep(time, &mut events);
        }
        self.core.step += 1;
        let state = self.state();
        let speed = norm(state.ball.velocity);
        let config = &self.core.config;
        self.core.referee.watch_play(
            state.time,
            state.ball.position,
            speed,
            &config.referee,
            &mut events,
        );
        let vision = self.core.camera.capture(&state, &config.vision);
        Ok(StepOutput {
            state,
            vision,
            events,
        })
    }

    fn substep(&mut self, time: f64, events: &mut Vec<RefereeEvent>) {
        let core = &mut self.core;
        let config = &core.config;
        let dt = config.physics_dt();
        for robot in &mut core.robots {
            robot.motors.update(
                robot.command,
                &robot.condition,
                &robot.spec,
                &config.battery,
                dt,
            );
            drain_battery(
                &mut robot.condition,
                robot.motors.speeds,
                &robot.spec,
                &config.battery,
                dt,
            );
            apply_traction(
                &mut core.physics.bodies,
                robot.body,
                &robot.spec,
                robot.motors.speeds,
                config.physics.gravity,
                dt,
            );
        }
        roll_ball(
            &mut core.physics.bodies,
            core.ball,
            config.ball.rolling_deceleration,
            dt,
        );
        let p = &mut core.physics;
        p.step(&mut self.pipeline);
        let ball = core.ball;
        let touching = core
            .robots
            .iter()
            .enumerate()
            .map(|(index, robot)| (index, robot.id, p.touches(ball.collider, robot.collider)));
        core.referee.watch_touches(time, touching, events);
        let position = p.bodies[ball.body].translation();
        let field = &config.league_spec(core.league).field;
        core.referee.watch_goal(
            time,
            field,
            [f64::from(position.x), f64::from(position.y)],
            config.ball.radius,
            core.blue_defends,
            events,
        );
    }

    /// The true state now.
    pub fn state(&self) -> WorldState {
        let bodies = &self.core.physics.bodies;
        let ball = &bodies[self.core.ball.body];
        WorldState {
            step: self.core.step,
            time: self.time(),
            ball: BallState {
                position: to_array(ball.translation()),
                velocity: to_array(ball.linvel()),
            },
            robots: self
                .core
                .robots
                .iter()
                .map(|robot| {
                    let body = &bodies[robot.body];
                    let [x, y] = to_array(body.translation());
                    RobotState {
                        id: robot.id,
                        robot_type: robot.type_name.clone(),
                        pose: Pose::new(x, y, f64::from(body.rotation().angle())),
                        velocity: to_array(body.linvel()),
                        angular_velocity: f64::from(body.angvel()),
                        command: robot.command,
                        wheel_speeds: robot.motors.speeds,
                        condition: robot.condition,
                    }
                })
                .collect(),
        }
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.core.step as f64 * self.core.config.control_dt()
    }

    /// The configuration the world was built with.
    pub fn config(&self) -> &SimConfig {
        &self.core.config
    }

    /// The league played.
    pub fn league(&self) -> League {
        self.core.league
    }

    /// The field played on.
    pub fn field(&self) -> &FieldGeometry {
        &self.core.config.league_spec(self.core.league).field
    }

    /// The goal `team` defends.
    pub fn defended_side(&self, team: Team) -> Side {
        match team {
            Team::Blue => self.core.blue_defends,
            Team::Yellow => self.core.blue_defends.opposite(),
        }
    }

    /// Sets which goal blue defends (yellow defends the other), as at half time.
    pub fn set_blue_defends(&mut self, side: Side) {
        self.core.blue_defends = side;
    }

    /// The type of robot `id`.
    pub fn robot_type(&self, id: PlayerId) -> Result<&RobotType> {
        Ok(&self.core.robots[self.robot_index(id)?].spec)
    }

    /// Moves the ball to `position` and sets its `velocity`.
    pub fn place_ball(&mut self, position: [f64; 2], velocity: [f64; 2]) -> Result<()> {
        let radius = self.core.config.ball.radius;
        self.check_placement("the ball", position, radius)?;
        finite("ball velocity x", velocity[0])?;
        finite("ball velocity y", velocity[1])?;
        let body = &mut self.core.physics.bodies[self.core.ball.body];
        body.set_translation(to_vector(position), true);
        body.set_linvel(to_vector(velocity), true);
        Ok(())
    }

    /// Moves robot `id` to `pose`, at rest, its wheels stopped.
    pub fn place_robot(&mut self, id: PlayerId, pose: Pose) -> Result<()> {
        let index = self.robot_index(id)?;
        let half = self.core.robots[index].spec.size / 2.0;
        self.check_placement(&format!("robot {id}"), pose.position(), half)?;
        finite(&format!("heading of robot {id}"), pose.theta)?;
        let robot = &mut self.core.robots[index];
        let body = &mut self.core.physics.bodies[robot.body];
        body.set_translation(to_vector(pose.position()), true);
        body.set_rotation(rapier2d::math::Rotation::new(pose.theta as f32), true);
        body.set_linvel(Vector::ZERO, true);
        body.set_angvel(0.0, true);
        robot.motors = Motors::default();
        robot.command = WheelCommand::STOP;
        Ok(())
    }

    /// Sets robot `id` moving at `velocity` (m/s) and `angular_velocity` (rad/s). The wheels
    /// are set turning to match the part of that motion they can produce; the sideways part
    /// is left to the tyres' friction to stop.
    pub fn set_robot_velocity(
        &mut self,
        id: PlayerId,
        velocity: [f64; 2],
        angular_velocity: f64,
    ) -> Result<()> {
        let index = self.robot_index(id)?;
        finite(&format!("velocity x of robot {id}"), velocity[0])?;
        finite(&format!("velocity y of robot {id}"), velocity[1])?;
        finite(&format!("angular velocity of robot {id}"), angular_velocity)?;
        let robot = &mut self.core.robots[index];
        let body = &mut self.core.physics.bodies[robot.body];
        body.set_linvel(to_vector(velocity), true);
        body.set_angvel(angular_velocity as f32, true);
        let theta = f64::from(body.rotation().angle());
        let forward = velocity[0] * theta.cos() + velocity[1] * theta.sin();
        let spin = angular_velocity * robot.spec.track_width / 2.0;
        robot.motors.speeds = WheelCommand::new(forward - spin, forward + spin);
        robot.command = robot.motors.speeds;
        Ok(())
    }

    /// Injects `fault` into robot `id`.
    pub fn inject_fault(&mut self, id: PlayerId, fault: Fault) -> Result<()> {
        if let Fault::WeakWheel { factor, .. } = fault {
            check_range(factor, 0.0, 1.0)
                .map_err(|range| SimError::BadFault(format!("weak-wheel factor {range}")))?;
        }
        let index = self.robot_index(id)?;
        self.core.robots[index].condition.apply(fault);
        Ok(())
    }

    /// Repairs robot `id`: powered, both wheels healthy; the battery keeps its charge.
    pub fn repair(&mut self, id: PlayerId) -> Result<()> {
        let index = self.robot_index(id)?;
        let condition = &mut self.core.robots[index].condition;
        *condition = RobotCondition {
            battery: condition.battery,
            ..RobotCondition::default()
        };
        Ok(())
    }

    /// Sets robot `id`'s battery charge, from 0 to 1.
    pub fn set_battery(&mut self, id: PlayerId, charge: f64) -> Result<()> {
        let index = self.robot_index(id)?;
        check_range(charge, 0.0, 1.0)
            .map_err(|range| SimError::BadFault(format!("battery charge {range}")))?;
        self.core.robots[index].condition.battery = charge;
        Ok(())
    }

    /// Brings a new robot of type `robot_type` onto the field at `pose` for `team`, with
    /// the next free number.
    pub fn add_robot(&mut self, team: Team, robot_type: &str, pose: Pose) -> Result<PlayerId> {
        let count = self
            .core
            .robots
            .iter()
            .filter(|r| r.id.team == team)
            .count();
        if count >= MAX_TEAM_SIZE {
            return Err(SimError::TeamSize {
                size: count + 1,
                max: MAX_TEAM_SIZE,
            });
        }
        let id = PlayerId::new(team, count as u8);
        let half = self.core.config.robot_type(robot_type)?.size / 2.0;
        self.check_placement(&format!("robot {id}"), pose.position(), half)?;
        finite(&format!("heading of robot {id}"), pose.theta)?;
        self.insert_robot(id, robot_type, pose)?;
        Ok(id)
    }

    /// Forgets the referee's memory of the ball (goal, stillness, touches), as at a kick-off.
    pub fn reset_referee(&mut self) {
        self.core.referee.reset_play();
    }

    /// Saves the whole world.
    pub fn snapshot(&self) -> Snapshot {
        Snapshot(self.core.clone())
    }

    /// Returns the world to `snapshot`; stepping on repeats the run that was saved.
    pub fn restore(&mut self, snapshot: &Snapshot) {
        self.core = snapshot.0.clone();
    }

    fn insert_robot(&mut self, id: PlayerId, type_name: &str, pose: Pose) -> Result<()> {
        let spec = self.core.config.robot_type(type_name)?.clone();
        let config = Arc::clone(&self.core.config);
        let (body, collider) = self.core.physics.add_robot(&spec, pose, &config);
        // Kept sorted blue first, then by number, so states list robots in a stable order.
        let at = self.core.robots.partition_point(|r| r.id < id);
        self.core.robots.insert(
            at,
            RobotBody {
                id,
                type_name: type_name.to_owned(),
                spec,
                body,
                collider,
                motors: Motors::default(),
                command: WheelCommand::STOP,
                condition: RobotCondition::default(),
            },
        );
        self.core.referee.add_robot();
        Ok(())
    }

    fn robot_index(&self, id: PlayerId) -> Result<usize> {
        self.core
            .robots
            .binary_search_by(|r| r.id.cmp(&id))
            .map_err(|_| SimError::UnknownRobot(id))
    }

    /// A body of `radius` may stand on the playing area or in a goal pocket, clear of the
    /// walls and corner triangles.
    fn check_placement(&self, what: &str, position: [f64; 2], radius: f64) -> Result<()> {
        let [x, y] = position;
        let outside = || SimError::OutsideField {
            what: what.to_owned(),
            x,
            y,
        };
        finite(&format!("{what} x"), x)?;
        finite(&format!("{what} y"), y)?;
        let field = self.field();
        let (hl, hw) = (field.length / 2.0, field.width / 2.0);
        let in_play = x.abs() <= hl - radius && y.abs() <= hw - radius;
        let in_corner =
            (hl - x.abs()) + (hw - y.abs()) < field.corner_triangle + radius * 2f64.sqrt();
        let in_goal =
            x.abs() <= hl + field.goal_depth - radius && y.abs() <= field.goal_width / 2.0 - radius;
        if (in_play && !in_corner) || in_goal {
            Ok(())
        } else {
            Err(outside())
        }
    }
}
