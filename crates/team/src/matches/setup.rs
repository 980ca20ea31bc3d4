//! A match's settings: who plays each side, the team's parameters (the `[team]` section of
//! the config) and one match's setup, each checked before a match starts.

use std::collections::BTreeMap;
use std::ops::Bound::{Excluded, Included};
use std::ops::Deref;

use hymas_agents::MasterConfig;
use hymas_sim::{League, Lineup, MAX_TEAM_SIZE, RobotType, SimConfig};
use serde::{Deserialize, Serialize};

use crate::check::in_range;
use crate::decision::skills::SHOOTING_RANGE;
use crate::error::{MatchField, Result, TeamError, parameter};
use crate::learning::LearningConfig;
use crate::matches::spec::{Failure, Join, SpecError};
use crate::perception::FilterConfig;

/// Which team plays a side.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TeamKind {
    /// The architecture: master, roles, reasoning and actuator agents.
    #[default]
    Hymas,
    /// Nearest robot chases the ball, the others hold fixed positions.
    Simple,
    /// Played by code outside hymas that drives the match itself (a Python object through
    /// `hymas.match`), given to [`Match::with_external`](crate::matches::Match::with_external).
    External,
}

hymas_sim::text_form!(TeamKind, SpecError, SpecError::UnknownTeam, [
    Hymas => "hymas",
    Simple => "simple",
    External => "external",
]);

/// Team parameters (the `[team]` section of the config).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TeamConfig {
    /// Robot types by number, repeated when the team is larger; both teams field the same
    /// lineup so a difference in results is the play, not the robots.
    pub lineup: Vec<String>,
    /// The type of a robot that joins mid-match.
    pub join_type: String,
    /// The assigner's switching bonus (hysteresis), in benefit units.
    pub switching_bonus: f64,
    /// Seconds without a heartbeat before the master marks a robot lost (a hung robot; a
    /// robot whose process dies is lost at once over a network). Raise it on a lossy link.
    pub heartbeat_timeout: f64,
    /// The most robots a hymas team admits, 1 to 11. Left out, a team admits its starting
    /// size plus its scheduled joins (at most 11).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_team: Option<usize>,
    /// Whether batteries drain during matches (the robots then slow down and their cost
    /// rises).
    pub batteries: bool,
    /// Seconds after a committed shot with no goal, touch or miss before its record says
    /// it timed out.
    pub shot_timeout: f64,
    /// The world model's filter.
    pub filter: FilterConfig,
    /// How the team learns during play (`hymas match --learn`).
    pub learning: LearningConfig,
    /// Extra robot types matches use, added to the simulator's when missing.
    pub robot_types: BTreeMap<String, RobotType>,
    /// What the master is told of its founding robots' ball control where it is not what
    /// they are, by robot type (a robot tells the master its abilities, and a claim can be
    /// wrong: a worn robot, a new type not yet measured). The simulator plays the robots'
    /// own. Empty by default: the master knows each type's own.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub claimed_ball_control: BTreeMap<String, f64>,
    /// The master's belief of a robot type's ball control in the attacker's role, in place
    /// of its (claimed) ball control there: what a learning series learned of which types
    /// attack well ([`AttackLearner`](crate::learning::AttackLearner)), frozen. Empty by
    /// default.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub attacker_ball_control: BTreeMap<String, f64>,
    /// The master's strategies and rational rules, as the text of a rules file
    /// (`docs/formats.md`) naming the soccer roles; unset, the built-in
    /// [`SOCCER_RULES`](crate::master::SOCCER_RULES).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rules: Option<String>,
    /// How near the opponent's goal (m) hymas's attacker shoots rather than dribbles
    /// (simple's shoots within [`SHOOTING_RANGE`] always). Unset, the same 0.8 m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shooting_range: Option<f64>,
}

impl Default for TeamConfig {
    fn default() -> Self {
        let mut robot_types = BTreeMap::new();
        robot_types.insert(
            "sprinter".to_owned(),
            RobotType {
                max_wheel_speed: 1.5,
                max_wheel_acceleration: 3.0,
                ball_control: 0.4,
                ..RobotType::default()
            },
        );
        robot_types.insert(
            "handler".to_owned(),
            RobotType {
                max_wheel_speed: 1.0,
                max_wheel_acceleration: 5.0,
                ball_control: 0.9,
                ..RobotType::default()
            },
        );
        Self {
            lineup: ["standard", "sprinter", "handler", "standard", "handler"]
                .map(str::to_owned)
                .to_vec(),
            join_type: "standard".to_owned(),
            switching_bonus: 1.0,
            heartbeat_timeout: MasterConfig::default().heartbeat_timeout,
            max_team: None,
            batteries: true,
            shot_timeout: 3.0,
            filter: FilterConfig::default(),
            learning: LearningConfig::default(),
            robot_types,
            claimed_ball_control: BTreeMap::new(),
            attacker_ball_control: BTreeMap::new(),
            rules: None,
            shooting_range: None,
        }
    }
}

/// The largest switching bonus: a role's benefit is a few units, and a bonus far larger
/// only freezes the first assignment (and, near f64's limit, overflows the solver's sums).
pub const MAX_SWITCHING_BONUS: f64 = 1e6;

impl TeamConfig {
    /// The most robots `team`'s side admits in `setup`: `max_team`, or its starting size
    /// plus its joins.
    pub fn max_team_for(&self, setup: &MatchSetup, team: hymas_sim::Team) -> usize {
        self.max_team.unwrap_or_else(|| {
            let joining = setup.joins.iter().filter(|j| j.team == team).count();
            (setup.team_size + joining).min(MAX_TEAM_SIZE)
        })
    }

    /// The robot type of founding robot `number`: the lineup's, repeated to the team size.
    pub fn type_name(&self, number: usize) -> &str {
        &self.lineup[number % self.lineup.len()]
    }

    /// Founding robot `number`'s ball control as the master believes it: its type's claim
    /// ([`TeamConfig::claimed_ball_control`]), or the type's own, `robot_type`'s.
    fn claimed_ball_control_of(&self, number: u8, robot_type: &RobotType) -> f64 {
        let name = self.type_name(usize::from(number));
        self.claimed_ball_control
            .get(name)
            .copied()
            .unwrap_or(robot_type.ball_control)
    }

    /// Founding robot `number` of `robot_type` as the master believes it is: its claimed
    /// ball control in place of its own.
    pub fn believed_type(&self, number: u8, robot_type: &RobotType) -> RobotType {
        RobotType {
            ball_control: self.claimed_ball_control_of(number, robot_type),
            ..robot_type.clone()
        }
    }

    /// Founding robot `number`'s ball control in the attacker's role as the master believes
    /// it: [`TeamConfig::attacker_ball_control`], or its claimed one.
    pub fn attacker_ball_control_of(&self, number: u8, robot_type: &RobotType) -> f64 {
        let name = self.type_name(usize::from(number));
        self.attacker_ball_control
            .get(name)
            .copied()
            .unwrap_or_else(|| self.claimed_ball_control_of(number, robot_type))
    }

    /// How near the opponent's goal (m) hymas's attacker shoots.
    pub fn attacker_range(&self) -> f64 {
        self.shooting_range.unwrap_or(SHOOTING_RANGE)
    }

    /// The master's rule book: [`TeamConfig::rules`], or the built-in one.
    ///
    /// # Errors
    ///
    /// Rules that do not read, naming `team.rules` and the place in them.
    pub fn rule_book(&self) -> Result<hymas_agents::RuleBook> {
        match &self.rules {
            Some(text) => {
                crate::master::rules_from(text).map_err(|message| parameter("team.rules", message))
            }
            None => crate::master::soccer_rules(),
        }
    }

    /// The master's parameters for `team`'s side in `setup`.
    pub fn master_config(&self, setup: &MatchSetup, team: hymas_sim::Team) -> MasterConfig {
        MasterConfig {
            switching_bonus: if setup.hysteresis {
                self.switching_bonus
            } else {
                0.0
            },
            heartbeat_timeout: self.heartbeat_timeout,
            max_team: self.max_team_for(setup, team),
            ..MasterConfig::default()
        }
    }

    /// Checks the ranges, once: what passes is what a match, a remote team and a series
    /// take, so none of them checks again.
    pub fn check(&self) -> Result<ValidTeamConfig> {
        self.check_ranges()?;
        Ok(ValidTeamConfig(self.clone()))
    }

    fn check_ranges(&self) -> Result<()> {
        if self.lineup.is_empty() {
            return Err(parameter("team.lineup", "needs at least one robot type"));
        }
        if !in_range(self.switching_bonus, 0.0..=MAX_SWITCHING_BONUS) {
            return Err(parameter(
                "team.switching_bonus",
                format!("must be a number from 0 to {MAX_SWITCHING_BONUS:e}"),
            ));
        }
        if !in_range(self.heartbeat_timeout, 0.05..=60.0) {
            return Err(parameter(
                "team.heartbeat_timeout",
                "must be 0.05 to 60 seconds",
            ));
        }
        if !in_range(self.shot_timeout, 0.1..=60.0) {
            return Err(parameter("team.shot_timeout", "must be 0.1 to 60 seconds"));
        }
        self.learning.check()?;
        self.rule_book()?;
        if self.shooting_range.is_some_and(|m| !in_range(m, 0.1..=3.0)) {
            return Err(parameter("team.shooting_range", "must be 0.1 to 3 m"));
        }
        let claims = [
            ("claimed_ball_control", &self.claimed_ball_control),
            ("attacker_ball_control", &self.attacker_ball_control),
        ];
        for (name, &claim, table) in claims
            .into_iter()
            .flat_map(|(table, map)| map.iter().map(move |(n, c)| (n, c, table)))
        {
            let key = format!("team.{table}.{name}");
            if !self.lineup.contains(name) {
                return Err(parameter(
                    &key,
                    format!(
                        "no founding robot is a {name}: team.lineup has {:?}",
                        self.lineup
                    ),
                ));
            }
            if !in_range(claim, 0.0..=1.0) {
                return Err(parameter(&key, "must be a ball control from 0 to 1"));
            }
        }
        if self
            .max_team
            .is_some_and(|max| !(1..=MAX_TEAM_SIZE).contains(&max))
        {
            return Err(parameter(
                "team.max_team",
                format!("must be 1 to {MAX_TEAM_SIZE}"),
            ));
        }
        Ok(())
    }
}

/// Team parameters that passed [`TeamConfig::check`] (in the manner of linfa's `ParamGuard`):
/// read through `Deref`, written as the `TeamConfig` they hold, and read back only through
/// the check.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "TeamConfig", into = "TeamConfig")]
pub struct ValidTeamConfig(TeamConfig);

impl ValidTeamConfig {
    /// The parameters, to change and check again.
    pub fn into_inner(self) -> TeamConfig {
        self.0
    }
}

impl Default for ValidTeamConfig {
    /// The defaults, which pass the check (a test says so).
    fn default() -> Self {
        Self(TeamConfig::default())
    }
}

impl Deref for ValidTeamConfig {
    type Target = TeamConfig;

    fn deref(&self) -> &TeamConfig {
        &self.0
    }
}

impl TryFrom<TeamConfig> for ValidTeamConfig {
    type Error = TeamError;

    fn try_from(config: TeamConfig) -> Result<Self> {
        config.check()
    }
}

impl From<ValidTeamConfig> for TeamConfig {
    fn from(config: ValidTeamConfig) -> Self {
        config.0
    }
}

fn out_of_range(field: MatchField, message: impl Into<String>) -> TeamError {
    TeamError::Match {
        field,
        message: message.into(),
    }
}

/// One match's settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MatchSetup {
    /// The league.
    pub league: League,
    /// Robots a side at kick-off.
    pub team_size: usize,
    /// Length of the match (min), two halves.
    pub minutes: f64,
    /// Seed of the camera noise and message faults.
    pub seed: u64,
    /// Blue's team.
    pub blue: TeamKind,
    /// Yellow's team.
    pub yellow: TeamKind,
    /// Scheduled breakdowns.
    pub failures: Vec<Failure>,
    /// Scheduled joins.
    pub joins: Vec<Join>,
    /// Probability that an agent message is lost, in [0, 1).
    pub loss: f64,
    /// Extra delay of every agent message (s).
    pub latency: f64,
    /// Vision noise scale (1: the simulator's default noise).
    pub noise: f64,
    /// Whether role assignment uses hysteresis (the team's switching bonus).
    pub hysteresis: bool,
    /// Worker threads of each hymas team's lockstep runtime; results do not depend on it.
    pub threads: usize,
}

impl MatchSetup {
    /// Five minutes of hymas (blue) against simple (yellow) in `league` with seed `seed`.
    pub fn new(league: League, team_size: usize, seed: u64) -> Self {
        Self {
            league,
            team_size,
            minutes: 5.0,
            seed,
            blue: TeamKind::Hymas,
            yellow: TeamKind::Simple,
            failures: Vec::new(),
            joins: Vec::new(),
            loss: 0.0,
            latency: 0.0,
            noise: 1.0,
            hysteresis: true,
            threads: 1,
        }
    }

    /// Checks the ranges, and that every failing robot is on the field.
    pub fn check(&self) -> Result<()> {
        if !(1..=MAX_TEAM_SIZE).contains(&self.team_size) {
            return Err(out_of_range(
                MatchField::TeamSize,
                format!("must be 1 to {MAX_TEAM_SIZE}"),
            ));
        }
        if !in_range(self.minutes, (Excluded(0.0), Included(600.0))) {
            return Err(out_of_range(
                MatchField::Minutes,
                "must be a finite number of minutes in (0, 600]",
            ));
        }
        if !in_range(self.loss, 0.0..1.0) {
            return Err(out_of_range(
                MatchField::Loss,
                "must be a probability in [0, 1)",
            ));
        }
        if !in_range(self.latency, 0.0..=10.0) {
            return Err(out_of_range(MatchField::Latency, "must be 0 to 10 s"));
        }
        if !in_range(self.noise, 0.0..=100.0) {
            return Err(out_of_range(
                MatchField::Noise,
                "must be a finite scale from 0 to 100",
            ));
        }
        let end = self.minutes * 60.0;
        if let Some(f) = self.failures.iter().find(|f| f.at > end) {
            return Err(out_of_range(
                MatchField::Failures,
                format!(
                    "{}:{} at {} s is after the end of the match, at {end} s",
                    f.team, f.number, f.at
                ),
            ));
        }
        if let Some(j) = self.joins.iter().find(|j| j.at > end) {
            return Err(out_of_range(
                MatchField::Joins,
                format!(
                    "{} at {} s is after the end of the match, at {end} s",
                    j.team, j.at
                ),
            ));
        }
        if let Some(f) = self
            .failures
            .iter()
            .find(|f| usize::from(f.number) >= self.team_size)
        {
            return Err(out_of_range(
                MatchField::Failures,
                format!(
                    "{}:{} is not on the field; robots count from 0 to {}",
                    f.team,
                    f.number,
                    self.team_size - 1
                ),
            ));
        }
        Ok(())
    }

    /// Checks that no side starts with more than the team's `max_team`, nor grows past it
    /// (or past 11) with its joins.
    pub fn check_joins(&self, team: &TeamConfig) -> Result<()> {
        if let Some(max) = team.max_team
            && self.team_size > max
        {
            return Err(out_of_range(
                MatchField::TeamSize,
                format!(
                    "{} robots a side is more than team.max_team, {max}",
                    self.team_size
                ),
            ));
        }
        for colour in [hymas_sim::Team::Blue, hymas_sim::Team::Yellow] {
            let joining = self.joins.iter().filter(|j| j.team == colour).count();
            let max = team.max_team_for(self, colour);
            if self.team_size + joining > max {
                let limit = match team.max_team {
                    Some(max) => format!("team.max_team is {max}"),
                    None => format!("at most {MAX_TEAM_SIZE} play"),
                };
                return Err(out_of_range(
                    MatchField::Joins,
                    format!(
                        "{colour} would have {} robots; {limit}",
                        self.team_size + joining
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// The simulator's parameters for a match: the team's robot types added, the setup's
/// noise, and batteries on when the team uses them.
pub fn match_sim_config(sim: &SimConfig, team: &TeamConfig, setup: &MatchSetup) -> SimConfig {
    let mut sim = sim.clone();
    for (name, t) in &team.robot_types {
        sim.robot_types
            .entry(name.clone())
            .or_insert_with(|| t.clone());
    }
    sim.vision.noise_scale *= setup.noise;
    sim.battery.enabled |= team.batteries;
    sim
}

/// Both teams' robot types: the team's lineup, repeated to the team size.
pub(crate) fn match_lineup(team: &TeamConfig, setup: &MatchSetup) -> Lineup {
    let types: Vec<String> = (0..setup.team_size)
        .map(|k| team.type_name(k).to_owned())
        .collect();
    Lineup {
        blue: types.clone(),
        yellow: types,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_masters_rules_come_from_the_config_and_bad_ones_are_refused_by_key() {
        let mut team = TeamConfig::default();
        assert_eq!(team.rule_book().unwrap().initial_strategy, "balanced");
        team.rules = Some(
            "min_strategy_interval = 2.0\ninitial_strategy = \"attack\"\n[[strategy]]\nname = \"attack\"\n\
             tasks = [\"goalkeeper\", \"attacker\", \"wing\"]\n"
                .into(),
        );
        assert_eq!(
            team.check().unwrap().rule_book().unwrap().initial_strategy,
            "attack"
        );
        team.rules = Some(
            "min_strategy_interval = 2.0\ninitial_strategy = \"x\"\n[[strategy]]\nname = \"x\"\ntasks = [\"striker\"]\n"
                .into(),
        );
        match team.check().unwrap_err() {
            TeamError::Parameter { field, message } => {
                assert_eq!(field, "team.rules");
                assert!(message.contains("striker"), "{message}");
            }
            other => panic!("{other}"),
        }
        let plain = serde_json::to_string(&TeamConfig::default()).unwrap();
        assert!(!plain.contains("\"rules\""));
        assert!(!plain.contains("shooting_range"));
        let mut team = TeamConfig::default();
        assert_eq!(team.attacker_range(), SHOOTING_RANGE);
        team.shooting_range = Some(1.0);
        assert_eq!(team.check().unwrap().attacker_range(), 1.0);
        team.shooting_range = Some(f64::NAN);
        assert!(matches!(
            team.check().unwrap_err(),
            TeamError::Parameter { field, .. } if field == "team.shooting_range"
        ));
    }

    #[test]
    fn a_claim_changes_what_the_master_believes_and_a_bad_one_is_refused_by_its_key() {
        let mut team = TeamConfig::default();
        team.claimed_ball_control.insert("handler".into(), 0.4);
        let checked = team.check().unwrap();
        let handler = &team.robot_types["handler"];
        // Robot 2 of the lineup is a handler; robot 1 is the sprinter, unclaimed.
        assert_eq!(checked.believed_type(2, handler).ball_control, 0.4);
        assert_eq!(
            checked.believed_type(2, handler).max_wheel_speed,
            handler.max_wheel_speed
        );
        let sprinter = &team.robot_types["sprinter"];
        assert_eq!(checked.believed_type(1, sprinter), *sprinter);
        // Without a claim the key is not written, so older stores' keys stay the same.
        let plain = serde_json::to_string(&TeamConfig::default()).unwrap();
        assert!(!plain.contains("claimed_ball_control"));
        let refusal = |name: &str, claim: f64| {
            let mut team = TeamConfig::default();
            team.claimed_ball_control.insert(name.into(), claim);
            match team.check().unwrap_err() {
                TeamError::Parameter { field, message } => format!("{field}: {message}"),
                other => panic!("{other}"),
            }
        };
        assert_eq!(
            refusal("handler", 1.5),
            "team.claimed_ball_control.handler: must be a ball control from 0 to 1"
        );
        assert!(
            refusal("striker", 0.5)
                .starts_with("team.claimed_ball_control.striker: no founding robot is a striker")
        );
    }

    #[test]
    fn the_defaults_pass_the_check_and_a_bad_value_does_not_even_through_serde() {
        let checked = TeamConfig::default().check().unwrap();
        assert_eq!(checked, ValidTeamConfig::default());
        let json = serde_json::to_string(&checked).unwrap();
        assert_eq!(
            json,
            serde_json::to_string(&ValidTeamConfig::default()).unwrap()
        );
        let bad = json.replace("\"shot_timeout\":3.0", "\"shot_timeout\":-1.0");
        assert_ne!(bad, json);
        let error = serde_json::from_str::<ValidTeamConfig>(&bad).unwrap_err();
        assert!(error.to_string().contains("team.shot_timeout"), "{error}");
        let bonus = TeamConfig {
            switching_bonus: f64::NAN,
            ..TeamConfig::default()
        };
        assert!(bonus.check().is_err());
    }
}
