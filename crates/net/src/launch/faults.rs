//! Faults on the schedule: `blue:2@20s` (robot 2 of blue at 20 s), `blue@40s` (blue's master).

use hymas_sim::Team;
use hymas_team::matches::{Failure, Join, SpecError};
use serde::Serialize;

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

/// Parses `TEAM:ROBOT@TIME` (robot faults) or `TEAM@TIME` (master faults) for `kind`, in
/// the text forms of [`Failure`] and [`Join`].
///
/// # Errors
///
/// The form expected, in one sentence.
pub fn parse_fault(kind: FaultKind, text: &str) -> Result<Fault, SpecError> {
    Ok(match kind {
        FaultKind::KillMaster | FaultKind::RestartMaster => Fault::master(kind, text.parse()?),
        FaultKind::Kill | FaultKind::Stop | FaultKind::Restart => Fault::robot(kind, text.parse()?),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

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
