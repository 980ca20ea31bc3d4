//! The shooting experiment's setup: its parameters, the random scenarios and the geometry
//! of shot angles (Section 4.3 of the paper).
//!
//! Angles are measured from the ball-to-goal-centre direction, counter-clockwise positive,
//! in radians. The attacker (blue 0) attacks the right-hand goal; the defenders are yellow 0
//! and yellow 1.

use std::f64::consts::PI;

use hymas_geom::distance;
use hymas_geom::heading_to;
use hymas_sim::{FieldGeometry, Pose, RobotType, Side};
use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::error::{LabError, Result};
use crate::protocol::{Purpose, Split, stream};

/// Every parameter of the protocol, with the choices the paper leaves open.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ShootConfig {
    /// The attacker's distance from the goal centre (m), drawn uniformly: the paper's
    /// "between 1 and 1.5 meters from goal".
    pub attacker_distance: [f64; 2],
    /// Half-angle (rad) of the cone, around the goal's axis as seen from the goal centre,
    /// that the attacker's bearing is drawn from; positions outside the field are redrawn.
    pub attacker_cone: f64,
    /// Gap (m) between the attacker's front face and the ball: "the ball just ahead of it".
    pub ball_gap: f64,
    /// The defenders' region, "between the goal and the attacker": the nearest a defender
    /// stands to the ball (m) ...
    pub defender_min_distance: f64,
    /// ... and the closest it stands to the goal line (m) ...
    pub defender_goal_clearance: f64,
    /// ... and at most this far (m) to either side of the ball-to-goal line: a defender is
    /// drawn uniformly from that rectangle between the ball and the goal.
    pub defender_lateral: f64,
    /// The least distance between the two defenders' centres (m): no overlaps.
    pub defender_separation: f64,
    /// The calibrated knob: the defenders' top wheel speed (m/s). The attacker is a
    /// standard robot.
    pub defender_max_wheel_speed: f64,
    /// Step 3 fires when the ball comes this close to the goal centre (m).
    pub trigger_distance: f64,
    /// The defenders' random turn A is drawn from [-max_turn, max_turn] (rad).
    pub max_turn: f64,
    /// A Step 3 turn counts as done within this heading error (rad).
    pub turn_tolerance: f64,
    /// The longest a Step 3 turn may take before interception starts anyway (s).
    pub turn_timeout: f64,
    /// The trial fails when this much simulated time passes after the shot (s).
    pub time_limit: f64,
    /// After the shot, a ball slower than this (m/s) has stopped.
    pub stop_speed: f64,
}

impl Default for ShootConfig {
    fn default() -> Self {
        Self {
            attacker_distance: [1.0, 1.5],
            attacker_cone: 0.6,
            ball_gap: 0.005,
            defender_min_distance: 0.25,
            defender_goal_clearance: 0.10,
            defender_lateral: 0.6,
            defender_separation: 0.13,
            defender_max_wheel_speed: 0.34375,
            trigger_distance: 1.0,
            max_turn: 45f64.to_radians(),
            turn_tolerance: 2f64.to_radians(),
            turn_timeout: 0.3,
            time_limit: 4.0,
            stop_speed: 0.03,
        }
    }
}

impl ShootConfig {
    /// Checks every value; the error names the key under `shoot.`.
    pub fn check(&self) -> Result<()> {
        let bad = |key: &str, value: f64, min: f64, max: f64| {
            (!(value.is_finite() && (min..=max).contains(&value))).then(|| LabError::Config {
                key: format!("shoot.{key}"),
                message: format!("{value} is outside the accepted range {min} to {max}"),
            })
        };
        let [near, far] = self.attacker_distance;
        let checks = [
            bad("attacker_distance[0]", near, 0.3, 2.0),
            bad("attacker_distance[1]", far, near, 2.0),
            bad("attacker_cone", self.attacker_cone, 0.0, 1.4),
            bad("ball_gap", self.ball_gap, 0.0, 0.2),
            bad(
                "defender_min_distance",
                self.defender_min_distance,
                0.1,
                near - 0.2,
            ),
            bad(
                "defender_goal_clearance",
                self.defender_goal_clearance,
                0.05,
                0.5,
            ),
            bad("defender_lateral", self.defender_lateral, 0.0, 1.0),
            bad("defender_separation", self.defender_separation, 0.11, 0.5),
            bad(
                "defender_max_wheel_speed",
                self.defender_max_wheel_speed,
                0.01,
                10.0,
            ),
            bad("trigger_distance", self.trigger_distance, 0.0, 3.0),
            bad("max_turn", self.max_turn, 0.0, PI),
            bad("turn_tolerance", self.turn_tolerance, 1e-4, 1.0),
            bad("turn_timeout", self.turn_timeout, 0.0, 5.0),
            bad("time_limit", self.time_limit, 0.1, 60.0),
            bad("stop_speed", self.stop_speed, 0.0, 1.0),
        ];
        checks.into_iter().flatten().next().map_or(Ok(()), Err)
    }

    /// The defenders' robot type: `standard` with the calibrated top speed.
    pub fn defender_type(&self, standard: &RobotType) -> RobotType {
        RobotType {
            max_wheel_speed: self.defender_max_wheel_speed,
            ..standard.clone()
        }
    }
}

/// One trial's starting placement and its Step 3 turn angles.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Scenario {
    /// Where the attacker stands, facing the goal centre, before it lines up its shot.
    pub attacker: Pose,
    /// The ball's centre (m).
    pub ball: [f64; 2],
    /// Defender 1 (yellow 0) and defender 2 (yellow 1); defender 1 is the one whose
    /// bearing from the ball is the more clockwise.
    pub defenders: [Pose; 2],
    /// Each defender's turn A at Step 3 (rad).
    pub turns: [f64; 2],
}

/// How many draws a placement may take before the region is judged too small.
const TRIES: usize = 10_000;

impl Scenario {
    /// Draws trial `index` of `split` under run `seed`.
    pub fn draw(
        config: &ShootConfig,
        field: &FieldGeometry,
        robot_size: f64,
        ball_radius: f64,
        seed: u64,
        split: Split,
        index: u64,
    ) -> Result<Self> {
        let mut rng = stream(seed, split, index, Purpose::Placement);
        let goal = field.goal_center(Side::Right);
        let half = robot_size / 2.0;
        let attacker = draw_attacker(config, field, half + 0.03, &mut rng)?;
        let facing = heading_to(attacker, goal);
        let ahead = half + ball_radius + config.ball_gap;
        let ball = [
            attacker[0] + ahead * facing.cos(),
            attacker[1] + ahead * facing.sin(),
        ];
        let placed = draw_defenders(config, field, half, ball, &mut rng)?;
        let headings = [rng.random_range(-PI..PI), rng.random_range(-PI..PI)];
        let defenders = [
            Pose::new(placed[0][0], placed[0][1], headings[0]),
            Pose::new(placed[1][0], placed[1][1], headings[1]),
        ];
        let mut turn_rng = stream(seed, split, index, Purpose::Turn);
        let turns = [
            turn_rng.random_range(-config.max_turn..=config.max_turn),
            turn_rng.random_range(-config.max_turn..=config.max_turn),
        ];
        Ok(Self {
            attacker: Pose::new(attacker[0], attacker[1], facing),
            ball,
            defenders,
            turns,
        })
    }
}

/// The attacker's position: at a drawn distance and bearing from the goal centre, at least
/// `margin` inside the field.
fn draw_attacker(
    config: &ShootConfig,
    field: &FieldGeometry,
    margin: f64,
    rng: &mut ChaCha8Rng,
) -> Result<[f64; 2]> {
    let goal = field.goal_center(Side::Right);
    for _ in 0..TRIES {
        let distance = rng.random_range(config.attacker_distance[0]..=config.attacker_distance[1]);
        let bearing = rng.random_range(-config.attacker_cone..=config.attacker_cone);
        let p = [
            goal[0] - distance * bearing.cos(),
            goal[1] + distance * bearing.sin(),
        ];
        if field.contains(p, margin) {
            return Ok(p);
        }
    }
    Err(LabError::Protocol(
        "no attacker position inside the field: widen shoot.attacker_cone or shorten shoot.attacker_distance".into(),
    ))
}

/// The two defenders' positions in the region between `ball` and the goal, defender 1 (the
/// more clockwise seen from the ball) first; `half` is a robot's half size.
fn draw_defenders(
    config: &ShootConfig,
    field: &FieldGeometry,
    half: f64,
    ball: [f64; 2],
    rng: &mut ChaCha8Rng,
) -> Result<[[f64; 2]; 2]> {
    let goal = field.goal_center(Side::Right);
    let axis = heading_to(ball, goal);
    let ball_to_goal = distance(goal, ball);
    let far = ball_to_goal - config.defender_goal_clearance;
    let mut placed: Vec<(f64, [f64; 2])> = Vec::with_capacity(2);
    for _ in 0..TRIES {
        if placed.len() == 2 {
            break;
        }
        let along = rng.random_range(0.0..=far);
        let across = rng.random_range(-config.defender_lateral..=config.defender_lateral);
        let p = [
            ball[0] + along * axis.cos() - across * axis.sin(),
            ball[1] + along * axis.sin() + across * axis.cos(),
        ];
        let angle = across.atan2(along);
        let from_ball = along.hypot(across);
        let clear_of_goal = p[0] <= field.length / 2.0 - half - 0.01;
        let apart = placed
            .iter()
            .all(|(_, q)| distance(p, *q) >= config.defender_separation);
        let clear_of_ball = from_ball >= config.defender_min_distance;
        if field.contains(p, half + 0.01) && clear_of_goal && clear_of_ball && apart {
            placed.push((angle, p));
        }
    }
    if placed.len() < 2 {
        return Err(LabError::Protocol(
            "the defenders' region has no room for two defenders: widen shoot.defender_lateral"
                .into(),
        ));
    }
    placed.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok([placed[0].1, placed[1].1])
}

#[cfg(test)]
mod tests {
    use hymas_team::shooting::{ShotFeatures, goal_mouth};

    use super::*;

    #[test]
    fn scenarios_follow_the_documented_region() {
        let config = ShootConfig::default();
        let field = FieldGeometry::middle_league();
        let goal = field.goal_center(Side::Right);
        for index in 0..500 {
            let s = Scenario::draw(&config, &field, 0.075, 0.02135, 3, Split::Collection, index)
                .unwrap();
            let d = (s.attacker.x - goal[0]).hypot(s.attacker.y - goal[1]);
            assert!((1.0..=1.5).contains(&d), "attacker at {d} m");
            let f = ShotFeatures::measure(
                &field,
                s.ball,
                [s.defenders[0].position(), s.defenders[1].position()],
            );
            assert!(f.theta_d1 <= f.theta_d2, "defender 1 is the clockwise one");
            assert!(f.d1 >= 0.25 - 1e-9 && f.d2 >= 0.25 - 1e-9);
            for a in s.turns {
                assert!(a.abs() <= config.max_turn);
            }
            let gap =
                (s.defenders[0].x - s.defenders[1].x).hypot(s.defenders[0].y - s.defenders[1].y);
            assert!(gap >= config.defender_separation);
        }
    }

    #[test]
    fn the_mouth_is_symmetric_from_the_axis_and_inset() {
        let field = FieldGeometry::middle_league();
        let (low, high) = goal_mouth(&field, [0.0, 0.0], 0.02135);
        assert!((low + high).abs() < 1e-12 && high > 0.0);
        assert!((high - (0.2 - 0.02135f64).atan2(1.1)).abs() < 1e-12);
    }
}
