//! Plane geometry shared by every agent: points, poses and wheel speeds, in metres, radians
//! and metres per second.

use serde::{Deserialize, Serialize};

/// A point or a vector in the plane, in metres (or metres per second for a velocity).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// x, metres.
    pub x: f64,
    /// y, metres.
    pub y: f64,
}

impl Point {
    /// The point (x, y).
    pub const fn new(x: f64, y: f64) -> Self {
        Self { x, y }
    }

    /// Euclidean distance to `other`.
    pub fn distance(self, other: Point) -> f64 {
        (self - other).norm()
    }

    /// Length of the vector.
    pub fn norm(self) -> f64 {
        self.x.hypot(self.y)
    }

    /// Dot product.
    pub fn dot(self, other: Point) -> f64 {
        self.x * other.x + self.y * other.y
    }

    /// The vector scaled by `k`.
    pub fn scale(self, k: f64) -> Point {
        Point::new(self.x * k, self.y * k)
    }

    /// Whether both coordinates are finite.
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite()
    }

    /// The distance from this point to the segment `a`-`b`.
    pub fn distance_to_segment(self, a: Point, b: Point) -> f64 {
        let ab = b - a;
        let len2 = ab.dot(ab);
        let t = if len2 > 0.0 {
            ((self - a).dot(ab) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        self.distance(a + ab.scale(t))
    }
}

impl std::ops::Add for Point {
    type Output = Point;
    fn add(self, o: Point) -> Point {
        Point::new(self.x + o.x, self.y + o.y)
    }
}

impl std::ops::Sub for Point {
    type Output = Point;
    fn sub(self, o: Point) -> Point {
        Point::new(self.x - o.x, self.y - o.y)
    }
}

/// A robot's pose: position in metres and heading `theta` in radians, counter-clockwise
/// from the x axis.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// x, metres.
    pub x: f64,
    /// y, metres.
    pub y: f64,
    /// Heading, radians.
    pub theta: f64,
}

impl Pose {
    /// The pose (x, y, theta).
    pub const fn new(x: f64, y: f64, theta: f64) -> Self {
        Self { x, y, theta }
    }

    /// The position.
    pub fn point(self) -> Point {
        Point::new(self.x, self.y)
    }

    /// Whether every component is finite.
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.theta.is_finite()
    }
}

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

/// `angle` wrapped into (-pi, pi].
pub fn wrap_angle(angle: f64) -> f64 {
    let two_pi = std::f64::consts::TAU;
    let mut a = angle % two_pi;
    if a <= -std::f64::consts::PI {
        a += two_pi;
    } else if a > std::f64::consts::PI {
        a -= two_pi;
    }
    a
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

    #[test]
    fn wrapped_angles_stay_in_the_half_open_interval() {
        assert!((wrap_angle(3.0 * std::f64::consts::PI) - std::f64::consts::PI).abs() < 1e-12);
        assert!((wrap_angle(-0.5) + 0.5).abs() < 1e-12);
    }
}
