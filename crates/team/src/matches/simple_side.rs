//! The simple side, the baseline hymas plays against: the same world model and skills but
//! no master and no roles. The robot nearest the ball attacks; the others hold their
//! kick-off positions facing the ball.

use std::collections::BTreeMap;
use std::sync::Arc;

use hymas_geom::{distance, heading_to};
use hymas_sim::{PlayerId, Pose, RobotType, kickoff_pose, wrap_angle};

use crate::action::drive_to;
use crate::decision::skills::attack;
use crate::error::Result;
use crate::learning::ShotLog;
use crate::matches::report::SideTally;
use crate::matches::side::{MatchSide, SideContext, SideInput, SideOutput};
use crate::perception::{GameView, Mate, SharedView};
use crate::planning::plan_path;
use crate::shooting::ShotDecision;

/// Nearest robot chases the ball, the others hold fixed positions.
pub struct SimpleSide {
    colour: hymas_sim::Team,
    view: SharedView,
    shot: Arc<dyn ShotDecision>,
    shot_log: ShotLog,
    /// Each robot's decision, logged in `shot_log`, made at its first shot.
    robot_shots: BTreeMap<u8, Arc<dyn ShotDecision>>,
    /// Where each robot waits when it is not chasing.
    homes: BTreeMap<u8, Pose>,
    tally: SideTally,
}

impl SimpleSide {
    /// The side of `context.colour`, its robots at home on their kick-off spots.
    pub fn new(context: &SideContext<'_>) -> Self {
        let field = context.world.field();
        let defends = context.world.defended_side(context.colour);
        let n = context.setup.team_size;
        Self {
            colour: context.colour,
            view: context.view.clone(),
            shot: context.shot.clone(),
            shot_log: context.shot_log.clone(),
            robot_shots: BTreeMap::new(),
            homes: (0..n)
                .map(|k| (k as u8, kickoff_pose(field, defends, k, n)))
                .collect(),
            tally: SideTally::default(),
        }
    }

    /// Wheel commands taking mate `m` to `target`, round its teammates.
    fn drive(&self, view: &GameView, m: &Mate, target: Pose) -> hymas_sim::WheelCommand {
        let pose = m.estimate.pose;
        let obstacles: Vec<([f64; 2], f64)> = view
            .mates
            .iter()
            .filter(|o| o.number != m.number)
            .map(|o| (o.estimate.pose.position(), 0.1))
            .collect();
        let path = plan_path(
            pose.position(),
            target.position(),
            &obstacles,
            view.field.length,
            view.field.width,
        );
        let next = path[0];
        let waypoint = if path.len() > 1 {
            Pose::new(next[0], next[1], target.theta)
        } else {
            target
        };
        drive_to(&m.limits, pose, waypoint, m.limits.max_wheel_speed)
    }
}

impl MatchSide for SimpleSide {
    fn play(&mut self, _input: &SideInput<'_>) -> Result<SideOutput> {
        let view = GameView::read(&self.view);
        let ball = view.ball_position();
        let chaser = view
            .mates
            .iter()
            .filter(|m| m.powered)
            .min_by(|a, b| {
                let da = distance(a.estimate.pose.position(), ball);
                let db = distance(b.estimate.pose.position(), ball);
                da.total_cmp(&db)
            })
            .map(|m| m.number);
        let mut output = SideOutput::default();
        for m in view.mates.iter().filter(|m| m.powered) {
            let pose = m.estimate.pose;
            let target = if Some(m.number) == chaser {
                let shot = self
                    .robot_shots
                    .entry(m.number)
                    .or_insert_with(|| self.shot_log.for_robot(self.shot.clone(), m.number));
                attack(&view, pose, &m.limits, shot.as_ref()).pose
            } else {
                let home = self.homes.get(&m.number).copied().unwrap_or(pose);
                Pose::new(home.x, home.y, heading_to(home.position(), ball))
            };
            let wheels = self.drive(&view, m, target);
            output
                .commands
                .push((PlayerId::new(self.colour, m.number), wheels));
        }
        Ok(output)
    }

    fn robot_failed(&mut self, _number: u8, _time: f64) {}

    fn robot_joined(&mut self, number: u8, _robot_type: &RobotType, pose: Pose) -> Result<()> {
        self.homes.insert(number, pose);
        self.tally.joined.push((number, None));
        Ok(())
    }

    fn ends_changed(&mut self) {
        for home in self.homes.values_mut() {
            *home = Pose::new(
                -home.x,
                home.y,
                wrap_angle(home.theta + std::f64::consts::PI),
            );
        }
    }

    fn tally(&self) -> SideTally {
        self.tally.clone()
    }
}
