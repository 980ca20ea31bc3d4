//! The master learning which of its robot types attack well, from what their attacks
//! achieved (Sec. 2 (3); the master's role-assignment knowledge, eq. (4), updated from what
//! each assignment achieved).
//!
//! The master qualifies a robot for the attacker's role by its ball control (the shooting
//! stage needs [`attacker_ball_control_needed`]); a claim can be wrong, and a wrong one
//! keeps the team's best attackers out of the role. Each reasoning agent keeps a record of
//! its robot's time as attacker and of the goals scored and conceded meanwhile
//! ([`AttackMeter`]), and reports it every [`REPORT_EVERY`] seconds of attack and when the
//! role passes on. The master's [`AttackLearner`] pools them by robot type:
//! - a type with fewer than `[team.learning] trial_minutes` of attack is on trial:
//!   qualified, whatever its claim, so that it gets to attack;
//! - after that, its goal difference per minute of attack is compared with the others': a
//!   type whose interval (z = [`Z`], pooled Poisson variance) lies below the best type's is
//!   eliminated (believed just short of the need), the rest are qualified;
//! - each change of verdict revises the attacker's ability matrix (eq. 4) of every robot of
//!   the type, and the master reassigns.

use std::collections::BTreeMap;
use std::sync::{Arc, Mutex, PoisonError};

use hymas_agents::{Experience, Learning, ModelUpdate, RobotId};
use hymas_roles::Matrix;
use hymas_sim::RobotType;
use serde::{Deserialize, Serialize};

use crate::convert::agent_id;
use crate::learning::LearningTally;
use crate::master::{attack_ability_matrices, attacker_ball_control_needed};
use crate::matches::TeamConfig;

/// Seconds of attack between two reports of a reasoning agent.
pub const REPORT_EVERY: f64 = 5.0;
/// The width, in standard errors, of the intervals a type is judged by.
pub const Z: f64 = 2.0;
/// An eliminated type is believed this much short of the attacker's need.
const SHORT_BY: f64 = 0.05;
/// A gap in a robot's clock longer than this (s) is not counted as attack.
const MAX_STEP: f64 = 0.5;

/// A stretch of a robot's time as attacker, as its reasoning agent reports it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AttackRecord {
    /// The robot's number.
    pub robot: u8,
    /// When the stretch ended (s).
    pub time: f64,
    /// Its seconds as attacker.
    pub seconds: f64,
    /// Goals its team scored meanwhile.
    pub goals_for: u32,
    /// Goals it conceded meanwhile.
    pub goals_against: u32,
}

/// An attack as a reasoning agent reports it: `{"attack": {...}}`.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct AttackReport {
    attack: AttackRecord,
}

/// An attack record as a reasoning agent reports it.
pub fn attack_experience(record: &AttackRecord) -> Experience {
    Experience {
        model_version: 0,
        content: serde_json::to_string(&AttackReport { attack: *record }).unwrap_or_default(),
    }
}

/// The attack record a report holds, if it is one (and a sane one).
pub fn attack_of(experience: &Experience) -> Option<AttackRecord> {
    serde_json::from_str::<AttackReport>(&experience.content)
        .ok()
        .map(|r| r.attack)
        .filter(|a| a.seconds.is_finite() && a.seconds > 0.0 && a.seconds <= 3600.0)
}

/// An attack under way.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Stretch {
    seconds: f64,
    last: f64,
    score: (u32, u32),
}

/// What a reasoning agent keeps of its own robot's attacking.
#[derive(Debug, Clone, PartialEq)]
pub struct AttackMeter {
    number: u8,
    stretch: Option<Stretch>,
}

impl AttackMeter {
    /// The meter of robot `number`.
    pub fn new(number: u8) -> Self {
        Self {
            number,
            stretch: None,
        }
    }

    /// One cycle at `time`, with the team's `score` (for, against), the robot attacking or
    /// not: the record to report now, if one is due.
    pub fn watch(&mut self, attacking: bool, time: f64, score: (u32, u32)) -> Option<AttackRecord> {
        let Some(mut stretch) = self.stretch.take() else {
            if attacking {
                self.stretch = Some(Stretch {
                    seconds: 0.0,
                    last: time,
                    score,
                });
            }
            return None;
        };
        let step = time - stretch.last;
        if (0.0..=MAX_STEP).contains(&step) {
            stretch.seconds += step;
        }
        stretch.last = time;
        let due = !attacking || stretch.seconds >= REPORT_EVERY;
        if !due {
            self.stretch = Some(stretch);
            return None;
        }
        if attacking {
            self.stretch = Some(Stretch {
                seconds: 0.0,
                last: time,
                score,
            });
        }
        (stretch.seconds > 0.0).then(|| AttackRecord {
            robot: self.number,
            time,
            seconds: stretch.seconds,
            goals_for: score.0.saturating_sub(stretch.score.0),
            goals_against: score.1.saturating_sub(stretch.score.1),
        })
    }
}

/// What the master concludes of a type as attacker.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// Too few minutes yet: qualified, to be tried.
    Trial,
    /// Judged as good as the best within the intervals.
    Qualified,
    /// Judged worse than the best: kept out of the role.
    Eliminated,
}

/// A type's attacks, and what the master concludes from them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AttackEstimate {
    /// Minutes its robots attacked.
    pub minutes: f64,
    /// Goals scored meanwhile.
    pub goals_for: u32,
    /// Goals conceded meanwhile.
    pub goals_against: u32,
    /// The verdict.
    pub verdict: Verdict,
    /// The ball control the master then believes it has in attack.
    pub attacker_ball_control: f64,
}

/// Each type's attacks in `records` of the robots `types` lists (number, type), and the
/// verdicts after `trial` minutes; `believed` is each type's ball control in attack before
/// any (its claim).
pub fn attack_estimates(
    types: &BTreeMap<u8, String>,
    believed: &BTreeMap<String, f64>,
    records: &[AttackRecord],
    trial: f64,
) -> BTreeMap<String, AttackEstimate> {
    let mut sums: BTreeMap<&str, (f64, u32, u32)> = believed
        .keys()
        .map(|name| (name.as_str(), (0.0, 0, 0)))
        .collect();
    for record in records {
        if let Some(name) = types.get(&record.robot)
            && let Some(sum) = sums.get_mut(name.as_str())
        {
            sum.0 += record.seconds / 60.0;
            sum.1 += record.goals_for;
            sum.2 += record.goals_against;
        }
    }
    let (minutes, goals) = sums
        .values()
        .fold((0.0, 0u32), |(m, g), s| (m + s.0, g + s.1 + s.2));
    // Goals come one at a time: a minute's goal difference has about the goals' rate as
    // its variance.
    let variance = if minutes > 0.0 {
        (f64::from(goals) / minutes).max(0.1)
    } else {
        1.0
    };
    let interval = |&(m, gf, ga): &(f64, u32, u32)| {
        let rate = (f64::from(gf) - f64::from(ga)) / m;
        let half = Z * (variance / m).sqrt();
        (rate - half, rate + half)
    };
    let judged = |s: &&(f64, u32, u32)| s.0 >= trial;
    let best_low = sums
        .values()
        .filter(judged)
        .map(|s| interval(s).0)
        .fold(f64::NEG_INFINITY, f64::max);
    let need = attacker_ball_control_needed();
    sums.iter()
        .map(|(name, sum)| {
            let verdict = if !judged(&sum) {
                Verdict::Trial
            } else if interval(sum).1 < best_low {
                Verdict::Eliminated
            } else {
                Verdict::Qualified
            };
            let claim = believed[*name];
            let attacker_ball_control = match verdict {
                Verdict::Trial | Verdict::Qualified => claim.max(need),
                Verdict::Eliminated => claim.min(need - SHORT_BY),
            };
            let estimate = AttackEstimate {
                minutes: sum.0,
                goals_for: sum.1,
                goals_against: sum.2,
                verdict,
                attacker_ball_control,
            };
            ((*name).to_owned(), estimate)
        })
        .collect()
}

/// The master's learner of which types attack well.
pub struct AttackLearner {
    /// Each founding member's number and type.
    types: BTreeMap<u8, String>,
    /// Each type as the master believes it (its claim in place of its ball control).
    believed: BTreeMap<String, RobotType>,
    /// Each type's ball control in attack before any experience.
    claimed: BTreeMap<String, f64>,
    records: Vec<AttackRecord>,
    /// Minutes of trial.
    trial: f64,
    /// Records the experience started with.
    known: usize,
    /// The ball control in attack the master assigns with, by type.
    used: BTreeMap<String, f64>,
    revised: Vec<(RobotId, Vec<Matrix>)>,
    tally: Arc<Mutex<LearningTally>>,
    /// This match's records, for its report.
    seen: Arc<Mutex<Vec<AttackRecord>>>,
}

/// A founding member as the attack learner knows it: its number, its type's name, the
/// type as the master believes it, and its ball control in attack as the master starts.
pub type AttackMember = (u8, String, RobotType, f64);

impl AttackLearner {
    /// A learner for `members` trying each type for `trial` minutes, starting from the
    /// `records` of earlier matches; the verdicts they already give are taken at the first
    /// cycle.
    pub fn new(
        members: &[AttackMember],
        (records, trial): (Vec<AttackRecord>, f64),
        tally: Arc<Mutex<LearningTally>>,
    ) -> Self {
        let mut learner = Self {
            types: members.iter().map(|m| (m.0, m.1.clone())).collect(),
            believed: members.iter().map(|m| (m.1.clone(), m.2.clone())).collect(),
            claimed: members
                .iter()
                .map(|m| (m.1.clone(), m.2.ball_control))
                .collect(),
            used: members.iter().map(|m| (m.1.clone(), m.3)).collect(),
            known: records.len(),
            records,
            trial,
            revised: Vec::new(),
            tally,
            seen: Arc::default(),
        };
        learner.revise();
        learner
    }

    /// The learner of the founding `members` (number, type) of `team`'s side: each type as
    /// its config says the master believes it, from the `records` of earlier matches.
    pub fn for_team(
        team: &TeamConfig,
        members: &[(u8, RobotType)],
        records: Vec<AttackRecord>,
        tally: Arc<Mutex<LearningTally>>,
    ) -> Self {
        let members: Vec<AttackMember> = members
            .iter()
            .map(|(k, t)| {
                let name = team.type_name(usize::from(*k)).to_owned();
                let attacking = team.attacker_ball_control_of(*k, t);
                (*k, name, team.believed_type(*k, t), attacking)
            })
            .collect();
        Self::new(&members, (records, team.learning.trial_minutes), tally)
    }

    /// The records its robots reported in this match, read by its side.
    pub fn seen(&self) -> Arc<Mutex<Vec<AttackRecord>>> {
        self.seen.clone()
    }

    /// Each type's estimate from the records so far.
    pub fn estimates(&self) -> BTreeMap<String, AttackEstimate> {
        attack_estimates(&self.types, &self.claimed, &self.records, self.trial)
    }

    /// Revises every type whose ball control in attack the verdicts change.
    fn revise(&mut self) {
        let estimates = self.estimates();
        let mut changed = 0;
        for (name, estimate) in &estimates {
            let used = self.used.get_mut(name).expect("every type has a belief");
            if estimate.attacker_ball_control == *used {
                continue;
            }
            *used = estimate.attacker_ball_control;
            changed += 1;
            // Every soccer type's matrices are built at the start; one that fails now stays.
            let Ok(matrices) = attack_ability_matrices(&self.believed[name], *used) else {
                continue;
            };
            for (&number, _) in self.types.iter().filter(|(_, n)| *n == name) {
                self.revised.push((agent_id(number), matrices.clone()));
            }
        }
        let minutes: f64 = self.records[self.known..]
            .iter()
            .map(|r| r.seconds / 60.0)
            .sum();
        let mut tally = self.tally.lock().unwrap_or_else(PoisonError::into_inner);
        tally.attack.ability_revisions += changed;
        tally.attack.attack_minutes = minutes;
        tally.attack.attacker_ball_control = self.used.clone();
    }
}

impl Learning for AttackLearner {
    fn observe(&mut self, _robot: RobotId, experience: &Experience) {
        let Some(record) = attack_of(experience) else {
            return;
        };
        self.records.push(record);
        self.seen
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .push(record);
        self.revise();
    }

    fn poll(&mut self, _cycle: u64, _time: f64) -> Option<ModelUpdate> {
        None
    }

    fn revised_abilities(&mut self) -> Vec<(RobotId, Vec<Matrix>)> {
        std::mem::take(&mut self.revised)
    }
}

/// The master's learning when it learns more than one thing: each report goes to the
/// learner it is for (attacks to the attack learner, the rest to the shot learner).
pub struct TeamLearning {
    /// The shot learner, when the team learns to shoot.
    pub shots: Option<Box<dyn Learning>>,
    /// The attack learner, when it learns which types attack well.
    pub attackers: Option<AttackLearner>,
}

impl Learning for TeamLearning {
    fn observe(&mut self, robot: RobotId, experience: &Experience) {
        if attack_of(experience).is_some() {
            if let Some(attackers) = &mut self.attackers {
                attackers.observe(robot, experience);
            }
        } else if let Some(shots) = &mut self.shots {
            shots.observe(robot, experience);
        }
    }

    fn poll(&mut self, cycle: u64, time: f64) -> Option<ModelUpdate> {
        self.shots.as_mut()?.poll(cycle, time)
    }

    fn revised_abilities(&mut self) -> Vec<(RobotId, Vec<Matrix>)> {
        self.attackers
            .as_mut()
            .map(Learning::revised_abilities)
            .unwrap_or_default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learning::TRIAL_MINUTES;

    #[test]
    fn a_meter_reports_each_stretch_of_attack_with_its_goals() {
        let mut meter = AttackMeter::new(4);
        let dt = 1.0 / 60.0;
        let mut found = Vec::new();
        // 7 s of attack (a goal for at 2 s, one against at 6 s), then 1 s of defence.
        for k in 0..480 {
            let t = f64::from(k) * dt;
            let score = (u32::from(t >= 2.0), u32::from(t >= 6.0));
            found.extend(meter.watch(t < 7.0, t, score));
        }
        assert_eq!(found.len(), 2, "{found:?}");
        assert!((found[0].seconds - REPORT_EVERY).abs() < 1e-9, "{found:?}");
        assert_eq!((found[0].goals_for, found[0].goals_against), (1, 0));
        assert!((found[1].seconds - 2.0).abs() < 0.02, "{found:?}");
        assert_eq!((found[1].goals_for, found[1].goals_against), (0, 1));
        assert!(found.iter().all(|r| r.robot == 4));
        let report = attack_experience(&found[0]);
        assert_eq!(attack_of(&report), Some(found[0]));
        let other = Experience {
            model_version: 1,
            content: "{\"shooter\": 1}".into(),
        };
        assert_eq!(attack_of(&other), None);
    }

    fn record(robot: u8, minutes: f64, goals_for: u32, goals_against: u32) -> AttackRecord {
        AttackRecord {
            robot,
            time: 0.0,
            seconds: minutes * 60.0,
            goals_for,
            goals_against,
        }
    }

    #[test]
    fn types_are_tried_then_the_clearly_worse_eliminated() {
        let types: BTreeMap<u8, String> = [(0, "a".into()), (1, "b".into()), (2, "c".into())]
            .into_iter()
            .collect();
        let believed: BTreeMap<String, f64> =
            [("a".into(), 0.4), ("b".into(), 0.9), ("c".into(), 0.5)]
                .into_iter()
                .collect();
        // Nothing known: every type on trial, qualified whatever its claim.
        let none = attack_estimates(&types, &believed, &[], TRIAL_MINUTES);
        assert!(none.values().all(|e| e.verdict == Verdict::Trial));
        assert_eq!(
            none["a"].attacker_ball_control,
            attacker_ball_control_needed()
        );
        assert_eq!(none["b"].attacker_ball_control, 0.9);
        // a: +1 a minute over 40 minutes; b: -0.5 over 40; c: 0 over 3 (still on trial).
        let records = [
            record(0, 40.0, 60, 20),
            record(1, 40.0, 10, 30),
            record(2, 3.0, 1, 1),
        ];
        let got = attack_estimates(&types, &believed, &records, TRIAL_MINUTES);
        assert_eq!(got["a"].verdict, Verdict::Qualified);
        assert_eq!(got["b"].verdict, Verdict::Eliminated);
        assert!(got["b"].attacker_ball_control < attacker_ball_control_needed());
        assert_eq!(got["c"].verdict, Verdict::Trial);
        assert_eq!((got["a"].goals_for, got["a"].goals_against), (60, 20));
        // Close rates stay qualified: b at +0.9 a minute.
        let close = [record(0, 40.0, 60, 20), record(1, 40.0, 50, 14)];
        assert_eq!(
            attack_estimates(&types, &believed, &close, TRIAL_MINUTES)["b"].verdict,
            Verdict::Qualified
        );
    }

    #[test]
    fn the_learner_revises_the_attackers_matrix_of_a_types_robots() {
        let (mut weak, strong) = (RobotType::default(), RobotType::default());
        weak.ball_control = 0.3;
        let members = vec![
            (0, "weak".to_owned(), weak.clone(), 0.3),
            (1, "weak".to_owned(), weak, 0.3),
            (2, "strong".to_owned(), strong, 0.5),
        ];
        let tally = Arc::new(Mutex::new(LearningTally::default()));
        let mut learner = AttackLearner::new(&members, (Vec::new(), TRIAL_MINUTES), tally.clone());
        // On trial, the weak robots are qualified at once: both their matrices revised.
        let revised = learner.revised_abilities();
        let robots: Vec<RobotId> = revised.iter().map(|r| r.0).collect();
        assert_eq!(robots, vec![agent_id(0), agent_id(1)]);
        assert_eq!(
            tally.lock().unwrap().attack.attacker_ball_control["weak"],
            0.5
        );
        // The weak type concedes far more while attacking: eliminated.
        for (robot, gf, ga) in [(0, 0, 40), (2, 40, 0)] {
            learner.observe(
                agent_id(robot),
                &attack_experience(&record(robot, 30.0, gf, ga)),
            );
        }
        assert_eq!(learner.revised_abilities().len(), 2);
        let tally = tally.lock().unwrap().attack.clone();
        assert_eq!(tally.ability_revisions, 2);
        assert!((tally.attack_minutes - 60.0).abs() < 1e-9);
        assert!(tally.attacker_ball_control["weak"] < 0.5);
        assert_eq!(learner.estimates()["weak"].verdict, Verdict::Eliminated);
        assert_eq!(learner.seen().lock().unwrap().len(), 2);
    }
}
