//! Faults on the schedule: `blue:2@20s` (robot 2 of blue at 20 s), `blue@40s` (blue's master).

use hymas_sim::{PlayerId, Team};
use hymas_team::matches::parse_duration;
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

/// Parses `TEAM:ROBOT@Ts` (robot faults) or `TEAM@Ts` (master faults) for `kind`.
///
/// # Errors
///
/// The form expected, in one sentence.
pub fn parse_fault(kind: FaultKind, text: &str) -> Result<Fault, String> {
    let master = matches!(kind, FaultKind::KillMaster | FaultKind::RestartMaster);
    let form = if master {
        "TEAM@TIME, like blue@40s"
    } else {
        "TEAM:ROBOT@TIME, like blue:2@20s or blue:2@1m"
    };
    let bad = || format!("{text:?}: expected {form}");
    let (who, at) = text.split_once('@').ok_or_else(bad)?;
    let at_s = parse_duration(at).map_err(|e| format!("{text:?}: {e}"))?;
    let (team, robot) = match (who.split_once(':'), master) {
        (None, true) => (who.parse::<Team>(), None),
        (Some(_), false) => {
            let player: PlayerId = who.parse().map_err(|e| format!("{text:?}: {e}"))?;
            (Ok(player.team), Some(player.number))
        }
        _ => return Err(bad()),
    };
    let team = team.map_err(|e| format!("{text:?}: {e}"))?;
    Ok(Fault {
        kind,
        team,
        robot,
        at_s,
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
        assert!(e.contains("TEAM:ROBOT@TIME"), "{e}");
        assert!(parse_fault(FaultKind::Stop, "red:1@2s").is_err());
        assert!(parse_fault(FaultKind::Stop, "blue:1@-2s").is_err());
        assert!(parse_fault(FaultKind::KillMaster, "blue:1@2s").is_err());
    }
}
