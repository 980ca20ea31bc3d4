//! Angles: headings kept in one half-open turn, the heading from one point to another, and
//! the signed angle between two directions.

use std::f64::consts::{PI, TAU};

/// Wraps an angle into (-pi, pi].
#[inline]
pub fn wrap_angle(angle: f64) -> f64 {
    let wrapped = angle.rem_euclid(TAU);
    if wrapped > PI { wrapped - TAU } else { wrapped }
}

/// The heading from `from` to `to` (rad).
#[inline]
pub fn heading_to(from: [f64; 2], to: [f64; 2]) -> f64 {
    (to[1] - from[1]).atan2(to[0] - from[0])
}

/// The angle from direction `reference` to direction `direction`, counter-clockwise
/// positive, in (-pi, pi].
#[inline]
pub fn angle_between(reference: f64, direction: f64) -> f64 {
    wrap_angle(direction - reference)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_angle_stays_in_half_open_range() {
        assert_eq!(wrap_angle(PI), PI);
        assert!((wrap_angle(-PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-12);
        assert!((wrap_angle(0.1 - 4.0 * PI) - 0.1).abs() < 1e-12);
    }

    #[test]
    fn angles_are_counter_clockwise_from_the_reference() {
        assert!((angle_between(0.0, 0.5) - 0.5).abs() < 1e-12);
        assert!((angle_between(3.0, -3.0) - (2.0 * PI - 6.0)).abs() < 1e-12);
        assert!((heading_to([0.0, 0.0], [0.0, 2.0]) - PI / 2.0).abs() < 1e-12);
    }

    #[test]
    fn wrapped_angles_stay_in_the_half_open_interval() {
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(-0.5) + 0.5).abs() < 1e-12);
    }
}
