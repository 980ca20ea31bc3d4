//! Field geometry as data: the playing area, its walls, corner triangles, goal pockets and
//! marked areas. The frame has its origin at the centre of the field, x along the length.

use serde::{Deserialize, Serialize};

use crate::check::Checker;

/// The two leagues hymas knows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum League {
    /// FIRA MiroSot middle league: 2.20 x 1.80 m, 5 a side.
    Middle,
    /// Small league / IEEE Very Small Size: 1.50 x 1.30 m, 3 a side.
    Small,
}

crate::text_form!(League, UnknownLeague, UnknownLeague, [
    Middle => "middle",
    Small => "small",
]);

/// A league's name that is not one.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown league \"{0}\"; expected middle or small")]
pub struct UnknownLeague(pub String);

/// One end of the field.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    /// The end at negative x.
    Left,
    /// The end at positive x.
    Right,
}

impl Side {
    /// -1 for the left end, +1 for the right.
    pub fn sign(self) -> f64 {
        match self {
            Side::Left => -1.0,
            Side::Right => 1.0,
        }
    }

    /// The other end.
    pub fn opposite(self) -> Side {
        match self {
            Side::Left => Side::Right,
            Side::Right => Side::Left,
        }
    }
}

/// A rectangle marked in front of each goal, centred on the goal's axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MarkedArea {
    /// Extent along y (m).
    pub width: f64,
    /// Extent from the goal line into the field (m).
    pub depth: f64,
}

/// The field: every length in metres.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FieldGeometry {
    /// Goal line to goal line.
    pub length: f64,
    /// Side wall to side wall.
    pub width: f64,
    /// Thickness of the walls around the field and the goals.
    pub wall_thickness: f64,
    /// Length of each leg of the right-angled triangle filling every corner.
    pub corner_triangle: f64,
    /// Distance between the goal posts.
    pub goal_width: f64,
    /// Depth of the goal pocket behind the goal line.
    pub goal_depth: f64,
    /// The goal area, where the league has one.
    pub goal_area: Option<MarkedArea>,
    /// The penalty area (the middle league adds an arc, not modelled).
    pub penalty_area: MarkedArea,
    /// Radius of the centre circle.
    pub center_circle_radius: f64,
}

/// A solid part of the field's boundary, for building colliders and drawing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum WallShape {
    /// An axis-aligned box: centre and half extents.
    Box {
        /// Centre (x, y).
        center: [f64; 2],
        /// Half extents (x, y).
        half_extents: [f64; 2],
    },
    /// A triangle, counter-clockwise.
    Triangle {
        /// The three corners.
        corners: [[f64; 2]; 3],
    },
}

impl FieldGeometry {
    /// The FIRA MiroSot middle league field.
    pub fn middle_league() -> Self {
        Self {
            length: 2.20,
            width: 1.80,
            wall_thickness: 0.025,
            corner_triangle: 0.07,
            goal_width: 0.40,
            goal_depth: 0.15,
            goal_area: Some(MarkedArea {
                width: 0.50,
                depth: 0.15,
            }),
            penalty_area: MarkedArea {
                width: 0.80,
                depth: 0.35,
            },
            center_circle_radius: 0.25,
        }
    }

    /// The small league (IEEE Very Small Size) field.
    pub fn small_league() -> Self {
        Self {
            length: 1.50,
            width: 1.30,
            wall_thickness: 0.025,
            corner_triangle: 0.07,
            goal_width: 0.40,
            goal_depth: 0.10,
            goal_area: None,
            penalty_area: MarkedArea {
                width: 0.70,
                depth: 0.15,
            },
            center_circle_radius: 0.20,
        }
    }

    /// x of the goal line at `side`.
    pub fn goal_line_x(&self, side: Side) -> f64 {
        side.sign() * self.length / 2.0
    }

    /// The centre of the goal mouth at `side`.
    pub fn goal_center(&self, side: Side) -> [f64; 2] {
        [self.goal_line_x(side), 0.0]
    }

    /// Whether a ball of `radius` centred at `position` has wholly crossed the goal line
    /// at `side` between the posts: the league's goal rule.
    pub fn ball_in_goal(&self, side: Side, position: [f64; 2], radius: f64) -> bool {
        let [x, y] = position;
        let past_line = side.sign() * x > self.length / 2.0 + radius;
        let between_posts = y.abs() < self.goal_width / 2.0;
        past_line && between_posts
    }

    /// Whether `position` is on the playing area (inside the walls, goals excluded), with
    /// `margin` kept from the walls.
    pub fn contains(&self, position: [f64; 2], margin: f64) -> bool {
        let [x, y] = position;
        x.abs() <= self.length / 2.0 - margin && y.abs() <= self.width / 2.0 - margin
    }

    /// Every solid piece of the boundary: side walls, end walls beside the goals, each goal
    /// pocket's back and side walls, and the four corner triangles.
    pub fn walls(&self) -> Vec<WallShape> {
        let (hl, hw, t) = (self.length / 2.0, self.width / 2.0, self.wall_thickness);
        let (hg, depth) = (self.goal_width / 2.0, self.goal_depth);
        let mut walls = Vec::with_capacity(14);
        for sy in [-1.0, 1.0] {
            walls.push(WallShape::Box {
                center: [0.0, sy * (hw + t / 2.0)],
                half_extents: [hl + t, t / 2.0],
            });
        }
        for sx in [-1.0, 1.0] {
            for sy in [-1.0, 1.0] {
                // End wall from the post to the side wall.
                walls.push(WallShape::Box {
                    center: [sx * (hl + t / 2.0), sy * (hg + hw) / 2.0],
                    half_extents: [t / 2.0, (hw - hg) / 2.0],
                });
                // Goal pocket side wall, from the goal line to the back.
                walls.push(WallShape::Box {
                    center: [sx * (hl + depth / 2.0), sy * (hg + t / 2.0)],
                    half_extents: [depth / 2.0, t / 2.0],
                });
                // Corner triangle; corners counter-clockwise whatever the quadrant.
                let c = self.corner_triangle;
                let corner = [sx * hl, sy * hw];
                let along_x = [sx * (hl - c), sy * hw];
                let along_y = [sx * hl, sy * (hw - c)];
                let corners = if sx * sy > 0.0 {
                    [corner, along_x, along_y]
                } else {
                    [corner, along_y, along_x]
                };
                walls.push(WallShape::Triangle { corners });
            }
            walls.push(WallShape::Box {
                center: [sx * (hl + depth + t / 2.0), 0.0],
                half_extents: [t / 2.0, hg + t],
            });
        }
        walls
    }

    pub(crate) fn check(&self, key: &str, check: &mut Checker) {
        let k = |field: &str| format!("{key}.{field}");
        check.ranges(
            &k(""),
            &[
                ("length", self.length, 0.3, 100.0),
                ("width", self.width, 0.3, 100.0),
                ("wall_thickness", self.wall_thickness, 0.001, 1.0),
                ("corner_triangle", self.corner_triangle, 0.0, 1.0),
            ],
        );
        check.less(
            &k("corner_triangle"),
            self.corner_triangle,
            (self.width - self.goal_width) / 2.0,
            "the wall beside the goal",
        );
        check.range(&k("goal_width"), self.goal_width, 0.05, 10.0);
        check.less(
            &k("goal_width"),
            self.goal_width,
            self.width,
            "the field width",
        );
        check.range(&k("goal_depth"), self.goal_depth, 0.01, 2.0);
        let (half_length, width) = (self.length / 2.0, self.width);
        if let Some(area) = &self.goal_area {
            check.ranges(
                &k("goal_area."),
                &[
                    ("width", area.width, 0.0, width),
                    ("depth", area.depth, 0.0, half_length),
                ],
            );
        }
        let (penalty, circle) = (&self.penalty_area, self.center_circle_radius);
        check.ranges(
            &k(""),
            &[
                ("penalty_area.width", penalty.width, 0.0, width),
                ("penalty_area.depth", penalty.depth, 0.0, half_length),
                ("center_circle_radius", circle, 0.0, width / 2.0),
            ],
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn goal_needs_the_whole_ball_past_the_line_between_the_posts() {
        let field = FieldGeometry::middle_league();
        let r = 0.02135;
        let line = field.goal_line_x(Side::Right);
        assert!(
            !field.ball_in_goal(Side::Right, [line, 0.0], r),
            "on the line"
        );
        assert!(!field.ball_in_goal(Side::Right, [line + r * 0.9, 0.0], r));
        assert!(field.ball_in_goal(Side::Right, [line + r * 1.1, 0.0], r));
        assert!(
            !field.ball_in_goal(Side::Right, [line + 0.05, 0.25], r),
            "beside a post"
        );
        assert!(
            !field.ball_in_goal(Side::Left, [line + 0.05, 0.0], r),
            "wrong goal"
        );
        assert!(field.ball_in_goal(Side::Left, [-line - 0.05, 0.1], r));
    }

    #[test]
    fn triangles_are_counter_clockwise_in_every_corner() {
        for wall in FieldGeometry::small_league().walls() {
            if let WallShape::Triangle { corners: [a, b, c] } = wall {
                let cross = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
                assert!(cross > 0.0, "{a:?} {b:?} {c:?}");
            }
        }
    }
}
