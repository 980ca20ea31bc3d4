//! Live matches: the frame source the server streams.
//!
//! The server asks a [`LiveFactory`] for a [`LiveMatch`] with the page's [`MatchSettings`]
//! and steps it; anything that yields [`ReplayFrame`]s can be watched. [`MatchFactory`]
//! plays the soccer teams of `crates/team` (`hymas` or `simple` on each side, as
//! `hymas match` does), or, with `teams = "chase"`, a bare [`ChaseMatch`] in which every
//! robot drives at the ball ([`hymas_sim::bench::chase_commands`]): the simulator alone,
//! which a test can re-simulate step for step.

use hymas_sim::{
    Annotations, Fault, League, Lineup, MAX_TEAM_SIZE, PlannedPath, PlayerId, PlayerParseError,
    REPLAY_FORMAT_VERSION, ReplayFrame, ReplayHeader, RoleLabel, SimConfig, Team, Wheel, World,
};
use hymas_team::matches::parse_duration;
use serde::{Deserialize, Serialize};

use crate::error::{Result, ViewerError};

/// A running match that yields one frame per control step.
pub trait LiveMatch: Send {
    /// What the match is: league, field, lineup, rate, seed.
    fn header(&self) -> ReplayHeader;
    /// Advances one control step and returns its frame.
    fn step(&mut self) -> Result<ReplayFrame>;
}

/// Makes live matches from the page's settings.
pub trait LiveFactory: Send + Sync {
    /// A new match with `settings`, or why not.
    fn start(&self, settings: &MatchSettings) -> Result<Box<dyn LiveMatch>>;
}

/// What the page's "start" form sends.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MatchSettings {
    /// The league (field and default team size).
    pub league: League,
    /// Robots a side, 1 to 11.
    pub team_size: usize,
    /// The world's seed.
    pub seed: u64,
    /// Failures to inject, as text: for the soccer teams `blue:2@30s` (robot switched off
    /// at that time, as `hymas match --fail`), comma-separated; for the chase see
    /// [`FailurePlan::parse`].
    #[serde(default)]
    pub failures: String,
    /// Who plays: `BLUE-YELLOW` with each `hymas` or `simple` (default `hymas-simple`), or
    /// `chase`.
    #[serde(default = "default_teams")]
    pub teams: String,
}

fn default_teams() -> String {
    "hymas-simple".to_owned()
}

/// How long a live match between the soccer teams lasts (two halves): long enough to watch
/// at 100x or flat out for a while.
pub const LIVE_MATCH_MINUTES: f64 = 20.0;

/// Starts the page's matches: the soccer teams, or the bare chase.
pub struct MatchFactory {
    /// The simulator's parameters.
    pub sim: SimConfig,
    /// The soccer team's parameters.
    pub team: hymas_team::matches::ValidTeamConfig,
}

impl LiveFactory for MatchFactory {
    fn start(&self, settings: &MatchSettings) -> Result<Box<dyn LiveMatch>> {
        if settings.teams == "chase" {
            return Ok(Box::new(ChaseMatch::new(&self.sim, settings)?));
        }
        let bad = |message: String| ViewerError::BadRequest(message);
        let (blue, yellow) = settings.teams.split_once('-').ok_or_else(|| {
            bad(format!(
                "teams \"{}\" is not BLUE-YELLOW (hymas or simple each) or chase",
                settings.teams
            ))
        })?;
        let mut setup = hymas_team::matches::MatchSetup::new(
            settings.league,
            settings.team_size,
            settings.seed,
        );
        setup.minutes = LIVE_MATCH_MINUTES;
        let team = |text: &str| {
            text.parse()
                .map_err(|e: hymas_team::matches::SpecError| bad(format!("teams: {e}")))
        };
        setup.blue = team(blue)?;
        setup.yellow = team(yellow)?;
        setup.failures = settings
            .failures
            .split(',')
            .map(str::trim)
            .filter(|part| !part.is_empty())
            .map(|part| {
                part.parse()
                    .map_err(|e: hymas_team::matches::SpecError| bad(format!("failures: {e}")))
            })
            .collect::<Result<_>>()?;
        let game = hymas_team::matches::Match::new(
            &self.sim,
            &self.team,
            &setup,
            std::sync::Arc::new(hymas_team::shooting::GeometricShot),
        )
        // A setup error names the setup's field, as the page's settings do.
        .map_err(|e| bad(e.to_string()))?;
        let header = game.replay_header(&format!("hymas-viewer {}", env!("CARGO_PKG_VERSION")));
        Ok(Box::new(TeamMatch { game, header }))
    }
}

/// A match between the soccer teams of `crates/team`.
pub struct TeamMatch {
    game: hymas_team::matches::Match,
    header: ReplayHeader,
}

impl LiveMatch for TeamMatch {
    fn header(&self) -> ReplayHeader {
        self.header.clone()
    }

    fn step(&mut self) -> Result<ReplayFrame> {
        if self.game.is_over() {
            return Err(ViewerError::BadRequest(
                "the match is over: press start for another".into(),
            ));
        }
        self.game
            .step(true)
            .map_err(|e| ViewerError::BadRequest(e.to_string()))?
            .ok_or_else(|| {
                ViewerError::BadRequest("the match is over: press start for another".into())
            })
    }
}

/// One failure to inject: which robot, what, and when (simulated seconds).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FailurePlan {
    /// The robot that fails.
    pub robot: PlayerId,
    /// The fault.
    pub fault: Fault,
    /// When (s of simulated time).
    pub at: f64,
}

impl FailurePlan {
    /// Parses a comma-separated list such as `blue:1 off @2, yellow:0 weak-left 0.5 @1.5`.
    /// Faults: `off`, `stuck-left`, `stuck-right`, `weak-left F`, `weak-right F` (F in 0..1);
    /// `@T` is the time in seconds (default 0).
    pub fn parse(text: &str) -> Result<Vec<FailurePlan>> {
        text.split(',')
            .map(str::trim)
            .filter(|item| !item.is_empty())
            .map(parse_one)
            .collect()
    }
}

fn parse_one(item: &str) -> Result<FailurePlan> {
    let bad = |why: &str| {
        ViewerError::BadRequest(format!(
            "failure `{item}`: {why} (write e.g. `blue:1 off @2`, faults: off, stuck-left, \
             stuck-right, weak-left F, weak-right F)"
        ))
    };
    let mut words = item.split_whitespace();
    let robot = words.next().ok_or_else(|| bad("empty"))?;
    let PlayerId { team, number } = robot
        .parse()
        .map_err(|e: PlayerParseError| bad(&e.to_string()))?;
    let kind = words.next().ok_or_else(|| bad("no fault named"))?;
    let mut rest: Vec<&str> = words.collect();
    let mut at: f64 = 0.0;
    if let Some(pos) = rest.iter().position(|w| w.starts_with('@')) {
        at = parse_duration(&rest[pos][1..]).map_err(|e| bad(&e.to_string()))?;
        rest.remove(pos);
    }
    if !(at.is_finite() && at >= 0.0) {
        return Err(bad("time must be 0 or more seconds"));
    }
    let factor = || -> Result<f64> {
        let f: f64 = rest
            .first()
            .ok_or_else(|| bad("a weak wheel needs a factor"))?
            .parse()
            .map_err(|_| bad("factor must be a number"))?;
        if (0.0..=1.0).contains(&f) {
            Ok(f)
        } else {
            Err(bad("factor must be 0 to 1"))
        }
    };
    let fault = match kind {
        "off" => Fault::SwitchedOff,
        "stuck-left" => Fault::StuckWheel { wheel: Wheel::Left },
        "stuck-right" => Fault::StuckWheel {
            wheel: Wheel::Right,
        },
        "weak-left" => Fault::WeakWheel {
            wheel: Wheel::Left,
            factor: factor()?,
        },
        "weak-right" => Fault::WeakWheel {
            wheel: Wheel::Right,
            factor: factor()?,
        },
        _ => return Err(bad("unknown fault")),
    };
    Ok(FailurePlan {
        robot: PlayerId::new(team, number),
        fault,
        at,
    })
}

/// Starts [`ChaseMatch`]es only.
#[derive(Debug, Clone, Default)]
pub struct ChaseFactory {
    /// The simulator's parameters.
    pub config: SimConfig,
}

impl LiveFactory for ChaseFactory {
    fn start(&self, settings: &MatchSettings) -> Result<Box<dyn LiveMatch>> {
        Ok(Box::new(ChaseMatch::new(&self.config, settings)?))
    }
}

/// A match in which every robot drives at the ball ([`hymas_sim::bench::chase_commands`]);
/// the ball goes back to the centre after a goal: the simulator with no team at all.
pub struct ChaseMatch {
    world: World,
    header: ReplayHeader,
    failures: Vec<FailurePlan>,
}

impl ChaseMatch {
    /// A chase with `settings` on `config`'s field; unknown robots in the failures are
    /// refused here, before the match starts.
    pub fn new(config: &SimConfig, settings: &MatchSettings) -> Result<Self> {
        // Checked before the lineup is built: a page asking for 10^14 robots must get an
        // error, not abort the server on an allocation that cannot succeed.
        if !(1..=MAX_TEAM_SIZE).contains(&settings.team_size) {
            return Err(ViewerError::BadRequest(format!(
                "team_size {} is not 1 to {MAX_TEAM_SIZE}",
                settings.team_size
            )));
        }
        let lineup = Lineup::uniform(settings.team_size);
        let world = World::new(config, settings.league, &lineup, settings.seed)?;
        let failures = FailurePlan::parse(&settings.failures)?;
        let state = world.state();
        for plan in &failures {
            if state.robot(plan.robot).is_none() {
                return Err(ViewerError::BadRequest(format!(
                    "failure: there is no robot {} with {} a side",
                    plan.robot, settings.team_size
                )));
            }
        }
        let header = ReplayHeader {
            format_version: REPLAY_FORMAT_VERSION,
            program: format!("hymas-viewer {}", env!("CARGO_PKG_VERSION")),
            title: format!(
                "chase, {} a side, seed {}",
                settings.team_size, settings.seed
            ),
            league: settings.league,
            field: world.field().clone(),
            lineup,
            blue_defends: world.defended_side(Team::Blue),
            control_hz: config.physics.control_hz,
            seed: settings.seed,
        };
        Ok(Self {
            world,
            header,
            failures,
        })
    }
}

impl LiveMatch for ChaseMatch {
    fn header(&self) -> ReplayHeader {
        self.header.clone()
    }

    fn step(&mut self) -> Result<ReplayFrame> {
        let mut notes = Vec::new();
        let now = self.world.time();
        let mut due = Vec::new();
        self.failures.retain(|plan| {
            let fire = plan.at <= now;
            if fire {
                due.push(*plan);
            }
            !fire
        });
        for plan in due {
            self.world.inject_fault(plan.robot, plan.fault)?;
            notes.push(format!(
                "{}: fault injected: {:?} (at {now:.2} s)",
                plan.robot, plan.fault
            ));
        }
        let before = self.world.state();
        let commands = hymas_sim::bench::chase_commands(&self.world, &before);
        let output = self.world.step(&commands)?;
        if output
            .events
            .iter()
            .any(|e| matches!(e, hymas_sim::RefereeEvent::Goal { .. }))
        {
            self.world.place_ball([0.0, 0.0], [0.0, 0.0])?;
            notes.push("goal: ball back to the centre".to_owned());
        }
        let ball = output.state.ball.position;
        let annotations = Annotations {
            roles: output
                .state
                .robots
                .iter()
                .map(|r| RoleLabel {
                    robot: r.id,
                    role: "chaser".to_owned(),
                })
                .collect(),
            paths: output
                .state
                .robots
                .iter()
                .filter(|r| r.condition.powered)
                .map(|r| PlannedPath {
                    robot: r.id,
                    points: vec![r.pose.position(), ball],
                })
                .collect(),
            notes,
        };
        Ok(ReplayFrame {
            state: output.state,
            vision: output.vision,
            events: output.events,
            annotations,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn settings(failures: &str) -> MatchSettings {
        MatchSettings {
            league: League::Small,
            team_size: 3,
            seed: 7,
            failures: failures.into(),
            teams: "chase".into(),
        }
    }

    #[test]
    fn the_soccer_teams_play_live_with_roles_and_scheduled_failures() {
        let factory = MatchFactory {
            sim: SimConfig::default(),
            team: hymas_team::matches::ValidTeamConfig::default(),
        };
        let mut game = factory
            .start(&MatchSettings {
                teams: "hymas-simple".into(),
                ..settings("blue:1@0.2s")
            })
            .unwrap();
        let mut frame = game.step().unwrap();
        for _ in 0..30 {
            frame = game.step().unwrap();
        }
        assert_eq!(frame.state.robots.len(), 6);
        assert!(!frame.annotations.roles.is_empty(), "no roles drawn");
        let blue1 = frame.state.robot(PlayerId::new(Team::Blue, 1)).unwrap();
        assert!(!blue1.condition.powered, "the failure was not injected");
        for (teams, failures) in [
            ("hymas", ""),
            ("hymas-robots", ""),
            ("hymas-simple", "blue:9@1s"),
        ] {
            let bad = MatchSettings {
                teams: teams.into(),
                ..settings(failures)
            };
            assert!(
                matches!(factory.start(&bad), Err(ViewerError::BadRequest(_))),
                "{teams} {failures}"
            );
        }
    }

    #[test]
    fn failures_parse_with_times_and_factors() {
        let plans = FailurePlan::parse("blue:1 off @2, yellow:0 weak-left 0.5 @1.5,").unwrap();
        assert_eq!(plans.len(), 2);
        assert_eq!(plans[0].fault, Fault::SwitchedOff);
        assert_eq!(plans[0].at, 2.0);
        assert_eq!(
            plans[1].fault,
            Fault::WeakWheel {
                wheel: Wheel::Left,
                factor: 0.5
            }
        );
        for bad in [
            "red:1 off",
            "blue:x off",
            "blue:1 melt",
            "blue:1 weak-left 2",
            "blue:1 off @-1",
        ] {
            let error = FailurePlan::parse(bad).unwrap_err().to_string();
            assert!(error.starts_with("failure `"), "{bad}: {error}");
        }
    }

    #[test]
    fn a_chase_match_steps_and_injects_its_failures() {
        let mut game =
            ChaseMatch::new(&SimConfig::default(), &settings("blue:2 off @0.1")).unwrap();
        let mut noted = false;
        for _ in 0..12 {
            let frame = game.step().unwrap();
            noted |= frame
                .annotations
                .notes
                .iter()
                .any(|n| n.contains("fault injected"));
        }
        assert!(noted);
        assert_eq!(game.header().lineup.blue.len(), 3);
        let frame = game.step().unwrap();
        let off = frame.state.robot(PlayerId::new(Team::Blue, 2)).unwrap();
        assert!(!off.condition.powered);
        assert_eq!(frame.annotations.roles.len(), 6);
    }

    #[test]
    fn a_failure_of_a_robot_not_on_the_field_is_refused() {
        let error = ChaseMatch::new(&SimConfig::default(), &settings("blue:7 off"))
            .err()
            .unwrap();
        assert!(error.to_string().contains("no robot blue:7"), "{error}");
    }
}
