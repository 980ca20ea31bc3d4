//! The sensor and reasoning layers of Sec. 4.1: Kalman filters that fuse noisy, sometimes
//! missing vision frames with the commanded wheel speeds into filtered positions and
//! velocities of the robots and the ball, and predict where each will be.

use std::collections::BTreeMap;

use hymas_geom::{distance, norm};
use hymas_sim::{PlayerId, Pose, VisionFrame, WheelCommand, wrap_angle};
use serde::{Deserialize, Serialize};

use crate::perception::BallPath;

/// Filter parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FilterConfig {
    /// Standard deviation of a camera position (m).
    pub position_sigma: f64,
    /// White-noise acceleration of the ball between frames (m/s^2): collisions and spin.
    pub ball_process_sigma: f64,
    /// White-noise acceleration of a robot (m/s^2).
    pub robot_process_sigma: f64,
    /// How far a commanded velocity may be from the true one (m/s): motors lag behind.
    pub command_sigma: f64,
    /// Weight of a camera heading against the command-predicted one, in (0, 1].
    pub heading_gain: f64,
    /// The ball's rolling deceleration (m/s^2), the filter's motion model.
    pub rolling_deceleration: f64,
    /// A camera position this far (m) from the prediction restarts the track: the ball was
    /// hit or placed.
    pub reset_distance: f64,
}

impl Default for FilterConfig {
    fn default() -> Self {
        Self {
            position_sigma: 0.002,
            ball_process_sigma: 3.0,
            robot_process_sigma: 6.0,
            command_sigma: 0.3,
            heading_gain: 0.5,
            rolling_deceleration: 0.5,
            reset_distance: 0.06,
        }
    }
}

/// A constant-velocity Kalman filter on one axis: state (position, velocity).
#[derive(Debug, Clone, Copy, PartialEq)]
struct AxisFilter {
    x: [f64; 2],
    p: [[f64; 2]; 2],
}

impl AxisFilter {
    fn new(position: f64, position_var: f64, velocity_var: f64) -> Self {
        Self {
            x: [position, 0.0],
            p: [[position_var, 0.0], [0.0, velocity_var]],
        }
    }

    /// Advances by `dt` under a known acceleration `accel` and white acceleration noise.
    fn predict(&mut self, dt: f64, accel: f64, sigma: f64) {
        self.x[0] += self.x[1] * dt + 0.5 * accel * dt * dt;
        self.x[1] += accel * dt;
        let p = self.p;
        let p00 = p[0][0] + dt * (p[1][0] + p[0][1]) + dt * dt * p[1][1];
        let p01 = p[0][1] + dt * p[1][1];
        let q = sigma * sigma;
        self.p = [
            [p00 + q * dt.powi(4) / 4.0, p01 + q * dt.powi(3) / 2.0],
            [p01 + q * dt.powi(3) / 2.0, p[1][1] + q * dt * dt],
        ];
    }

    /// Fuses a measurement of state component `k` with variance `r`.
    fn update(&mut self, k: usize, z: f64, r: f64) {
        let s = self.p[k][k] + r;
        if s <= 0.0 {
            return;
        }
        let gain = [self.p[0][k] / s, self.p[1][k] / s];
        let innovation = z - self.x[k];
        self.x[0] += gain[0] * innovation;
        self.x[1] += gain[1] * innovation;
        let p = self.p;
        for (i, row) in self.p.iter_mut().enumerate() {
            for (j, cell) in row.iter_mut().enumerate() {
                *cell = p[i][j] - gain[i] * p[k][j];
            }
        }
    }
}

/// A filtered position and velocity in the plane.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PlaneFilter {
    axes: [AxisFilter; 2],
}

impl PlaneFilter {
    fn new(position: [f64; 2], sigma: f64) -> Self {
        let axis = |p| AxisFilter::new(p, sigma * sigma, 1.0);
        Self {
            axes: [axis(position[0]), axis(position[1])],
        }
    }
    fn position(&self) -> [f64; 2] {
        [self.axes[0].x[0], self.axes[1].x[0]]
    }
    fn velocity(&self) -> [f64; 2] {
        [self.axes[0].x[1], self.axes[1].x[1]]
    }
    fn predict(&mut self, dt: f64, accel: [f64; 2], sigma: f64) {
        self.axes[0].predict(dt, accel[0], sigma);
        self.axes[1].predict(dt, accel[1], sigma);
    }
    fn update(&mut self, k: usize, z: [f64; 2], r: f64) {
        self.axes[0].update(k, z[0], r);
        self.axes[1].update(k, z[1], r);
    }
}

/// The filtered state of one robot.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RobotEstimate {
    /// Filtered pose.
    pub pose: Pose,
    /// Filtered velocity (m/s).
    pub velocity: [f64; 2],
    /// Turn rate from the commanded wheels (rad/s).
    pub turn_rate: f64,
    /// Seconds since the camera last saw it.
    pub unseen_for: f64,
}

impl RobotEstimate {
    /// Where the robot will be `dt` seconds from now at its present velocity.
    pub fn predict(&self, dt: f64) -> [f64; 2] {
        [
            self.pose.x + self.velocity[0] * dt,
            self.pose.y + self.velocity[1] * dt,
        ]
    }
}

#[derive(Debug, Clone)]
struct RobotTrack {
    plane: PlaneFilter,
    theta: f64,
    command: Option<(WheelCommand, f64)>,
    turn_rate: f64,
    last_seen: f64,
}

/// The team's world model: one filter per robot and one for the ball, updated once per
/// control step.
///
/// ```
/// use hymas_team::perception::{FilterConfig, WorldModel};
/// let model = WorldModel::new(FilterConfig::default());
/// assert!(model.ball().is_none());
/// ```
#[derive(Debug, Clone)]
pub struct WorldModel {
    config: FilterConfig,
    time: Option<f64>,
    ball: Option<PlaneFilter>,
    ball_seen: f64,
    robots: BTreeMap<PlayerId, RobotTrack>,
}

impl WorldModel {
    /// An empty model; it knows nothing until the first frame.
    pub fn new(config: FilterConfig) -> Self {
        Self {
            config,
            time: None,
            ball: None,
            ball_seen: 0.0,
            robots: BTreeMap::new(),
        }
    }

    /// Notes the wheel command sent to robot `id` (rim speeds, m/s) and its track width
    /// (m): the command data the next prediction uses.
    pub fn command(&mut self, id: PlayerId, wheels: WheelCommand, track_width: f64) {
        if let Some(track) = self.robots.get_mut(&id) {
            track.command = Some((wheels, track_width));
        }
    }

    /// Advances every track to `time` (s) and fuses `frame` when there is one.
    pub fn update(&mut self, time: f64, frame: Option<&VisionFrame>) {
        let c = self.config;
        let dt = self.time.map_or(0.0, |t| (time - t).max(0.0));
        self.time = Some(time);
        if let Some(ball) = &mut self.ball {
            let v = ball.velocity();
            let speed = norm(v);
            // Rolling friction as a known input, never reversing the ball.
            let decel = c.rolling_deceleration.min(speed / dt.max(1e-9));
            let accel = if speed > 1e-9 {
                [-decel * v[0] / speed, -decel * v[1] / speed]
            } else {
                [0.0, 0.0]
            };
            ball.predict(dt, accel, c.ball_process_sigma);
        }
        for track in self.robots.values_mut() {
            track.plane.predict(dt, [0.0, 0.0], c.robot_process_sigma);
            if let Some((wheels, width)) = track.command {
                track.turn_rate = (wheels.right - wheels.left) / width;
                track.theta = wrap_angle(track.theta + track.turn_rate * dt);
                let forward = (wheels.left + wheels.right) / 2.0;
                let v = [forward * track.theta.cos(), forward * track.theta.sin()];
                track.plane.update(1, v, c.command_sigma * c.command_sigma);
            }
        }
        let Some(frame) = frame else {
            return;
        };
        let r = c.position_sigma * c.position_sigma;
        match &mut self.ball {
            Some(ball) if distance(ball.position(), frame.ball) < c.reset_distance => {
                ball.update(0, frame.ball, r);
            }
            slot => {
                // A jump: keep the track's velocity guess out of it and start again.
                *slot = Some(PlaneFilter::new(frame.ball, c.position_sigma));
            }
        }
        self.ball_seen = time;
        for observation in &frame.robots {
            let track = self
                .robots
                .entry(observation.id)
                .or_insert_with(|| RobotTrack {
                    plane: PlaneFilter::new(observation.pose.position(), c.position_sigma),
                    theta: observation.pose.theta,
                    command: None,
                    turn_rate: 0.0,
                    last_seen: time,
                });
            if distance(track.plane.position(), observation.pose.position())
                > 3.0 * c.reset_distance
            {
                track.plane = PlaneFilter::new(observation.pose.position(), c.position_sigma);
                track.theta = observation.pose.theta;
            } else {
                track.plane.update(0, observation.pose.position(), r);
                let error = wrap_angle(observation.pose.theta - track.theta);
                track.theta = wrap_angle(track.theta + c.heading_gain * error);
            }
            track.last_seen = time;
        }
    }

    /// Forgets the ball's and the robots' motion, as after a placement (kick-off).
    pub fn reset(&mut self) {
        self.ball = None;
        self.robots.clear();
        self.time = None;
    }

    /// The ball's filtered position and velocity, once it has been seen.
    pub fn ball(&self) -> Option<BallPath> {
        self.ball
            .as_ref()
            .map(|b| BallPath::new(b.position(), b.velocity(), self.config.rolling_deceleration))
    }

    /// Where the ball will be `dt` seconds from now (rolling to a stop).
    pub fn predict_ball(&self, dt: f64) -> Option<[f64; 2]> {
        self.ball().map(|path| path.position_at(dt))
    }

    /// Robot `id`'s filtered state, once it has been seen.
    pub fn robot(&self, id: PlayerId) -> Option<RobotEstimate> {
        let time = self.time.unwrap_or(0.0);
        self.robots.get(&id).map(|t| {
            let [x, y] = t.plane.position();
            RobotEstimate {
                pose: Pose::new(x, y, t.theta),
                velocity: t.plane.velocity(),
                turn_rate: t.turn_rate,
                unseen_for: time - t.last_seen,
            }
        })
    }

    /// Every robot's filtered state, blue first, each team by number.
    pub fn robots(&self) -> impl Iterator<Item = (PlayerId, RobotEstimate)> + '_ {
        self.robots
            .keys()
            .filter_map(|&id| self.robot(id).map(|e| (id, e)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(time: f64, ball: [f64; 2]) -> VisionFrame {
        VisionFrame {
            frame_number: 0,
            time,
            ball,
            robots: Vec::new(),
        }
    }

    #[test]
    fn a_ball_at_constant_speed_is_tracked_without_noise() {
        let mut model = WorldModel::new(FilterConfig {
            rolling_deceleration: 0.0,
            ..FilterConfig::default()
        });
        for k in 0..120 {
            let t = k as f64 / 60.0;
            model.update(t, Some(&frame(t, [0.5 * t, 0.0])));
        }
        let ball = model.ball().unwrap();
        assert!((ball.velocity[0] - 0.5).abs() < 0.01, "{:?}", ball.velocity);
        assert!((model.predict_ball(0.1).unwrap()[0] - (0.5 * 119.0 / 60.0 + 0.05)).abs() < 0.002);
    }

    #[test]
    fn a_jump_restarts_the_ball_track() {
        let mut model = WorldModel::new(FilterConfig::default());
        model.update(0.0, Some(&frame(0.0, [0.0, 0.0])));
        model.update(1.0 / 60.0, Some(&frame(1.0 / 60.0, [0.5, 0.5])));
        assert_eq!(model.ball().unwrap().position, [0.5, 0.5]);
    }
}
