//! What the shooting protocol's physics says about a shot before it is taken: how late
//! each defender would be to the ball's path. The lab's gap rule decides on it, and
//! rbf-success reads it as inputs. It is kinematics from what the shooter sees, not a
//! simulation.

use std::sync::OnceLock;

use hymas_geom::{distance, heading_to};
use hymas_sim::{FieldGeometry, Pose, Side};
use serde::{Deserialize, Serialize};

use crate::action::DriveLimits;
use crate::perception::{BallPath, PathPositions, drive_slope, drive_time, turn_time};
use crate::shooting::shot_heading;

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
    /// Whether the defenders turn to face the ball while it rolls toward them (the
    /// protocol's Step 2), so that they leave facing the ball turned by their A, whatever
    /// heading the shooter saw, and each turn takes its own time. False (a match's
    /// opponents; models of format 2): they leave from the heading seen, every turn taking
    /// the mean turn's time.
    #[serde(default)]
    pub faces_ball: bool,
}

impl ShotPhysics {
    /// The ball's path for the shot at `theta_s` from `ball`; `None` when it never reaches
    /// the goal line.
    pub(crate) fn shot(&self, ball: [f64; 2], theta_s: f64) -> Option<Shot> {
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
        let arrival = path.time_to_x(self.field.length / 2.0)?;
        let positions = path.positions();
        let mut trigger_time = 0.0;
        while trigger_time < arrival && distance(positions.at(trigger_time), goal) > self.trigger {
            trigger_time += STEP;
        }
        Some(Shot {
            path,
            arrival,
            trigger_time,
        })
    }

    /// The heading the defender at `pose` leaves from, before its turn, for `shot`.
    fn leaving_heading(&self, shot: &Shot, pose: Pose) -> f64 {
        if self.faces_ball {
            heading_to(pose.position(), shot.path.position_at(shot.trigger_time))
        } else {
            pose.theta
        }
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
            faces_ball: false,
        }
    }

    /// How late (s) the defender at `pose` is for the shot at `theta_s` from `ball`, by the
    /// gap rule's estimate: it turns by the mean |A| before it leaves. Negative when it
    /// covers the shot; minus infinity when the ball never reaches the goal line.
    pub fn mean_turn_lateness(&self, ball: [f64; 2], theta_s: f64, pose: Pose) -> f64 {
        let [late] = self.mean_turn_lateness_of(ball, theta_s, [pose]);
        late
    }

    /// [`ShotPhysics::mean_turn_lateness`] of each of `defenders`, the ball's path worked
    /// out and walked once for all of them.
    pub fn mean_turn_lateness_of<const D: usize>(
        &self,
        ball: [f64; 2],
        theta_s: f64,
        defenders: [Pose; D],
    ) -> [f64; D] {
        let Some(shot) = self.shot(ball, theta_s) else {
            return [f64::NEG_INFINITY; D];
        };
        let leaving = defenders.map(|pose| {
            let heading = self.leaving_heading(&shot, pose);
            (pose.position(), [(heading, self.mean_turn_delay())])
        });
        shot.lateness(self, leaving, Need::ALL).map(|[late]| late)
    }

    /// The lateness of each of `defenders` turned by -A_max, 0 and +A_max at Step 3: the
    /// turn changes which way the robot faces, and a differential-drive robot is much
    /// slower sideways. The ball's path is worked out once for both.
    pub fn turned_lateness(
        &self,
        ball: [f64; 2],
        theta_s: f64,
        defenders: [Pose; 2],
    ) -> [[f64; 3]; 2] {
        match self.shot(ball, theta_s) {
            Some(shot) => self.turned_lateness_on(&shot, defenders),
            None => [[f64::NEG_INFINITY; 3]; 2],
        }
    }

    /// [`ShotPhysics::turned_lateness`] of `defenders` for `shot`, a path from
    /// [`ShotPhysics::shot`]. Each defender's lateness is its own: walked one at a time,
    /// they give the same bits as walked together.
    pub(crate) fn turned_lateness_on<const D: usize>(
        &self,
        shot: &Shot,
        defenders: [Pose; D],
    ) -> [[f64; 3]; D] {
        self.turned_lateness_needing(shot, defenders, Need::ALL)
    }

    /// The earliest of [`ShotPhysics::turned_lateness_on`]'s three latenesses of
    /// `defender`, bit for bit where it is at most `cap`; above `cap` where that is. The
    /// steps that could only lower a later turn, or a lateness above `cap`, are skipped.
    pub(crate) fn earliest_turned_lateness_on(&self, shot: &Shot, defender: Pose, cap: f64) -> f64 {
        if !finite_pose(defender) || !shot.is_finite() {
            let [lates] = self.turned_lateness_on(shot, [defender]);
            return lates.into_iter().fold(f64::INFINITY, f64::min);
        }
        let [lates] = self.turned_lateness_needing(shot, [defender], Need::earliest_up_to(cap));
        lates.into_iter().fold(f64::INFINITY, f64::min)
    }

    /// [`ShotPhysics::turned_lateness`] clamped to `range` (low, high), bit for bit. The
    /// walk skips the steps that could only move a lateness further beyond the range.
    pub fn clamped_turned_lateness(
        &self,
        ball: [f64; 2],
        theta_s: f64,
        defenders: [Pose; 2],
        (low, high): (f64, f64),
    ) -> [[f64; 3]; 2] {
        let clamp = |lates: [[f64; 3]; 2]| lates.map(|turns| turns.map(|l| l.clamp(low, high)));
        let Some(shot) = self.shot(ball, theta_s) else {
            return clamp([[f64::NEG_INFINITY; 3]; 2]);
        };
        if !shot.is_finite() || !defenders.into_iter().all(finite_pose) {
            return clamp(self.turned_lateness_on(&shot, defenders));
        }
        clamp(self.turned_lateness_needing(&shot, defenders, Need::within(low, high)))
    }

    /// Whether every one of `defenders` is later than `floor` for the shot at `theta_s`
    /// from `ball` by the gap rule's estimate: the minimum of
    /// [`ShotPhysics::mean_turn_lateness_of`] is above `floor`. The walk ends at the first
    /// defender found in time, and skips the steps that cannot bring one there.
    pub fn all_later_than<const D: usize>(
        &self,
        ball: [f64; 2],
        theta_s: f64,
        defenders: [Pose; D],
        floor: f64,
    ) -> bool {
        let plain = || {
            let lates = self.mean_turn_lateness_of(ball, theta_s, defenders);
            lates.into_iter().fold(f64::INFINITY, f64::min) > floor
        };
        let Some(shot) = self.shot(ball, theta_s) else {
            return f64::NEG_INFINITY > floor;
        };
        if !floor.is_finite() || !shot.is_finite() || !defenders.into_iter().all(finite_pose) {
            return plain();
        }
        let leaving = defenders.map(|pose| {
            let heading = self.leaving_heading(&shot, pose);
            (pose.position(), [(heading, self.mean_turn_delay())])
        });
        let lates = shot.lateness(self, leaving, Need::whether_any_up_to(floor));
        lates.into_iter().flatten().fold(f64::INFINITY, f64::min) > floor
    }

    fn turned_lateness_needing<const D: usize>(
        &self,
        shot: &Shot,
        defenders: [Pose; D],
        need: Need,
    ) -> [[f64; 3]; D] {
        if self.max_turn == 0.0 {
            // No turn (a match's opponents): the three are one.
            let at_once = defenders.map(|pose| {
                let heading = self.leaving_heading(shot, pose);
                (pose.position(), [(heading, 0.0)])
            });
            return shot.lateness(self, at_once, need).map(|[late]| [late; 3]);
        }
        let turned = defenders.map(|pose| (pose.position(), self.turns(shot, pose)));
        shot.lateness(self, turned, need)
    }

    /// The headings and delays of the defender at `pose` turned by -A_max, 0 and +A_max.
    fn turns(&self, shot: &Shot, pose: Pose) -> [(f64, f64); 3] {
        let heading = self.leaving_heading(shot, pose);
        [-1.0, 0.0, 1.0].map(|k: f64| {
            let turn = k * self.max_turn;
            let delay = if self.faces_ball {
                turn.abs() / self.defender.max_turn_rate()
            } else {
                self.mean_turn_delay()
            };
            (heading + turn, delay)
        })
    }

    /// How long the mean Step 3 turn, by half the largest, takes (s).
    fn mean_turn_delay(&self) -> f64 {
        self.max_turn / 2.0 / self.defender.max_turn_rate()
    }
}

/// Whether a pose is finite: the walks that skip steps are checked against the plain
/// walk only on finite ones, and leave the others to it.
fn finite_pose(pose: Pose) -> bool {
    [pose.x, pose.y, pose.theta].iter().all(|x| x.is_finite())
}

/// A defender's position, and the ways it may leave (heading, delay before it goes).
type Leaving<const N: usize> = ([f64; 2], [(f64, f64); N]);

/// The time step (s) paths are sampled at: the camera's rate.
const STEP: f64 = 1.0 / 120.0;

/// The walks' times, `0` then `STEP` added again and again as the walk adds it: the
/// first 4096 of them (34 s of a path, longer than any shot's).
fn step_times() -> &'static [f64] {
    static TIMES: OnceLock<Vec<f64>> = OnceLock::new();
    TIMES.get_or_init(|| {
        let mut t = 0.0;
        (0..4096)
            .map(|_| {
                let now = t;
                t += STEP;
                now
            })
            .collect()
    })
}

/// How many of [`step_times`] are no later than `arrival`: the steps a walk takes; `None`
/// when the table ends first.
fn steps_until(arrival: f64) -> Option<usize> {
    let times = step_times();
    let steps = times.partition_point(|&t| t <= arrival);
    (steps > 0 && steps < times.len()).then_some(steps)
}

/// Which latenesses a walk of [`Shot::lateness`] must get exact; the others it may leave
/// anywhere beyond what counts, and skip the steps that could only move them further.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Need {
    /// Latenesses at or below it come out exact; those above it, only above it.
    cap: f64,
    /// Latenesses above it come out exact; those at or below it, only at or below it.
    floor: f64,
    /// Only each defender's earliest over its turns comes out exact.
    earliest_only: bool,
    /// The walk ends once a defender is at or below `cap`: a covered shot is covered.
    stop_at_cap: bool,
}

impl Need {
    /// Every lateness, exact.
    pub(crate) const ALL: Need = Need {
        cap: f64::INFINITY,
        floor: f64::NEG_INFINITY,
        earliest_only: false,
        stop_at_cap: false,
    };

    /// Every lateness where it is within `floor..=cap`: what a clamp to that range needs.
    pub(crate) fn within(floor: f64, cap: f64) -> Need {
        Need {
            cap,
            floor,
            ..Need::ALL
        }
    }

    /// Each defender's earliest lateness over its turns where it is at most `cap`.
    pub(crate) fn earliest_up_to(cap: f64) -> Need {
        Need {
            cap,
            earliest_only: true,
            ..Need::ALL
        }
    }

    /// Only whether some defender is at or below `cap`.
    pub(crate) fn whether_any_up_to(cap: f64) -> Need {
        Need {
            cap,
            earliest_only: true,
            stop_at_cap: true,
            ..Need::ALL
        }
    }

    /// Below what each turn's lateness still counts, given `lateness` so far: below its
    /// own (or, when only the earliest counts, the earliest), and at most the cap; nothing
    /// counts once it is at or below the floor.
    fn counts<const N: usize>(self, lateness: &[f64; N]) -> [f64; N] {
        let count = |late: f64| {
            if late <= self.floor {
                f64::NEG_INFINITY
            } else {
                late.min(self.cap)
            }
        };
        if !self.earliest_only {
            return lateness.map(count);
        }
        let earliest = lateness.iter().copied().fold(f64::INFINITY, f64::min);
        [count(earliest); N]
    }
}

/// What the straight line of a shot says about the steps of one defender's walk: the
/// ball comes toward it until it is abreast, then moves away.
struct Passing {
    origin: [f64; 2],
    /// The unit vector of the ball's motion.
    direction: [f64; 2],
    /// The defender's position, and how far along the path it is abreast (m).
    position: [f64; 2],
    abreast: f64,
    /// A seed step (time, ball position) before the ball is abreast, out of reach.
    anchor: Option<(f64, [f64; 2])>,
    /// The last step, out of reach.
    last: Option<(f64, [f64; 2])>,
    /// The seed steps (see [`Shot::seed`]): the time, the ball's position and its distance
    /// (m) from the defender.
    seeds: Option<[(f64, [f64; 2], f64); 2]>,
}

impl Passing {
    /// Room (m, s) for rounding: the walk's values are a few ulps from the geometry's.
    const MARGIN: f64 = 1e-9;

    /// Until when (s) the steps after `t` can be skipped, for turns leaving at `starts`
    /// that count below `counts`, the ball at `point` and slowing from `speed` (m/s),
    /// `far` (m) from the defender, which `drive` (s) reaches. The path is straight.
    /// Coming toward the defender, each step before the anchor is farther than it, and
    /// its turn differs by at most the angle the path between them subtends over the turn
    /// rate: earlier than the anchor by more than that, a step is later than the anchor,
    /// which counts already. Moving away, no later step is nearer, so none is reached
    /// sooner than now; and the ball gains on the defender by at most its speed times the
    /// drive's slope here (which only falls with the distance), so a step well before the
    /// last is later than the last.
    fn skippable<const N: usize>(
        &self,
        physics: &ShotPhysics,
        (t, point, far, speed): (f64, [f64; 2], f64, f64),
        drive: Option<f64>,
        (starts, counts): (&[f64; N], &[f64; N]),
    ) -> f64 {
        let Some(drive) = drive.filter(|_| far > physics.reach + Self::MARGIN) else {
            return f64::NEG_INFINITY;
        };
        let rate = physics.defender.max_turn_rate();
        if rate.is_nan() || rate <= 0.0 {
            return f64::NEG_INFINITY;
        }
        let turn_to = |(time, anchor): (f64, [f64; 2])| {
            let a = [point[0] - self.position[0], point[1] - self.position[1]];
            let b = [anchor[0] - self.position[0], anchor[1] - self.position[1]];
            let subtended = (a[0] * b[1] - a[1] * b[0])
                .abs()
                .atan2(a[0] * b[0] + a[1] * b[1]);
            (time, subtended / rate)
        };
        if self.along(point) < self.abreast + Self::MARGIN {
            return match self.anchor.filter(|&(time, _)| time > t).map(turn_to) {
                Some((time, turn)) => time - turn - Self::MARGIN,
                None => f64::NEG_INFINITY,
            };
        }
        let until = (starts.iter().zip(counts))
            .map(|(&start, &count)| start + drive - count)
            .fold(f64::INFINITY, f64::min);
        // Moving away, the ball is reached no sooner than now; and up to the last step it
        // gains on the defender by at most its speed times the drive's slope here (which
        // only falls with the distance), so a step well before the last is later than it.
        let gain = speed * drive_slope(far, physics.reach, &physics.defender) * (1.0 + 1e-9);
        let before_last = match self.last.filter(|&(time, _)| time > t && gain < 1.0) {
            Some(last) => {
                let (time, turn) = turn_to(last);
                time - (turn + Self::MARGIN) / (1.0 - gain)
            }
            None => f64::NEG_INFINITY,
        };
        (until - Self::MARGIN).max(before_last)
    }

    /// How far along the path (m) `point` is abreast.
    fn along(&self, point: [f64; 2]) -> f64 {
        (point[0] - self.origin[0]) * self.direction[0]
            + (point[1] - self.origin[1]) * self.direction[1]
    }
}

/// A shot's ball path up to the goal line, and when the ball comes within the trigger
/// distance.
pub(crate) struct Shot {
    path: BallPath,
    arrival: f64,
    trigger_time: f64,
}

impl Shot {
    fn is_finite(&self) -> bool {
        let path = &self.path;
        (path.position.iter().chain(&path.velocity))
            .chain(&[path.deceleration, self.arrival, self.trigger_time])
            .all(|x| x.is_finite())
    }

    /// How late (s) each defender (at its position, with its turns) is for the shot, for
    /// each of its turns (heading, delay): leaving with that heading when the ball crosses
    /// the trigger distance, after a turn taking that delay (s). Negative when it covers
    /// the shot, -1 when the ball passes within its reach where it stands. A shot that
    /// never reaches the goal line has no `Shot`, and its lateness is minus infinity. One
    /// pass over the ball's path serves every defender and turn: where the ball is, and how
    /// far and in which direction from a defender, do not depend on the turn. `need` says
    /// which of the latenesses must come out exact ([`Need`]).
    fn lateness<const D: usize, const N: usize>(
        &self,
        physics: &ShotPhysics,
        defenders: [Leaving<N>; D],
        need: Need,
    ) -> [[f64; N]; D] {
        let starts = defenders.map(|(_, turns)| turns.map(|(_, delay)| self.trigger_time + delay));
        let first_starts = starts.map(|s| s.iter().copied().fold(f64::INFINITY, f64::min));
        let mut lateness = [[f64::INFINITY; N]; D];
        let mut touched = [false; D];
        // Steps before this time cannot touch a defender or lower a lateness that counts.
        let mut skip_until = [f64::NEG_INFINITY; D];
        let positions = self.path.positions();
        let passing = defenders.map(|(position, _)| self.passing(physics, &positions, position));
        if self.seed(
            physics,
            &passing,
            (&defenders, &starts),
            need,
            (&mut lateness, &mut touched),
        ) {
            return lateness;
        }
        let mut t = 0.0;
        while t <= self.arrival && !touched.iter().all(|&done| done) {
            let point = positions.at(t);
            // The ball moves no faster from here on; a margin for rounding.
            let speed = positions.speed_at(t) * (1.0 + 1e-9) + 1e-12;
            for (d, &(position, turns)) in defenders.iter().enumerate() {
                if touched[d] || t < skip_until[d] {
                    continue;
                }
                let far = distance(point, position);
                if far <= physics.reach {
                    (touched[d], lateness[d]) = (true, [-1.0; N]);
                    if need.stop_at_cap && -1.0 <= need.cap {
                        return lateness;
                    }
                    continue;
                }
                let counts = need.counts(&lateness[d]);
                let skip = |counts: &[f64; N]| {
                    self.skippable(physics, (t, far, speed), &starts[d], counts)
                };
                if t < first_starts[d] {
                    skip_until[d] = skip(&counts);
                    continue;
                }
                let drive = drive_time(far, physics.reach, &physics.defender);
                // The turn only adds to the drive: where the drive alone is no earlier than
                // the best so far, or than what counts, neither is the whole, and the
                // bearing (an atan2) is not needed.
                let mut bearing = None;
                for (((late, &start), (heading, _)), &count) in lateness[d]
                    .iter_mut()
                    .zip(&starts[d])
                    .zip(turns)
                    .zip(&counts)
                {
                    let bound = start + drive.unwrap_or(0.0) - t;
                    if t < start || bound >= *late || bound > count {
                        continue;
                    }
                    let reach = drive.map_or(0.0, |drive| {
                        let bearing = *bearing.get_or_insert_with(|| heading_to(position, point));
                        turn_time(bearing, heading, &physics.defender) + drive
                    });
                    *late = late.min(start + reach - t);
                }
                if need.stop_at_cap && lateness[d].iter().any(|&late| late <= need.cap) {
                    return lateness;
                }
                let counts = need.counts(&lateness[d]);
                let passed = passing[d].skippable(
                    physics,
                    (t, point, far, speed),
                    drive,
                    (&starts[d], &counts),
                );
                skip_until[d] = skip(&counts).max(passed);
            }
            t += STEP;
        }
        lateness
    }

    /// How the ball's straight path passes the defender at `position`: where along it the
    /// defender is abreast, the latest seed step (see [`Shot::seed`]) at which the ball is
    /// still coming toward it, and the last step.
    fn passing(
        &self,
        physics: &ShotPhysics,
        positions: &PathPositions,
        position: [f64; 2],
    ) -> Passing {
        let speed = self.path.speed();
        let mut passing = Passing {
            origin: self.path.position,
            direction: self.path.velocity.map(|v| v / speed),
            position,
            abreast: 0.0,
            anchor: None,
            last: None,
            seeds: None,
        };
        passing.abreast = passing.along(position);
        if let Some(steps) = steps_until(self.arrival) {
            let times = step_times();
            let nearest = self.nearest_step(passing.abreast, steps);
            let seeds = [times[steps - 1], times[nearest]].map(|time| {
                let point = positions.at(time);
                (time, point, distance(point, position))
            });
            let out_of_reach = seeds.map(|(time, point, far)| {
                (speed > 0.0 && far > physics.reach + Passing::MARGIN).then_some((time, point))
            });
            passing.anchor = (out_of_reach.into_iter().flatten())
                .find(|&(_, point)| passing.along(point) <= passing.abreast - Passing::MARGIN);
            passing.last = out_of_reach[0];
            passing.seeds = Some(seeds);
        }
        passing
    }

    /// Two steps first, for each defender: the last (as the ball slows toward a defender
    /// it cannot outrun, each step is earlier than the one before) and the one nearest the
    /// ball's closest approach. With their latenesses known, [`Shot::lateness`]'s walk
    /// skips what cannot come under them; the minimum is the same in any order. Whether
    /// `need` ends the walk already.
    fn seed<const D: usize, const N: usize>(
        &self,
        physics: &ShotPhysics,
        passing: &[Passing; D],
        (defenders, starts): (&[Leaving<N>; D], &[[f64; N]; D]),
        need: Need,
        (lateness, touched): (&mut [[f64; N]; D], &mut [bool; D]),
    ) -> bool {
        for (d, &(position, turns)) in defenders.iter().enumerate() {
            let Some(seeds) = passing[d].seeds else {
                return false;
            };
            for (time, point, far) in seeds {
                if far <= physics.reach {
                    (touched[d], lateness[d]) = (true, [-1.0; N]);
                    break;
                }
                let drive = drive_time(far, physics.reach, &physics.defender);
                let bearing = heading_to(position, point);
                for ((late, &start), (heading, _)) in
                    lateness[d].iter_mut().zip(&starts[d]).zip(turns)
                {
                    if time >= start {
                        let reach = drive.map_or(0.0, |drive| {
                            turn_time(bearing, heading, &physics.defender) + drive
                        });
                        *late = late.min(start + reach - time);
                    }
                }
            }
            if need.stop_at_cap && lateness[d].iter().any(|&late| late <= need.cap) {
                return true;
            }
        }
        false
    }

    /// The index, below `steps`, of the step nearest to when the ball comes closest to a
    /// defender abreast of the path `along` (m) from its start (the first step when the
    /// shot moves away from it). Any step would give the same lateness; this one is near
    /// its minimum when the ball outruns the defender.
    fn nearest_step(&self, along: f64, steps: usize) -> usize {
        let path = &self.path;
        let speed = path.speed();
        let a = path.deceleration;
        let left = speed * speed - 2.0 * a * along.max(0.0);
        let time = if a > 0.0 && left >= 0.0 {
            (speed - left.sqrt()) / a
        } else {
            along.max(0.0) / speed
        };
        let step = (time / STEP).round();
        if step.is_finite() && step >= 0.0 {
            (step as usize).min(steps - 1)
        } else {
            0
        }
    }

    /// Until when (s) the steps after `t` can be skipped for a defender `far` (m) from the
    /// ball at `t`, leaving at `starts`, whose turns count only below `counts`: the ball
    /// moves no faster than it does at `t`, so no step before then brings it within reach,
    /// and the drive (which grows with the distance, and the turn only adds to) cannot
    /// bring a turn's lateness to what counts. Doubled from one step while that holds; the
    /// margins cover rounding many times over.
    fn skippable<const N: usize>(
        &self,
        physics: &ShotPhysics,
        (t, far, speed): (f64, f64, f64),
        starts: &[f64; N],
        counts: &[f64; N],
    ) -> f64 {
        const DISTANCE_MARGIN: f64 = 1e-9;
        const TIME_MARGIN: f64 = 1e-9;
        let room = far - physics.reach - DISTANCE_MARGIN;
        let holds = |tau: f64| {
            if speed * tau >= room {
                return false;
            }
            let drive = drive_time(
                far - speed * tau - DISTANCE_MARGIN,
                physics.reach,
                &physics.defender,
            );
            starts.iter().zip(counts).all(|(&start, &count)| {
                start > t + tau + TIME_MARGIN
                    || drive.is_some_and(|drive| start + drive - (t + tau) > count + TIME_MARGIN)
            })
        };
        if !holds(STEP) {
            return f64::NEG_INFINITY;
        }
        let mut tau = STEP;
        while tau < self.arrival && holds(2.0 * tau) {
            tau *= 2.0;
        }
        t + tau - TIME_MARGIN
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use hymas_sim::{FieldGeometry, RobotType, SimConfig};

    use super::*;

    /// The middle league's kinematics with a protocol's trigger (1 m) and turns (0.6 rad).
    pub(crate) fn physics(faces_ball: bool) -> ShotPhysics {
        let sim = SimConfig::default();
        let mut physics = ShotPhysics::for_match(
            &FieldGeometry::middle_league(),
            &sim.ball,
            &RobotType::default(),
            1.2,
        );
        (physics.trigger, physics.max_turn, physics.faces_ball) = (1.0, 0.6, faces_ball);
        physics
    }

    #[test]
    fn a_defender_that_faces_the_ball_leaves_the_same_whatever_heading_was_seen() {
        let ball = [0.1, 0.05];
        let facing = physics(true);
        let seen = physics(false);
        let at = |theta| Pose::new(0.6, 0.2, theta);
        for theta_s in [-0.1, 0.0, 0.12] {
            let [a, b] = facing.turned_lateness(ball, theta_s, [at(0.0), at(2.5)]);
            assert_eq!(a, b, "theta_s {theta_s}");
            assert_eq!(
                facing.mean_turn_lateness(ball, theta_s, at(0.0)),
                facing.mean_turn_lateness(ball, theta_s, at(2.5))
            );
        }
        // As seen, the heading matters.
        let theta_s = 0.12;
        let [a, b] = seen.turned_lateness(ball, theta_s, [at(0.0), at(2.5)]);
        assert_ne!(a, b);
        // Without a turn to make, the defender facing the ball leaves at once: no later
        // than after the mean turn.
        let [[_, straight, _], _] = facing.turned_lateness(ball, theta_s, [at(0.0), at(2.5)]);
        assert!(straight <= facing.mean_turn_lateness(ball, theta_s, at(0.0)));
    }
}

#[cfg(test)]
mod one_pass {
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::tests::physics;
    use super::*;
    use crate::perception::time_to_reach;

    /// The lateness of one defender for one turn, the plain way: a pass over the path per
    /// turn, every time to reach worked out whole.
    fn plain(physics: &ShotPhysics, shot: &Shot, pose: Pose, turn_delay: f64) -> f64 {
        let start = shot.trigger_time + turn_delay;
        let mut lateness = f64::INFINITY;
        let mut t = 0.0;
        while t <= shot.arrival {
            let point = shot.path.position_at(t);
            if distance(point, pose.position()) <= physics.reach {
                return -1.0;
            }
            if t >= start {
                let reach = time_to_reach(pose, point, physics.reach, &physics.defender);
                lateness = lateness.min(start + reach - t);
            }
            t += STEP;
        }
        lateness
    }

    /// Asserts that the clamped walk gives the plain latenesses clamped to `range`, bit
    /// for bit, for the shot at `theta_s` from `ball`; the plain ones.
    fn clamped_as_plain(
        physics: &ShotPhysics,
        (ball, theta_s): ([f64; 2], f64),
        defenders: [Pose; 2],
        range: (f64, f64),
    ) -> [[f64; 3]; 2] {
        let plain = physics.turned_lateness(ball, theta_s, defenders);
        let want = plain.map(|turns| turns.map(|l| l.clamp(range.0, range.1)));
        let got = physics.clamped_turned_lateness(ball, theta_s, defenders, range);
        assert_eq!(
            got.map(|turns| turns.map(f64::to_bits)),
            want.map(|turns| turns.map(f64::to_bits)),
            "{ball:?} {theta_s} {defenders:?} {range:?}"
        );
        plain
    }

    /// `point` moved `side` (m) square off the ball's path, to its left when positive.
    fn beside(shot: &Shot, [x, y]: [f64; 2], side: f64) -> [f64; 2] {
        let [vx, vy] = shot.path.velocity;
        let speed = vx.hypot(vy);
        [x - vy / speed * side, y + vx / speed * side]
    }

    /// The protocol's physics without Step 3's turn, as a match's opponents leave.
    fn at_once() -> ShotPhysics {
        ShotPhysics {
            max_turn: 0.0,
            ..physics(false)
        }
    }

    /// [`plain`] for each of the defender at `pose`'s three turns.
    fn plain_turns(physics: &ShotPhysics, shot: &Shot, pose: Pose) -> [f64; 3] {
        let turns = if physics.max_turn == 0.0 {
            [(physics.leaving_heading(shot, pose), 0.0); 3]
        } else {
            physics.turns(shot, pose)
        };
        turns
            .map(|(heading, delay)| plain(physics, shot, Pose::new(pose.x, pose.y, heading), delay))
    }

    #[test]
    fn one_pass_for_both_defenders_and_every_turn_gives_the_plain_bits_as_does_the_mean_turn() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut covered = 0;
        for physics in [physics(true), physics(false), at_once()] {
            for k in 0..800 {
                let ball = [rng.random_range(-0.6..0.6), rng.random_range(-0.5..0.5)];
                let theta_s = rng.random_range(-0.3..0.3);
                let mut defenders = [(); 2].map(|()| {
                    Pose::new(
                        rng.random_range(0.0..1.1),
                        rng.random_range(-0.6..0.6),
                        rng.random_range(-3.2..3.2),
                    )
                });
                // Every other situation, the defenders graze the ball's path: their
                // distance from it within a few percent of the reach, where a walk that
                // skipped steps too boldly would miss the touch.
                if let (1, Some(shot)) = (k % 2, physics.shot(ball, theta_s)) {
                    let [vx, vy] = shot.path.velocity;
                    let speed = vx.hypot(vy);
                    for pose in &mut defenders {
                        let [x, y] = shot.path.position_at(rng.random_range(0.0..shot.arrival));
                        let side = physics.reach * rng.random_range(0.97..1.03);
                        let side = if rng.random::<bool>() { side } else { -side };
                        (pose.x, pose.y) = (x - vy / speed * side, y + vx / speed * side);
                    }
                }
                let got = physics.turned_lateness(ball, theta_s, defenders);
                let both = physics.mean_turn_lateness_of(ball, theta_s, defenders);
                let each = defenders.map(|pose| physics.mean_turn_lateness(ball, theta_s, pose));
                assert_eq!(both.map(f64::to_bits), each.map(f64::to_bits));
                let Some(shot) = physics.shot(ball, theta_s) else {
                    assert_eq!(got, [[f64::NEG_INFINITY; 3]; 2]);
                    continue;
                };
                let one_at_a_time = defenders.map(|pose| {
                    let [late] = physics.turned_lateness_on(&shot, [pose]);
                    late.map(f64::to_bits)
                });
                assert_eq!(got.map(|late| late.map(f64::to_bits)), one_at_a_time);
                for (pose, got) in defenders.into_iter().zip(got) {
                    let want = plain_turns(&physics, &shot, pose);
                    assert_eq!(got.map(f64::to_bits), want.map(f64::to_bits), "{pose:?}");
                    let leaving = Pose::new(pose.x, pose.y, physics.leaving_heading(&shot, pose));
                    assert_eq!(
                        physics.mean_turn_lateness(ball, theta_s, pose).to_bits(),
                        plain(&physics, &shot, leaving, physics.mean_turn_delay()).to_bits()
                    );
                    covered += usize::from(want.iter().any(|&w| w > -1.0 && w.is_finite()));
                }
            }
        }
        // Most situations are neither a touch nor a shot that misses the line.
        assert!(covered > 1000, "{covered}");
    }

    /// The walks that need less than every lateness exact: each defender's earliest up to
    /// a cap (rbf-success's factored model), whether every defender is later than a floor
    /// (the gap rule), and every lateness clamped to a range (the joint model), against
    /// the plain walk, bit for bit where it counts.
    #[test]
    fn walks_that_need_less_agree_with_the_plain_walk_where_it_counts() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let (mut below, mut above, mut open, mut closed) = (0, 0, 0, 0);
        let (mut within, mut clamped_low, mut clamped_high) = (0, 0, 0);
        for physics in [physics(true), physics(false)] {
            for _ in 0..1500 {
                let ball = [rng.random_range(-0.6..0.6), rng.random_range(-0.5..0.5)];
                let theta_s = rng.random_range(-0.3..0.3);
                let defenders = [(); 2].map(|()| {
                    Pose::new(
                        rng.random_range(0.0..1.1),
                        rng.random_range(-0.6..0.6),
                        rng.random_range(-3.2..3.2),
                    )
                });
                for floor in [0.0, -0.2, 0.15] {
                    let plain = physics
                        .mean_turn_lateness_of(ball, theta_s, defenders)
                        .into_iter()
                        .fold(f64::INFINITY, f64::min);
                    let later = physics.all_later_than(ball, theta_s, defenders, floor);
                    assert_eq!(later, plain > floor, "{ball:?} {theta_s} {defenders:?}");
                    (open, closed) = if later {
                        (open + 1, closed)
                    } else {
                        (open, closed + 1)
                    };
                }
                let lo = rng.random_range(-1.6..0.3);
                for range in [(-1.0, 2.0), (lo, lo + rng.random_range(0.0..0.8))] {
                    let plain = clamped_as_plain(&physics, (ball, theta_s), defenders, range);
                    for late in plain.into_iter().flatten() {
                        if late < range.0 {
                            clamped_low += 1;
                        } else if late > range.1 {
                            clamped_high += 1;
                        } else {
                            within += 1;
                        }
                    }
                }
                let Some(shot) = physics.shot(ball, theta_s) else {
                    continue;
                };
                for (pose, cap) in defenders
                    .into_iter()
                    .zip([2.0, rng.random_range(-0.5..1.0)])
                {
                    let [lates] = physics.turned_lateness_on(&shot, [pose]);
                    let want = lates.into_iter().fold(f64::INFINITY, f64::min);
                    let got = physics.earliest_turned_lateness_on(&shot, pose, cap);
                    if want <= cap {
                        assert_eq!(got.to_bits(), want.to_bits(), "{pose:?} cap {cap}");
                        below += 1;
                    } else {
                        assert!(got > cap, "{pose:?} cap {cap}: {got} for {want}");
                        above += 1;
                    }
                }
            }
        }
        // Both sides of every question are asked often.
        assert!(below > 1000 && above > 300, "{below} {above}");
        assert!(open > 1000 && closed > 1000, "{open} {closed}");
        assert!(
            within > 3000 && clamped_low > 1000 && clamped_high > 1000,
            "{within} {clamped_low} {clamped_high}"
        );
    }

    /// Defenders standing on the ball's path near its end: long before the ball reaches
    /// one, it could be there more than a second early, and then the touch makes it -1.
    /// A clamp whose floor is below -1 must see the -1, not the earlier lateness.
    #[test]
    fn a_defender_the_ball_runs_into_is_touched_whatever_it_could_have_been() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut at_once = physics(false);
        at_once.max_turn = 0.0;
        let mut touched_after_early = 0;
        for physics in [physics(false), at_once, physics(true)] {
            for _ in 0..400 {
                let ball = [rng.random_range(-0.7..-0.2), rng.random_range(-0.3..0.3)];
                let theta_s = rng.random_range(-0.2..0.2);
                let Some(shot) = physics.shot(ball, theta_s) else {
                    continue;
                };
                let defenders = [(); 2].map(|()| {
                    let [x, y] = shot
                        .path
                        .position_at(shot.arrival * rng.random_range(0.6..1.0));
                    Pose::new(x, y, rng.random_range(-3.2..3.2))
                });
                let range = (rng.random_range(-2.5..-1.0), 0.5);
                let plain = clamped_as_plain(&physics, (ball, theta_s), defenders, range);
                for (pose, lates) in defenders.into_iter().zip(plain) {
                    let early = |late: f64| late < range.0;
                    let untouched = plain_untouched(&physics, &shot, pose);
                    touched_after_early +=
                        usize::from(lates == [-1.0; 3] && untouched.into_iter().any(early));
                }
            }
        }
        assert!(touched_after_early > 40, "{touched_after_early}");
    }

    /// [`plain_turns`] as if the ball went through the defender at `pose` untouched.
    fn plain_untouched(physics: &ShotPhysics, shot: &Shot, pose: Pose) -> [f64; 3] {
        let ghost = ShotPhysics {
            reach: 0.0,
            ..physics.clone()
        };
        plain_turns(&ghost, shot, pose)
    }

    /// Defenders near the ball's path, on either side of where it is abreast of them, each
    /// facing a point of the path a little before or after where it is abreast: their
    /// turn makes a step near that point earlier than the steps around it, which a walk
    /// that skips by the path's geometry must not pass over, the more so for a robot that
    /// turns slowly.
    #[test]
    fn turns_toward_a_point_of_the_path_do_not_hide_it_from_the_skips() {
        let mut rng = ChaCha8Rng::seed_from_u64(17);
        // A robot that turns slowly: its turn is most of its time to the ball.
        let mut slow_turner = at_once();
        slow_turner.defender.track_width *= 20.0;
        let mut interior = 0;
        for physics in [at_once(), slow_turner, physics(false), physics(true)] {
            for _ in 0..3000 {
                let ball = [rng.random_range(-0.7..0.3), rng.random_range(-0.4..0.4)];
                let theta_s = rng.random_range(-0.3..0.3);
                let Some(shot) = physics.shot(ball, theta_s) else {
                    continue;
                };
                let defenders = [(); 2].map(|()| {
                    // Abreast of a point of the path, or of its line before the ball.
                    let abreast = shot.arrival * rng.random_range(-0.2..1.3);
                    let [x, y] = shot.path.position_at(abreast.max(0.0));
                    let [vx, vy] = shot.path.velocity.map(|v| v * abreast.min(0.0));
                    let side = rng.random_range(0.04..0.4) * if rng.random() { 1.0 } else { -1.0 };
                    let [px, py] = beside(&shot, [x + vx, y + vy], side);
                    let facing = (abreast + rng.random_range(-0.3..0.3)).clamp(0.0, shot.arrival);
                    Pose::new(px, py, heading_to([px, py], shot.path.position_at(facing)))
                });
                let got = physics.turned_lateness_on(&shot, defenders);
                for (pose, got) in defenders.into_iter().zip(got) {
                    let want = plain_turns(&physics, &shot, pose);
                    assert_eq!(got.map(f64::to_bits), want.map(f64::to_bits), "{pose:?}");
                    interior += usize::from(want.iter().all(|&w| w > -1.0 && w.is_finite()));
                }
            }
        }
        assert!(interior > 4000, "{interior}");
    }

    /// Defenders a little off the ball's path, facing a point it will pass, where the
    /// lateness is smallest somewhere along it: the walk seeded by the last step, and
    /// skipping what cannot come under it, still finds the plain walk's bits.
    #[test]
    fn defenders_facing_where_the_ball_will_be_get_the_plain_bits() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for physics in [physics(false), at_once(), physics(true)] {
            for _ in 0..1500 {
                let ball = [rng.random_range(-0.6..0.2), rng.random_range(-0.4..0.4)];
                let theta_s = rng.random_range(-0.3..0.3);
                let Some(shot) = physics.shot(ball, theta_s) else {
                    continue;
                };
                let defenders = [(); 2].map(|()| {
                    let point = shot.path.position_at(rng.random_range(0.0..shot.arrival));
                    let side =
                        rng.random_range(0.05..0.6) * if rng.random::<bool>() { 1.0 } else { -1.0 };
                    let [px, py] = beside(&shot, point, side);
                    let later = shot.path.position_at(rng.random_range(0.0..shot.arrival));
                    let theta = heading_to([px, py], later) + rng.random_range(-0.05..0.05);
                    Pose::new(px, py, theta)
                });
                let got = physics.turned_lateness_on(&shot, defenders);
                for (pose, got) in defenders.into_iter().zip(got) {
                    let want = plain_turns(&physics, &shot, pose);
                    assert_eq!(got.map(f64::to_bits), want.map(f64::to_bits), "{pose:?}");
                    let earliest = want.into_iter().fold(f64::INFINITY, f64::min);
                    let capped = physics.earliest_turned_lateness_on(&shot, pose, 2.0);
                    if earliest <= 2.0 {
                        assert_eq!(capped.to_bits(), earliest.to_bits(), "{pose:?}");
                    }
                }
                let range = (-0.2, 0.3);
                let clamped = physics.clamped_turned_lateness(ball, theta_s, defenders, range);
                let want = got.map(|turns| turns.map(|l| l.clamp(range.0, range.1)));
                assert_eq!(
                    clamped.map(|turns| turns.map(f64::to_bits)),
                    want.map(|turns| turns.map(f64::to_bits)),
                    "{defenders:?}"
                );
            }
        }
    }
}
