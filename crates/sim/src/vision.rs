//! The camera over the field: the true state plus seeded Gaussian noise, and lost frames.

use hymas_geom::{Pose, wrap_angle};
use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

use crate::config::VisionConfig;
use crate::player::PlayerId;
use crate::state::WorldState;

/// What the camera reports of one robot.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RobotObservation {
    /// Which robot.
    pub id: PlayerId,
    /// Its measured pose.
    pub pose: Pose,
}

/// One camera frame: noisy positions, timestamped in simulated time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VisionFrame {
    /// Frames captured since the world was built, dropped ones included.
    pub frame_number: u64,
    /// Simulated time of capture (s).
    pub time: f64,
    /// The ball's measured centre (m).
    pub ball: [f64; 2],
    /// Every robot on the field.
    pub robots: Vec<RobotObservation>,
}

/// The noise source; its stream is part of a world's snapshot.
#[derive(Debug, Clone)]
pub(crate) struct Camera {
    rng: ChaCha8Rng,
    frames: u64,
}

impl Camera {
    pub(crate) fn new(rng: ChaCha8Rng) -> Self {
        Self { rng, frames: 0 }
    }

    /// Captures `state`; `None` when the frame is lost.
    pub(crate) fn capture(
        &mut self,
        state: &WorldState,
        config: &VisionConfig,
    ) -> Option<VisionFrame> {
        let frame_number = self.frames;
        self.frames += 1;
        if !config.enabled {
            return Some(exact_frame(frame_number, state));
        }
        // The drop draw comes first and every frame draws the same count, so one lost frame
        // does not shift the noise of the frames after it.
        let dropped = self.rng.random_bool(config.drop_probability);
        let scale = config.noise_scale;
        let mut noise = |sigma: f64| {
            let unit: f64 = StandardNormal.sample(&mut self.rng);
            unit * sigma * scale
        };
        let ball = [
            state.ball.position[0] + noise(config.ball_position_sigma),
            state.ball.position[1] + noise(config.ball_position_sigma),
        ];
        let robots = state
            .robots
            .iter()
            .map(|robot| RobotObservation {
                id: robot.id,
                pose: Pose {
                    x: robot.pose.x + noise(config.robot_position_sigma),
                    y: robot.pose.y + noise(config.robot_position_sigma),
                    theta: wrap_angle(robot.pose.theta + noise(config.robot_angle_sigma)),
                },
            })
            .collect();
        (!dropped).then_some(VisionFrame {
            frame_number,
            time: state.time,
            ball,
            robots,
        })
    }
}

fn exact_frame(frame_number: u64, state: &WorldState) -> VisionFrame {
    VisionFrame {
        frame_number,
        time: state.time,
        ball: state.ball.position,
        robots: state
            .robots
            .iter()
            .map(|robot| RobotObservation {
                id: robot.id,
                pose: robot.pose,
            })
            .collect(),
    }
}
