//! Faults on the schedule: `blue:2@20s` (robot 2 of blue at 20 s), `blue@40s` (blue's master).

use std::fmt;
use std::path::Path;

use hymas_sim::Team;
use hymas_team::matches::{Failure, Join, TeamKind};
use serde::Serialize;

use crate::error::{NetError, Result};

/// What is done to a process.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FaultKind {
    /// SIGKILL to a robot's processes: a robot that breaks down.
    Kill,
    /// SIGSTOP to a robot's processes: a robot that hangs, its connections open.
    Stop,
    /// A new process for a robot (the old one killed first if still there): it asks to join.
    Restart,
    /// SIGKILL to the master.
    KillMaster,
    /// A new master.
    RestartMaster,
}

hymas_sim::text_form!(FaultKind, "fault", [
    Kill => "kill",
    Stop => "stop",
    Restart => "restart",
    KillMaster => "kill-master",
    RestartMaster => "restart-master",
]);

/// One scheduled fault.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Fault {
    /// What is done.
    pub kind: FaultKind,
    /// To which team.
    pub team: Team,
    /// To which robot (none for the master).
    pub robot: Option<u8>,
    /// When, wall seconds from the start.
    pub at_s: f64,
}

impl Fault {
    /// `kind` done to the robot of `at` (`blue:2@20s`, the form of `hymas match --fail`).
    pub fn robot(kind: FaultKind, at: Failure) -> Self {
        Self {
            kind,
            team: at.team,
            robot: Some(at.number),
            at_s: at.at,
        }
    }

    /// `kind` done to the master of `at`'s team (`blue@40s`, the form of `hymas match
    /// --join`).
    pub fn master(kind: FaultKind, at: Join) -> Self {
        Self {
            kind,
            team: at.team,
            robot: None,
            at_s: at.at,
        }
    }
}

impl fmt::Display for Fault {
    /// `--kill blue:2@20s`: the flag of `hymas launch` that schedules it, and its value.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (team, at) = (self.team, self.at_s);
        match self.robot {
            Some(number) => write!(f, "--{} {}", self.kind, Failure { team, number, at }),
            None => write!(f, "--{} {}", self.kind, Join { team, at }),
        }
    }
}

/// Refuses, before anything starts, a fault the launch could not carry out as asked: on a
/// robot the team does not have, on a team that has no process per robot and no master
/// (the simple team is one process), or after the end (`seconds`).
pub(crate) fn check_faults(
    faults: &[Fault],
    teams: [TeamKind; 2],
    team_size: usize,
    seconds: f64,
) -> Result<()> {
    for fault in faults {
        let refuse = |why: String| Err(NetError::Fault(format!("{fault}: {why}")));
        let kind = teams[usize::from(fault.team == Team::Yellow)];
        if kind != TeamKind::Hymas {
            return refuse(format!(
                "{} is the {kind} team, one process for all its robots: only a hymas team's \
                 robots and master have processes of their own to fault",
                fault.team
            ));
        }
        if let Some(number) = fault.robot
            && usize::from(number) >= team_size
        {
            return refuse(format!(
                "a team of {team_size} has robots 0 to {}",
                team_size - 1
            ));
        }
        if fault.at_s > seconds {
            return refuse(format!(
                "at {} s is after the end of the launch, at {seconds} s",
                fault.at_s
            ));
        }
    }
    Ok(())
}

/// Refuses a work folder that holds files (an earlier run's events would be read as this
/// run's), making it when it is missing.
pub(crate) fn check_workdir(workdir: &Path) -> Result<()> {
    std::fs::create_dir_all(workdir)?;
    let first = std::fs::read_dir(workdir)?
        .filter_map(|entry| entry.ok())
        .map(|entry| entry.file_name())
        .min();
    match first {
        Some(name) => Err(NetError::Fault(format!(
            "--keep {}: holds {} and maybe more, from an earlier run, whose events this run \
             would read as its own: give a new or empty folder",
            workdir.display(),
            name.to_string_lossy()
        ))),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use hymas_team::matches::SpecError;

    use super::*;

    /// `text` read as `hymas launch` reads the flag of `kind`: a robot's faults in
    /// `Failure`'s form, a master's in `Join`'s.
    fn parse_fault(kind: FaultKind, text: &str) -> std::result::Result<Fault, SpecError> {
        Ok(match kind {
            FaultKind::KillMaster | FaultKind::RestartMaster => Fault::master(kind, text.parse()?),
            FaultKind::Kill | FaultKind::Stop | FaultKind::Restart => {
                Fault::robot(kind, text.parse()?)
            }
        })
    }

    #[test]
    fn faults_parse_and_bad_ones_say_the_form() {
        let f = parse_fault(FaultKind::Kill, "blue:2@20s").unwrap();
        assert_eq!((f.team, f.robot, f.at_s), (Team::Blue, Some(2), 20.0));
        let m = parse_fault(FaultKind::KillMaster, "yellow@4.5").unwrap();
        assert_eq!((m.team, m.robot, m.at_s), (Team::Yellow, None, 4.5));
        let e = parse_fault(FaultKind::Kill, "blue@20s").unwrap_err();
        assert!(e.to_string().contains("TEAM:ROBOT@TIME"), "{e}");
        assert!(parse_fault(FaultKind::Stop, "red:1@2s").is_err());
        assert!(parse_fault(FaultKind::Stop, "blue:1@-2s").is_err());
        assert!(parse_fault(FaultKind::KillMaster, "blue:1@2s").is_err());
    }
}
