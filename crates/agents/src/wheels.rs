//! Wheel speeds of a differential-drive robot: the actuator level's output, and its
//! conversions to and from forward speed and turn rate.

use serde::{Deserialize, Serialize};

/// Left and right wheel rim speeds of a differential-drive robot, metres per second.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct WheelSpeeds {
    /// Left rim speed, m/s.
    pub left: f64,
    /// Right rim speed, m/s.
    pub right: f64,
}

impl WheelSpeeds {
    /// Both wheels still.
    pub const ZERO: WheelSpeeds = WheelSpeeds {
        left: 0.0,
        right: 0.0,
    };

    /// Wheel speeds giving forward speed `v` (m/s) and turn rate `omega` (rad/s) for wheels
    /// `track` metres apart.
    pub fn from_unicycle(v: f64, omega: f64, track: f64) -> Self {
        let half = omega * track / 2.0;
        Self {
            left: v - half,
            right: v + half,
        }
    }

    /// Forward speed (m/s) and turn rate (rad/s) for wheels `track` metres apart.
    pub fn to_unicycle(self, track: f64) -> (f64, f64) {
        (
            (self.left + self.right) / 2.0,
            (self.right - self.left) / track,
        )
    }

    /// The same command scaled down, keeping the ratio of the wheels (so the path's
    /// curvature), until no wheel is faster than `max`; NaN becomes 0.
    pub fn saturate(self, max: f64) -> Self {
        let clean = |x: f64| if x.is_finite() { x } else { 0.0 };
        let (left, right) = (clean(self.left), clean(self.right));
        let top = left.abs().max(right.abs());
        if top > max && top > 0.0 {
            let k = max / top;
            Self {
                left: left * k,
                right: right * k,
            }
        } else {
            Self { left, right }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn saturation_keeps_the_wheel_ratio_and_the_limit() {
        let w = WheelSpeeds {
            left: 2.0,
            right: -1.0,
        }
        .saturate(1.0);
        assert_eq!((w.left, w.right), (1.0, -0.5));
        let nan = WheelSpeeds {
            left: f64::NAN,
            right: 0.2,
        }
        .saturate(1.0);
        assert_eq!((nan.left, nan.right), (0.0, 0.2));
    }

    #[test]
    fn unicycle_conversion_round_trips() {
        let (v, omega) = WheelSpeeds::from_unicycle(0.5, 2.0, 0.1).to_unicycle(0.1);
        assert!((v - 0.5).abs() < 1e-12 && (omega - 2.0).abs() < 1e-12);
    }
}
