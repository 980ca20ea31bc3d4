//! The plane geometry every hymas crate shares, in metres and radians counter-clockwise from
//! +x, with no required dependency: a [`Point`] (or vector), a [`Pose`] (position and
//! heading), the [`distance`] between two positions and the [`norm`] of a vector given as
//! `[x, y]` arrays, [`wrap_angle`], the [`heading_to`] a point and the [`angle_between`] two
//! directions. The simulator, the agents runtime and the team all
//! use these, so a pose passes from one to the other unchanged. The `serde` feature derives
//! `Serialize` and `Deserialize` for the types.
//!
//! ```
//! use hymas_geom::{Point, Pose, distance, wrap_angle};
//!
//! let robot = Pose::new(0.0, 0.0, 3.0 * std::f64::consts::FRAC_PI_2);
//! assert_eq!(distance(robot.position(), [3.0, 4.0]), 5.0);
//! assert_eq!(robot.point().distance(Point::new(3.0, 4.0)), 5.0);
//! assert!((wrap_angle(robot.theta) + std::f64::consts::FRAC_PI_2).abs() < 1e-12);
//! ```
#![deny(missing_docs)]

// Every function here is `#[inline]`: they are tiny and called from other crates in the
// control loop, where a call each would cost more than the arithmetic.
mod angle;
mod distance;
mod point;
mod pose;

pub use angle::{angle_between, heading_to, wrap_angle};
pub use distance::{distance, norm};
pub use point::Point;
pub use pose::Pose;

// The README's examples run as doctests, so that they cannot go stale.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
