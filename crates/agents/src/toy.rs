//! Toy implementations for tests, examples and benchmarks: a kinematic 2-D world of disc
//! robots in a walled rectangle, a go-to policy, a straight-line planner, a unicycle wheel
//! controller and a distance-based benefit. No physics engine.

use hymas_geom::{Point, Pose, wrap_angle};
use hymas_roles::Task;

use crate::hierarchy::{ActionLevel, Decision, DecisionLevel, KeepOut, Plan, PlanningLevel};
use crate::id::RobotId;
use crate::knowledge::DynamicKnowledge;
use crate::master::{BenefitModel, RobotView};
use crate::message::{Claim, MotionCommand};
use crate::percept::{Contact, ContactKind, Percept};
use crate::wheels::WheelSpeeds;
use crate::world::World;

/// A robot of the toy world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToyRobot {
    /// Its number.
    pub id: RobotId,
    /// Its pose.
    pub pose: Pose,
    /// Disc radius, metres.
    pub radius: f64,
    /// Current wheel speeds.
    pub wheels: WheelSpeeds,
}

/// A contact event of the toy world: two robots or a robot and a wall starting to touch.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ToyContact {
    /// Two robots overlap (a collision).
    Robots(RobotId, RobotId),
    /// A robot touches a wall.
    Wall(RobotId),
}

/// Differential-drive discs in the rectangle |x| <= half_width, |y| <= half_height.
/// Robots pass through each other (a collision is recorded, not resolved); walls stop them.
#[derive(Debug, Clone)]
pub struct ToyWorld {
    half_width: f64,
    half_height: f64,
    track: f64,
    sense_range: f64,
    robots: Vec<ToyRobot>,
    touching: Vec<(RobotId, RobotId)>,
    at_wall: Vec<RobotId>,
    events: Vec<(u64, ToyContact)>,
    steps: u64,
}

impl ToyWorld {
    /// An empty world; wheels `track` metres apart; robots sense things within `sense_range`.
    pub fn new(half_width: f64, half_height: f64, track: f64, sense_range: f64) -> Self {
        Self {
            half_width,
            half_height,
            track,
            sense_range,
            robots: Vec::new(),
            touching: Vec::new(),
            at_wall: Vec::new(),
            events: Vec::new(),
            steps: 0,
        }
    }

    /// Adds a robot standing still.
    pub fn add_robot(&mut self, id: RobotId, pose: Pose, radius: f64) {
        self.robots.push(ToyRobot {
            id,
            pose,
            radius,
            wheels: WheelSpeeds::ZERO,
        });
    }

    /// The robot `id`.
    pub fn robot(&self, id: RobotId) -> Option<&ToyRobot> {
        self.robots.iter().find(|r| r.id == id)
    }

    /// Every contact that started, with the step it started in.
    pub fn events(&self) -> &[(u64, ToyContact)] {
        &self.events
    }

    /// How many robot-robot collisions started.
    pub fn collisions(&self) -> usize {
        self.events
            .iter()
            .filter(|(_, e)| matches!(e, ToyContact::Robots(..)))
            .count()
    }

    /// How many wall contacts started.
    pub fn wall_contacts(&self) -> usize {
        self.events
            .iter()
            .filter(|(_, e)| matches!(e, ToyContact::Wall(_)))
            .count()
    }
}

impl World for ToyWorld {
    fn sense(&mut self, robot: RobotId, percept: &mut Percept) -> bool {
        let Some(me) = self.robots.iter().find(|r| r.id == robot) else {
            return false;
        };
        percept.pose = me.pose;
        percept.contacts.clear();
        let (x, y) = (me.pose.x, me.pose.y);
        let walls = [
            Point::new(self.half_width, y),
            Point::new(-self.half_width, y),
            Point::new(x, self.half_height),
            Point::new(x, -self.half_height),
        ];
        for point in walls {
            if point.distance(me.pose.point()) <= self.sense_range {
                percept.contacts.push(Contact {
                    point,
                    radius: 0.0,
                    kind: ContactKind::Wall,
                });
            }
        }
        for other in &self.robots {
            if other.id != robot
                && other.pose.point().distance(me.pose.point()) - other.radius <= self.sense_range
            {
                percept.contacts.push(Contact {
                    point: other.pose.point(),
                    radius: other.radius,
                    kind: ContactKind::Robot(other.id),
                });
            }
        }
        true
    }

    fn actuate(&mut self, robot: RobotId, wheels: WheelSpeeds) {
        if let Some(r) = self.robots.iter_mut().find(|r| r.id == robot) {
            r.wheels = wheels;
        }
    }

    fn step(&mut self, dt: f64) {
        self.steps += 1;
        for r in &mut self.robots {
            let (v, omega) = r.wheels.to_unicycle(self.track);
            let theta = r.pose.theta + omega * dt / 2.0;
            r.pose.x += v * dt * theta.cos();
            r.pose.y += v * dt * theta.sin();
            r.pose.theta = wrap_angle(r.pose.theta + omega * dt);
            let (wx, wy) = (self.half_width - r.radius, self.half_height - r.radius);
            let touching = r.pose.x.abs() >= wx || r.pose.y.abs() >= wy;
            r.pose.x = r.pose.x.clamp(-wx, wx);
            r.pose.y = r.pose.y.clamp(-wy, wy);
            let was = self.at_wall.contains(&r.id);
            if touching && !was {
                self.at_wall.push(r.id);
                self.events.push((self.steps, ToyContact::Wall(r.id)));
            } else if !touching && was {
                self.at_wall.retain(|id| *id != r.id);
            }
        }
        for i in 0..self.robots.len() {
            for j in i + 1..self.robots.len() {
                let (a, b) = (self.robots[i], self.robots[j]);
                let pair = (a.id.min(b.id), a.id.max(b.id));
                let overlap = a.pose.point().distance(b.pose.point()) < a.radius + b.radius;
                let was = self.touching.contains(&pair);
                if overlap && !was {
                    self.touching.push(pair);
                    self.events
                        .push((self.steps, ToyContact::Robots(pair.0, pair.1)));
                } else if !overlap && was {
                    self.touching.retain(|p| *p != pair);
                }
            }
        }
    }
}

/// Decision level: go to the site of the robot's role; without a role, to its first
/// objective; otherwise hold position. Claims `claim` in negotiations.
#[derive(Debug, Clone)]
pub struct GoToPolicy {
    /// Where each task is done.
    pub sites: Vec<(String, Pose)>,
    /// Speed limit, m/s.
    pub speed: f64,
    /// The claim in negotiations.
    pub claim: Claim,
}

impl DecisionLevel for GoToPolicy {
    fn decide(&mut self, kb: &DynamicKnowledge) -> Decision {
        let site = kb
            .role
            .as_ref()
            .and_then(|role| self.sites.iter().find(|(t, _)| t == role))
            .map(|(_, p)| *p);
        let (skill, target) = match (site, kb.objectives.first()) {
            (Some(site), _) => ("go_to_site", site),
            (None, Some(goal)) => ("go_to_objective", *goal),
            (None, None) => ("hold", kb.pose),
        };
        let arrived = target.point().distance(kb.pose.point()) < 0.05;
        Decision {
            skill: skill.to_owned(),
            target,
            speed: self.speed,
            stage: usize::from(arrived && skill != "hold"),
            claim: self.claim,
        }
    }
}

/// Planning level: straight to the target; when the segment enters a keep-out region,
/// stop `stop_margin` metres before it (wait), unless already inside and moving on
/// takes the robot out.
#[derive(Debug, Clone, Copy)]
pub struct StraightLinePlanner {
    /// Distance kept before a keep-out region, metres.
    pub stop_margin: f64,
}

impl PlanningLevel for StraightLinePlanner {
    fn plan(&mut self, from: Pose, decision: &Decision, keep_out: &[KeepOut], plan: &mut Plan) {
        plan.speed = decision.speed;
        let (start, goal) = (from.point(), decision.target.point());
        let length = start.distance(goal);
        let clearance = |p: Point| {
            keep_out
                .iter()
                .map(|k| k.clearance(p))
                .fold(f64::INFINITY, f64::min)
        };
        let step = 0.01;
        let dir = if length > 0.0 {
            (goal - start).scale(1.0 / length)
        } else {
            Point::default()
        };
        let here = clearance(start);
        if here < 0.0 {
            // Inside: go on only if that leads out.
            if clearance(start + dir.scale(step)) > here {
                plan.waypoints.push(decision.target);
            } else {
                plan.waypoints.push(from);
            }
            return;
        }
        let mut s = 0.0;
        while s < length {
            s = (s + step).min(length);
            if clearance(start + dir.scale(s)) < 0.0 {
                let stop = (s - step - self.stop_margin).max(0.0);
                let p = start + dir.scale(stop);
                plan.waypoints.push(Pose::new(p.x, p.y, from.theta));
                return;
            }
        }
        plan.waypoints.push(decision.target);
    }
}

/// Action level: a unicycle go-to controller (turn toward the target, drive at up to the
/// command's speed, slowing within 0.5 m), for wheels `track` metres apart.
#[derive(Debug, Clone, Copy)]
pub struct UnicycleController {
    /// Distance between the wheels, metres.
    pub track: f64,
    /// Turn rate per radian of heading error, 1/s.
    pub heading_gain: f64,
    /// Within this distance (metres) of the target the robot stops.
    pub tolerance: f64,
}

impl ActionLevel for UnicycleController {
    fn wheels(&mut self, pose: Pose, command: &MotionCommand, _dt: f64) -> WheelSpeeds {
        match *command {
            MotionCommand::Stop => WheelSpeeds::ZERO,
            MotionCommand::Velocity { v, omega } => {
                WheelSpeeds::from_unicycle(v, omega, self.track)
            }
            MotionCommand::Target {
                pose: target,
                speed,
            } => {
                let d = target.point() - pose.point();
                let dist = d.norm();
                if dist < self.tolerance {
                    return WheelSpeeds::ZERO;
                }
                let error = wrap_angle(d.y.atan2(d.x) - pose.theta);
                let v = speed.min(2.0 * dist) * error.cos().max(0.0);
                WheelSpeeds::from_unicycle(v, self.heading_gain * error, self.track)
            }
        }
    }
}

/// f(rewd) and f(cost) for toy teams: each task has a reward (times the robot's health) and
/// a site; the cost is `cost_per_metre` times the robot's distance to the site.
#[derive(Debug, Clone)]
pub struct DistanceBenefit {
    /// (task, reward, site).
    pub tasks: Vec<(String, f64, Point)>,
    /// Cost of a metre of distance.
    pub cost_per_metre: f64,
}

impl BenefitModel for DistanceBenefit {
    fn reward(&self, robot: &RobotView, task: &Task) -> f64 {
        self.tasks
            .iter()
            .find(|(t, ..)| t == task.name())
            .map_or(0.0, |(_, r, _)| r * robot.health)
    }

    fn cost(&self, robot: &RobotView, task: &Task) -> f64 {
        self.tasks
            .iter()
            .find(|(t, ..)| t == task.name())
            .map_or(0.0, |(_, _, site)| {
                self.cost_per_metre * site.distance(robot.pose.point())
            })
    }
}
