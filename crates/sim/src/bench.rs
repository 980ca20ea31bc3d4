//! Workloads that time the simulator, for `hymas bench sim` and the criterion bench: a
//! chase in which every robot drives at the ball, so contacts happen all the time, run
//! through [`World`] and, for comparison, through bare rapier2d with the same bodies at the
//! same rate.

use std::time::Instant;

use hymas_geom::{Pose, wrap_angle};
use rapier2d::prelude::{PhysicsPipeline, RigidBodyHandle, Vector};

use crate::config::{RobotType, SimConfig};
use crate::error::Result;
use crate::field::{League, Side};
use crate::lineup::{Lineup, kickoff_pose};
use crate::physics::{
    Physics, ball_body, ball_collider, robot_body, robot_collider, wall_collider,
};
use crate::player::PlayerId;
use crate::robot::WheelCommand;
use crate::state::WorldState;
use crate::world::World;

/// Wheel speeds that turn `pose` toward `target` and drive at it.
pub fn drive_toward(pose: Pose, target: [f64; 2], top_speed: f64, track: f64) -> WheelCommand {
    let heading = (target[1] - pose.y).atan2(target[0] - pose.x);
    let error = wrap_angle(heading - pose.theta);
    let forward = top_speed * error.cos().max(0.0);
    let turn = (6.0 * error).clamp(-top_speed / track * 2.0, top_speed / track * 2.0);
    let spin = turn * track / 2.0;
    let scale = ((forward.abs() + spin.abs()) / top_speed).max(1.0);
    WheelCommand::new((forward - spin) / scale, (forward + spin) / scale)
}

/// The chase policy's commands for every robot in `state`.
pub fn chase_commands(world: &World, state: &WorldState) -> Vec<(PlayerId, WheelCommand)> {
    state
        .robots
        .iter()
        .map(|robot| {
            let spec = world
                .robot_type(robot.id)
                .expect("a robot in the state is on the field");
            let command = drive_toward(
                robot.pose,
                state.ball.position,
                spec.max_wheel_speed,
                spec.track_width,
            );
            (robot.id, command)
        })
        .collect()
}

/// Simulated seconds per wall second of a `team_size` a side chase through [`World`],
/// over `seconds` of simulated time. The ball goes back to the centre after a goal.
pub fn chase_realtime_factor(
    config: &SimConfig,
    league: League,
    team_size: usize,
    seconds: f64,
) -> Result<f64> {
    let mut world = World::new(config, league, &Lineup::uniform(team_size), 1)?;
    let steps = (seconds * config.physics.control_hz).round() as u64;
    let started = Instant::now();
    let mut state = world.state();
    for _ in 0..steps {
        let commands = chase_commands(&world, &state);
        let output = world.step(&commands)?;
        state = output.state;
        if !world.field().contains(state.ball.position, 0.0) {
            world.place_ball([0.0, 0.0], [0.0, 0.0])?;
        }
    }
    Ok(seconds / started.elapsed().as_secs_f64())
}

/// The same chase in bare rapier2d: the same walls, ball and robot boxes at the same
/// physics rate, each robot's velocity set straight toward the ball every control step.
/// No motors, traction, referee or camera: the floor our own work adds to.
pub fn bare_rapier_realtime_factor(
    config: &SimConfig,
    league: League,
    team_size: usize,
    seconds: f64,
) -> f64 {
    let field = &config.league_spec(league).field;
    let mut physics = Physics::new(config);
    physics.add_fixed(field.walls().into_iter().map(wall_collider));
    let (ball, _) = physics.add_body(ball_body(), ball_collider(config));
    let spec = &config.robot_types[RobotType::STANDARD];
    let mut robots: Vec<RigidBodyHandle> = Vec::new();
    for side in [Side::Left, Side::Right] {
        for index in 0..team_size {
            let pose = kickoff_pose(field, side, index, team_size);
            robots.push(physics.add_body(robot_body(pose), robot_collider(spec)).0);
        }
    }
    let mut pipeline = PhysicsPipeline::new();
    let steps = (seconds * config.physics.control_hz).round() as u64;
    let top = spec.max_wheel_speed as f32;
    let started = Instant::now();
    for _ in 0..steps {
        let bodies = &mut physics.bodies;
        let target = bodies[ball].translation();
        for &robot in &robots {
            let body = &mut bodies[robot];
            let towards = (target - body.translation()).normalize_or_zero();
            body.set_linvel(towards * top, true);
        }
        for _ in 0..config.physics.substeps {
            physics.step(&mut pipeline);
        }
        let p = physics.bodies[ball].translation();
        if p.x.abs() > field.length as f32 / 2.0 {
            physics.bodies[ball].set_translation(Vector::ZERO, true);
        }
    }
    seconds / started.elapsed().as_secs_f64()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn drive_toward_turns_toward_the_target_and_respects_top_speed() {
        let left_turn = drive_toward(Pose::new(0.0, 0.0, 0.0), [0.0, 1.0], 1.0, 0.07);
        assert!(left_turn.right > left_turn.left);
        let ahead = drive_toward(Pose::new(0.0, 0.0, 0.0), [1.0, 0.0], 1.0, 0.07);
        assert_eq!(ahead, WheelCommand::new(1.0, 1.0));
        for target in [[-1.0, 0.1], [0.3, -0.2], [0.0, -5.0]] {
            let c = drive_toward(Pose::new(0.1, 0.2, 2.0), target, 1.2, 0.068);
            assert!(c.left.abs() <= 1.2 + 1e-12 && c.right.abs() <= 1.2 + 1e-12);
        }
    }

    #[test]
    fn the_chase_brings_robots_to_the_ball() {
        let mut config = SimConfig::default();
        config.vision.enabled = false;
        let mut world = World::new(&config, League::Small, &Lineup::uniform(1), 0).unwrap();
        let mut touched = false;
        let mut state = world.state();
        for _ in 0..240 {
            let output = world.step(&chase_commands(&world, &state)).unwrap();
            touched |= output
                .events
                .iter()
                .any(|e| matches!(e, crate::RefereeEvent::BallTouched { .. }));
            state = output.state;
        }
        assert!(touched, "no robot reached the ball in 4 s");
    }
}
