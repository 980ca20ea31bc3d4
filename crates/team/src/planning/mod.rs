//! The planning level of Fig. 2, in each robot's reasoning agent: the [`FieldPlanner`]'s
//! path around robots, the ball and the negotiation's keep-out regions, inside the walls.

mod field_planner;

pub use field_planner::{FieldPlanner, plan_path};
