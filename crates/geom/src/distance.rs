//! Lengths of positions and vectors given as `[x, y]` arrays, the form the simulator's
//! states use.

/// The Euclidean distance between positions `a` and `b` (m).
#[inline]
pub fn distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// The length of vector `v`: a speed for a velocity (m/s).
#[inline]
pub fn norm(v: [f64; 2]) -> f64 {
    v[0].hypot(v[1])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_three_four_five_triangle() {
        assert_eq!(distance([1.0, 1.0], [4.0, 5.0]), 5.0);
        assert_eq!(norm([-3.0, 4.0]), 5.0);
    }
}
