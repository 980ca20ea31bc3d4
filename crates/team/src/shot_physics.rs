//! What the shooting protocol's physics says about a shot before it is taken: how late
//! each defender would be to the ball's path. The lab's gap rule decides on it, and
//! rbf-success reads it as inputs. It is kinematics from what the shooter sees, not a
//! simulation.

use hymas_geom::distance;
use hymas_sim::{FieldGeometry, Pose, Side};
use serde::{Deserialize, Serialize};

use crate::ball_track::BallPath;
use crate::drive::DriveLimits;
use crate::intercept::time_to_reach;
use crate::shot::shot_heading;

/// The shot and the defenders as the protocol makes them, stored with a model that reads
/// them so that the model decides the same way wherever it is loaded.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShotPhysics {
    /// The ball's speed just after the shot (m/s), as the arena measured it.
    pub shot_speed: f64,
    /// The ball's rolling deceleration (m/s^2).
    pub deceleration: f64,
    /// Centre-to-centre distance (m) at which a defender touches the ball.
    pub reach: f64,
    /// Distance from the goal centre (m) at which the defenders leave (Step 3).
    pub trigger: f64,
    /// The largest Step 3 turn A (rad).
    pub max_turn: f64,
    /// The defenders' wheels.
    pub defender: DriveLimits,
    /// The field.
    pub field: FieldGeometry,
}

impl ShotPhysics {
    /// How late (s) the defender at `pose` is for the shot at `theta_s` from `ball`, leaving
    /// when the ball crosses the trigger distance after a turn taking `turn_delay` (s):
    /// negative when it covers the shot, -1 when the ball passes within its reach where it
    /// stands, infinite when the ball never reaches the goal line.
    pub fn lateness(&self, ball: [f64; 2], theta_s: f64, pose: Pose, turn_delay: f64) -> f64 {
        let heading = shot_heading(&self.field, ball, theta_s);
        let path = BallPath::new(
            ball,
            [
                self.shot_speed * heading.cos(),
                self.shot_speed * heading.sin(),
            ],
            self.deceleration,
        );
        let goal = self.field.goal_center(Side::Right);
        let Some(arrival) = path.time_to_x(self.field.length / 2.0) else {
            return f64::NEG_INFINITY;
        };
        let step = 1.0 / 120.0;
        let mut trigger_time = 0.0;
        while trigger_time < arrival
            && distance(path.position_at(trigger_time), goal) > self.trigger
        {
            trigger_time += step;
        }
        let start = trigger_time + turn_delay;
        let mut lateness = f64::INFINITY;
        let mut t = 0.0;
        while t <= arrival {
            let point = path.position_at(t);
            if distance(point, pose.position()) <= self.reach {
                return -1.0;
            }
            if t >= start {
                let late = start + time_to_reach(pose, point, self.reach, &self.defender) - t;
                lateness = lateness.min(late);
            }
            t += step;
        }
        lateness
    }

    /// A match's shots against opponents of `opponent` on `field` with `ball`, struck at
    /// `shot_speed` (m/s): the opponents react at once and do not turn first, as nothing
    /// in a match triggers them.
    pub fn for_match(
        field: &FieldGeometry,
        ball: &hymas_sim::BallConfig,
        opponent: &hymas_sim::RobotType,
        shot_speed: f64,
    ) -> Self {
        Self {
            shot_speed,
            deceleration: ball.rolling_deceleration,
            reach: opponent.size / 2.0 + ball.radius,
            // Farther than any point of the field from the goal: they leave at the shot.
            trigger: 2.0 * (field.length + field.width),
            max_turn: 0.0,
            defender: DriveLimits::of(opponent),
            field: field.clone(),
        }
    }

    /// The gap rule's estimate: the defender turns by the mean |A| before it leaves.
    pub fn mean_turn_lateness(&self, ball: [f64; 2], theta_s: f64, pose: Pose) -> f64 {
        let delay = self.max_turn / 2.0 / self.defender.max_turn_rate();
        self.lateness(ball, theta_s, pose, delay)
    }

    /// The lateness for the defender turned by -A_max, 0 and +A_max at Step 3, each turn
    /// delaying it as the gap rule's mean turn does: the turn changes which way the robot
    /// faces, and a differential-drive robot is much slower sideways.
    pub fn turned_lateness(&self, ball: [f64; 2], theta_s: f64, pose: Pose) -> [f64; 3] {
        if self.max_turn == 0.0 {
            // No turn (a match's opponents): the three are one.
            return [self.mean_turn_lateness(ball, theta_s, pose); 3];
        }
        [-1.0, 0.0, 1.0].map(|k| {
            let turned = Pose::new(pose.x, pose.y, pose.theta + k * self.max_turn);
            self.mean_turn_lateness(ball, theta_s, turned)
        })
    }
}
