//! The launch's report, from the processes' events files and the world's own report.

use std::collections::BTreeMap;
use std::path::Path;

use hymas_sim::{PlayerId, Team};
use serde::Serialize;

use crate::error::Result;
use crate::launch::faults::{Fault, FaultKind};
use crate::process::{Event, EventLog};

/// The faults as injected: each with the wall clock (Unix ms) at which it was.
#[derive(Debug, Default)]
pub(crate) struct Timeline {
    /// When the launch started playing (Unix ms).
    pub started_ms: f64,
    pub faults: Vec<(Fault, f64)>,
}

/// The score, from the world's referee.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Score {
    /// Goals of blue.
    pub blue: u64,
    /// Goals of yellow.
    pub yellow: u64,
}

/// A value written in its text form (`blue:2` for a robot), as the report's readers expect.
fn as_text<S: serde::Serializer>(
    value: &impl std::fmt::Display,
    out: S,
) -> std::result::Result<S::Ok, S::Error> {
    out.collect_str(value)
}

/// A robot killed or hung, and how the master took it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FaultReport {
    /// The robot, written `blue:2`.
    #[serde(serialize_with = "as_text")]
    pub robot: PlayerId,
    /// When, wall seconds from the start.
    pub at_s: f64,
    /// From the fault to the start of the master's cycle that marked the robot lost (ms).
    pub detect_ms: Option<f64>,
    /// From the fault to the master's assignment in which the robot's role is held by
    /// another robot (ms); none if the role was left empty.
    pub reassigned_ms: Option<f64>,
    /// The role it held.
    pub role: Option<String>,
}

/// A robot the master marked lost (for a fault or not), and when it was back.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Loss {
    /// The robot, written `blue:2`.
    #[serde(serialize_with = "as_text")]
    pub robot: PlayerId,
    /// When the master marked it lost, wall seconds from the start.
    pub at_s: f64,
    /// The master's reason.
    pub reason: String,
    /// From the loss to the master taking it back (ms); none if it never was.
    pub back_after_ms: Option<f64>,
}

/// What one process used, read from /proc just before the launch stopped it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ProcessUsage {
    /// Like `world`, `blue/master`, `blue/r2`.
    pub process: String,
    /// Peak resident memory (VmHWM), MiB.
    pub peak_rss_mib: f64,
    /// CPU time over wall time since it started, percent of one core.
    pub cpu_percent: f64,
}

/// A master killed and a new one started.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MasterRestart {
    /// The team.
    pub team: Team,
    /// When the new master was started, wall seconds from the start.
    pub at_s: f64,
    /// From its start to its first assignment giving every robot a role (ms).
    pub all_roles_ms: Option<f64>,
}

/// The median and 99th percentile of some times (ms), nearest rank.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Percentiles {
    /// Median.
    pub p50: Option<f64>,
    /// 99th percentile.
    pub p99: Option<f64>,
    /// How many.
    pub samples: usize,
}

/// What `hymas launch --json` prints.
#[derive(Debug, Clone, Serialize)]
pub struct LaunchReport {
    /// The score.
    pub score: Score,
    /// Robots killed.
    pub kills: Vec<FaultReport>,
    /// Robots hung (SIGSTOP).
    pub stops: Vec<FaultReport>,
    /// Masters restarted.
    pub master_restart: Vec<MasterRestart>,
    /// Deadlines missed per agent, like `blue/r2/reasoning`.
    pub deadline_misses: BTreeMap<String, u64>,
    /// Master to robot process and back.
    pub round_trip_ms: Percentiles,
    /// Envelopes each process dropped as forged (their payload belied their key), summed
    /// over restarts; processes that dropped none are left out.
    pub forged: BTreeMap<String, u64>,
    /// Every robot marked lost, in order.
    pub losses: Vec<Loss>,
    /// Robots marked lost that were alive.
    pub false_losses: usize,
    /// Processes of the launch still there after it stopped them (0).
    pub processes_left: usize,
    /// Memory and CPU of every process running at the end.
    pub usage: Vec<ProcessUsage>,
    /// Wall seconds played.
    pub seconds: f64,
    /// When play started (Unix ms): the origin of every `at_s`.
    pub started_unix_ms: f64,
    /// Stopped by a signal before the end.
    pub interrupted: bool,
    /// Runs on the wall clock are not bit-reproducible: the same seed gives another match.
    pub reproducible: bool,
}

/// One master decision.
struct Said {
    process: String,
    t_ms: f64,
    text: String,
}

/// Every events file of the work folder, by process name (from the file's name).
fn read_events(dir: &Path) -> Result<Vec<(String, Vec<Event>)>> {
    let mut all = Vec::new();
    for entry in std::fs::read_dir(dir)? {
        let path = entry?.path();
        if path.extension().is_some_and(|e| e == "jsonl") {
            let name = path
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default();
            all.push((name, EventLog::read(&path)?));
        }
    }
    all.sort_by(|a, b| a.0.cmp(&b.0));
    Ok(all)
}

/// The master decisions of `team`, oldest first.
fn master_decisions(events: &[(String, Vec<Event>)], team: Team) -> Vec<Said> {
    let agent = format!("{team}/master");
    let agent = agent.as_str();
    let mut said: Vec<Said> = events
        .iter()
        .flat_map(|(process, list)| {
            list.iter().filter_map(move |e| match e {
                Event::Decision {
                    t_ms,
                    agent: a,
                    text,
                    ..
                } if *a == agent => Some(Said {
                    process: process.clone(),
                    t_ms: *t_ms,
                    text: text.clone(),
                }),
                _ => None,
            })
        })
        .collect();
    said.sort_by(|a, b| a.t_ms.total_cmp(&b.t_ms));
    said
}

/// The pairs of a `roles: r0=keeper r1=striker` decision.
fn roles_of(text: &str) -> Option<BTreeMap<String, String>> {
    let list = text.strip_prefix("roles: ")?;
    Some(
        list.split_whitespace()
            .filter_map(|pair| pair.split_once('='))
            .map(|(r, t)| (r.to_owned(), t.to_owned()))
            .collect(),
    )
}

/// A cycle starts before the presence it handles may have arrived by up to this (ms).
const CYCLE_SLACK_MS: f64 = 17.0;

fn fault_report(said: &[Said], fault: &Fault, at_ms: f64) -> FaultReport {
    let robot = format!("r{}", fault.robot.unwrap_or_default());
    let role = said
        .iter()
        .filter(|s| s.t_ms < at_ms)
        .filter_map(|s| roles_of(&s.text))
        .next_back()
        .and_then(|roles| roles.get(&robot).cloned());
    let lost = said
        .iter()
        .find(|s| s.t_ms >= at_ms - CYCLE_SLACK_MS && s.text.starts_with(&format!("{robot} lost")));
    let detect_ms = lost.map(|s| (s.t_ms - at_ms).max(0.0));
    let reassigned_ms = match (&role, lost) {
        (Some(role), Some(lost)) => said
            .iter()
            .filter(|s| s.t_ms >= lost.t_ms)
            .filter_map(|s| roles_of(&s.text).map(|r| (s.t_ms, r)))
            .find(|(_, roles)| roles.iter().any(|(r, t)| t == role && *r != robot))
            .map(|(t, _)| (t - at_ms).max(0.0)),
        _ => None,
    };
    FaultReport {
        robot: PlayerId::new(fault.team, fault.robot.unwrap_or_default()),
        at_s: fault.at_s,
        detect_ms,
        reassigned_ms,
        role,
    }
}

/// Every `rN lost: …` of `team`'s master, with its `rN back` or `rN rejoins` after.
fn losses(said: &[Said], team: Team, started_ms: f64) -> Vec<Loss> {
    let mut out = Vec::new();
    for (k, s) in said.iter().enumerate() {
        let Some((robot, reason)) = s.text.split_once(" lost: ") else {
            continue;
        };
        // The master names its robots `rN`; a note naming none is not a loss.
        let Ok(number) = robot.trim_start_matches('r').parse() else {
            continue;
        };
        let back = said[k + 1..].iter().find(|b| {
            b.text == format!("{robot} rejoins") || b.text.starts_with(&format!("{robot} back"))
        });
        out.push(Loss {
            robot: PlayerId::new(team, number),
            at_s: (s.t_ms - started_ms) / 1000.0,
            reason: reason.to_owned(),
            back_after_ms: back.map(|b| b.t_ms - s.t_ms),
        });
    }
    out
}

/// Robots marked lost while nothing had been done to them.
fn false_losses(said: &[Said], timeline: &Timeline, team: Team) -> usize {
    said.iter()
        .filter_map(|s| {
            let (robot, _) = s.text.split_once(" lost")?;
            let number: u8 = robot.strip_prefix('r')?.parse().ok()?;
            Some((number, s.t_ms))
        })
        .filter(|&(number, t)| {
            !timeline.faults.iter().any(|(f, at)| {
                f.team == team && f.robot == Some(number) && *at <= t + CYCLE_SLACK_MS
            })
        })
        .count()
}

fn master_restart(said: &[Said], fault: &Fault, at_ms: f64, robots_alive: usize) -> MasterRestart {
    let all_roles = said
        .iter()
        .filter(|s| s.t_ms >= at_ms - CYCLE_SLACK_MS && s.process.contains('#'))
        .filter_map(|s| roles_of(&s.text).map(|r| (s.t_ms, r)))
        .find(|(_, roles)| roles.len() >= robots_alive);
    MasterRestart {
        team: fault.team,
        at_s: fault.at_s,
        all_roles_ms: all_roles.map(|(t, _)| (t - at_ms).max(0.0)),
    }
}

fn percentile(sorted: &[f64], q: f64) -> Option<f64> {
    if sorted.is_empty() {
        return None;
    }
    let k = ((sorted.len() - 1) as f64 * q).round() as usize;
    Some(sorted[k])
}

impl Percentiles {
    /// Those of `values` (NaN sorts last).
    pub fn of(mut values: Vec<f64>) -> Self {
        values.sort_by(f64::total_cmp);
        Self {
            p50: percentile(&values, 0.5),
            p99: percentile(&values, 0.99),
            samples: values.len(),
        }
    }
}

/// What the processes counted: the per-agent deadline misses and per-process forged
/// envelopes (the last count of each process, summed over restarts), and every round trip
/// the masters measured.
struct Counted {
    misses: BTreeMap<String, u64>,
    forged: BTreeMap<String, u64>,
    trips: Vec<f64>,
}

fn counts(events: &[(String, Vec<Event>)]) -> Counted {
    let mut counted = Counted {
        misses: BTreeMap::new(),
        forged: BTreeMap::new(),
        trips: Vec::new(),
    };
    for (_, list) in events {
        let mut last = None;
        for e in list {
            if let Event::Stats {
                process,
                deadline_misses,
                round_trips_ms,
                forged,
                ..
            } = e
            {
                counted.trips.extend(round_trips_ms.iter().copied());
                last = Some((process, deadline_misses, *forged));
            }
        }
        let Some((process, misses, forged)) = last else {
            continue;
        };
        for (agent, n) in misses {
            *counted.misses.entry(agent.clone()).or_insert(0) += n;
        }
        if forged > 0 {
            *counted.forged.entry(process.clone()).or_insert(0) += forged;
        }
    }
    counted
}

/// How the processes ended.
pub(crate) struct Ending {
    /// Where the processes' events files are.
    pub workdir: std::path::PathBuf,
    /// Robots a side at the start.
    pub team_size: usize,
    pub processes_left: usize,
    pub usage: Vec<ProcessUsage>,
    pub interrupted: bool,
}

pub(crate) fn build_report(
    timeline: &Timeline,
    world_output: &str,
    ending: Ending,
) -> Result<LaunchReport> {
    let Ending {
        workdir,
        team_size,
        processes_left,
        usage,
        interrupted,
    } = ending;
    let world: serde_json::Value = serde_json::from_str(world_output).map_err(|e| {
        std::io::Error::other(format!(
            "the world's report is not JSON ({e}): {world_output:?}"
        ))
    })?;
    let events = read_events(&workdir)?;
    let mut report = LaunchReport {
        score: Score {
            blue: world["goals_blue"].as_u64().unwrap_or_default(),
            yellow: world["goals_yellow"].as_u64().unwrap_or_default(),
        },
        kills: Vec::new(),
        stops: Vec::new(),
        master_restart: Vec::new(),
        deadline_misses: BTreeMap::new(),
        round_trip_ms: Percentiles::of(Vec::new()),
        forged: BTreeMap::new(),
        losses: Vec::new(),
        false_losses: 0,
        processes_left,
        usage,
        seconds: world["wall_seconds"].as_f64().unwrap_or_default(),
        started_unix_ms: timeline.started_ms,
        interrupted,
        reproducible: false,
    };
    for team in [Team::Blue, Team::Yellow] {
        let said = master_decisions(&events, team);
        report.false_losses += false_losses(&said, timeline, team);
        report
            .losses
            .extend(losses(&said, team, timeline.started_ms));
        let mut down = 0;
        for (fault, at_ms) in timeline.faults.iter().filter(|(f, _)| f.team == team) {
            match fault.kind {
                FaultKind::Kill => {
                    down += 1;
                    report.kills.push(fault_report(&said, fault, *at_ms));
                }
                FaultKind::Stop => {
                    down += 1;
                    report.stops.push(fault_report(&said, fault, *at_ms));
                }
                FaultKind::Restart => down -= 1,
                FaultKind::KillMaster => {}
                FaultKind::RestartMaster => {
                    let alive = team_size.saturating_sub(down.max(0) as usize);
                    report
                        .master_restart
                        .push(master_restart(&said, fault, *at_ms, alive));
                }
            }
        }
    }
    let counted = counts(&events);
    report.deadline_misses = counted.misses;
    report.forged = counted.forged;
    report.round_trip_ms = Percentiles::of(counted.trips);
    Ok(report)
}
