//! The ball as the team sees it: filtered from noisy, sometimes missing camera frames, and
//! its predicted rolling path.

use std::collections::VecDeque;

use hymas_geom::{distance, norm};

/// Estimates the ball's position and velocity from camera frames by a least-squares line
/// through the last few, restarting the window when the ball jumps (a kick or a bounce).
#[derive(Debug, Clone)]
pub struct BallTracker {
    window: usize,
    jump: f64,
    samples: VecDeque<(f64, [f64; 2])>,
}

impl Default for BallTracker {
    fn default() -> Self {
        Self::new(6, 0.01)
    }
}

impl BallTracker {
    /// A tracker fitting the last `window` frames, restarting when a frame lands more than
    /// `jump` metres from where the fit predicted it.
    pub fn new(window: usize, jump: f64) -> Self {
        Self {
            window: window.max(2),
            jump,
            samples: VecDeque::new(),
        }
    }

    /// Adds the ball seen at `position` at `time`.
    pub fn observe(&mut self, time: f64, position: [f64; 2]) {
        if let Some(path) = self.path_at(time)
            && distance(path.position, position) > self.jump
        {
            let last = self.samples.pop_back();
            self.samples.clear();
            self.samples.extend(last);
        }
        self.samples.push_back((time, position));
        while self.samples.len() > self.window {
            self.samples.pop_front();
        }
    }

    /// The estimated state at the newest frame, as a path rolling on with `deceleration`.
    pub fn path(&self, deceleration: f64) -> Option<BallPath> {
        let &(time, _) = self.samples.back()?;
        self.path_at(time).map(|path| BallPath {
            deceleration,
            ..path
        })
    }

    fn path_at(&self, time: f64) -> Option<BallPath> {
        let n = self.samples.len();
        if n == 0 {
            return None;
        }
        if n == 1 {
            return Some(BallPath::new(self.samples[0].1, [0.0, 0.0], 0.0));
        }
        let mean_t = self.samples.iter().map(|s| s.0).sum::<f64>() / n as f64;
        let mut fit = [(0.0, 0.0); 2];
        for axis in 0..2 {
            let mean_p = self.samples.iter().map(|s| s.1[axis]).sum::<f64>() / n as f64;
            let (mut sxy, mut sxx) = (0.0, 0.0);
            for &(t, p) in &self.samples {
                sxy += (t - mean_t) * (p[axis] - mean_p);
                sxx += (t - mean_t) * (t - mean_t);
            }
            let slope = if sxx > 0.0 { sxy / sxx } else { 0.0 };
            fit[axis] = (mean_p + slope * (time - mean_t), slope);
        }
        Some(BallPath::new(
            [fit[0].0, fit[1].0],
            [fit[0].1, fit[1].1],
            0.0,
        ))
    }
}

/// A ball rolling in a straight line, slowing at a constant rate until it stops.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallPath {
    /// Where it is now (m).
    pub position: [f64; 2],
    /// Its velocity now (m/s).
    pub velocity: [f64; 2],
    /// Rolling deceleration (m/s^2).
    pub deceleration: f64,
}

impl BallPath {
    /// A path from its parts.
    pub fn new(position: [f64; 2], velocity: [f64; 2], deceleration: f64) -> Self {
        Self {
            position,
            velocity,
            deceleration,
        }
    }

    /// Speed now (m/s).
    pub fn speed(&self) -> f64 {
        norm(self.velocity)
    }

    /// Seconds until it stops; infinite without deceleration.
    pub fn stop_time(&self) -> f64 {
        if self.deceleration > 0.0 {
            self.speed() / self.deceleration
        } else if self.speed() > 0.0 {
            f64::INFINITY
        } else {
            0.0
        }
    }

    /// Where it will be after `t` seconds.
    pub fn position_at(&self, t: f64) -> [f64; 2] {
        self.positions().at(t)
    }

    /// Its positions, with what stays the same along the path worked out once: for
    /// sampling it at many times.
    pub fn positions(&self) -> PathPositions {
        let speed = self.speed();
        PathPositions {
            path: *self,
            speed,
            stop_time: self.stop_time(),
            direction: [self.velocity[0] / speed, self.velocity[1] / speed],
        }
    }

    /// When it will cross the line `x = line` moving toward it, if it gets there.
    pub fn time_to_x(&self, line: f64) -> Option<f64> {
        let speed = self.speed();
        let vx = self.velocity[0];
        let gap = line - self.position[0];
        if speed == 0.0 || vx == 0.0 || gap.signum() != vx.signum() {
            return None;
        }
        // Distance along the path to the line, then solve s = v t - a t^2 / 2.
        let along = gap / (vx / speed);
        let a = self.deceleration;
        if a == 0.0 {
            return Some(along / speed);
        }
        let discriminant = speed * speed - 2.0 * a * along;
        (discriminant >= 0.0).then(|| (speed - discriminant.sqrt()) / a)
    }
}

/// A [`BallPath`]'s positions ([`BallPath::positions`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathPositions {
    path: BallPath,
    speed: f64,
    stop_time: f64,
    /// The unit vector of its motion (NaN at rest, and then unused).
    direction: [f64; 2],
}

impl PathPositions {
    /// The ball's speed (m/s) after `t` seconds: no faster from then on, so the ball
    /// moves no farther than this times the time.
    pub fn speed_at(&self, t: f64) -> f64 {
        let t = t.clamp(0.0, self.stop_time);
        (self.speed - self.path.deceleration * t).max(0.0)
    }

    /// Where the ball will be after `t` seconds: [`BallPath::position_at`].
    pub fn at(&self, t: f64) -> [f64; 2] {
        if self.speed == 0.0 {
            return self.path.position;
        }
        let t = t.clamp(0.0, self.stop_time);
        let travelled = self.speed * t - self.path.deceleration * t * t / 2.0;
        let [ux, uy] = self.direction;
        [
            self.path.position[0] + ux * travelled,
            self.path.position[1] + uy * travelled,
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tracker_recovers_a_constant_velocity() {
        let mut tracker = BallTracker::default();
        for k in 0..10 {
            let t = f64::from(k) / 60.0;
            tracker.observe(t, [0.1 + 1.5 * t, -0.2 + 0.5 * t]);
        }
        let path = tracker.path(0.5).unwrap();
        assert!((path.velocity[0] - 1.5).abs() < 1e-9 && (path.velocity[1] - 0.5).abs() < 1e-9);
        assert!((path.position[0] - (0.1 + 1.5 * 9.0 / 60.0)).abs() < 1e-9);
    }

    #[test]
    fn a_kick_restarts_the_window() {
        let mut tracker = BallTracker::default();
        for k in 0..6 {
            tracker.observe(f64::from(k) / 60.0, [0.0, 0.0]);
        }
        for k in 6..9 {
            let t = f64::from(k) / 60.0;
            tracker.observe(t, [2.0 * (t - 5.0 / 60.0), 0.0]);
        }
        let path = tracker.path(0.0).unwrap();
        assert!((path.velocity[0] - 2.0).abs() < 1e-6, "{path:?}");
    }

    #[test]
    fn the_path_slows_and_stops_at_v2_over_2a() {
        let path = BallPath::new([0.0, 0.0], [0.6, 0.8], 0.5);
        assert!((path.stop_time() - 2.0).abs() < 1e-12);
        let end = path.position_at(10.0);
        assert!((end[0].hypot(end[1]) - 1.0).abs() < 1e-12);
        let t = path.time_to_x(0.3).unwrap();
        assert!((path.position_at(t)[0] - 0.3).abs() < 1e-9);
        assert_eq!(path.time_to_x(0.7), None, "stops before x = 0.7");
        assert_eq!(path.time_to_x(-0.1), None, "moving away");
    }
}
