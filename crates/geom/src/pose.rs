//! A position and a heading.

use crate::point::Point;

/// A position and heading: metres, and radians counter-clockwise from +x.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Pose {
    /// x (m).
    pub x: f64,
    /// y (m).
    pub y: f64,
    /// Heading (rad); the simulator keeps its robots' in (-pi, pi].
    pub theta: f64,
}

impl Pose {
    /// A pose from its parts.
    #[inline]
    pub const fn new(x: f64, y: f64, theta: f64) -> Self {
        Self { x, y, theta }
    }

    /// The position, as an array.
    #[inline]
    pub fn position(&self) -> [f64; 2] {
        [self.x, self.y]
    }

    /// The position, as a point.
    #[inline]
    pub fn point(self) -> Point {
        Point::new(self.x, self.y)
    }

    /// Whether every component is finite.
    #[inline]
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.theta.is_finite()
    }
}
