//! A match between two teams on the simulator: kick-offs after goals, two halves, robot
//! failures and joins on a schedule, and the statistics the CLI prints.
//!
//! A `hymas` team is the architecture: a master agent, and per robot a reasoning and an
//! actuator agent, under a [`Lockstep`] runtime of its own whose world is a port the match
//! fills with percepts and empties of wheel commands each cycle. A `simple` team has the
//! same world model and skills but no master and no roles: the robot nearest the ball
//! chases it, the others hold their kick-off positions. Both teams read one world model,
//! filtered from the camera and the commanded wheel speeds.

use std::collections::BTreeMap;
use std::fmt;
use std::str::FromStr;
use std::sync::{Arc, RwLock};

use hymas_agents::{
    ActuatorAgent, ActuatorConfig, AgentId, Contact, ContactKind, InProcess, LinkFaults, Lockstep,
    MasterAgent, MasterConfig, Percept, Point, ReasoningAgent, ReasoningConfig, TeamKnowledge,
    WheelSpeeds,
};
use hymas_sim::{
    Annotations, Fault, League, Lineup, PlannedPath, Pose, REPLAY_FORMAT_VERSION, RefereeEvent,
    ReplayFrame, ReplayHeader, RobotId, RobotType, RoleLabel, Side, SimConfig, Team, WheelCommand,
    World, kickoff_pose,
};
use serde::{Deserialize, Serialize};

use crate::drive::{DriveLimits, heading_to};
use crate::error::{Result, TeamError, parameter};
use crate::knowledge::{
    SoccerBenefit, SoccerFacts, ability_matrices, ability_rows, soccer_abilities, soccer_rules,
    soccer_tasks,
};
use crate::shot::ShotDecision;
use crate::skills::{
    FieldPlanner, SoccerController, SoccerPolicy, attack, drive_to, plan_path, to_agents,
};
use crate::view::{GameView, Mate, SharedView};
use crate::world_model::{FilterConfig, WorldModel};

/// Which team plays a side.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TeamKind {
    /// The architecture: master, roles, reasoning and actuator agents.
    Hymas,
    /// Nearest robot chases the ball, the others hold fixed positions.
    Simple,
}

impl FromStr for TeamKind {
    type Err = TeamError;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "hymas" => Ok(TeamKind::Hymas),
            "simple" => Ok(TeamKind::Simple),
            other => Err(parameter(
                "team",
                format!("unknown team \"{other}\"; the teams are hymas and simple"),
            )),
        }
    }
}

impl fmt::Display for TeamKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            TeamKind::Hymas => "hymas",
            TeamKind::Simple => "simple",
        })
    }
}

fn parse_team(s: &str, flag: &str) -> Result<Team> {
    match s {
        "blue" => Ok(Team::Blue),
        "yellow" => Ok(Team::Yellow),
        other => Err(parameter(
            flag,
            format!("unknown team colour \"{other}\"; expected blue or yellow"),
        )),
    }
}

/// Seconds from `30s`, `1.5m`, `250ms` or a bare number of seconds; finite and >= 0.
pub fn parse_duration(s: &str, flag: &str) -> Result<f64> {
    let s = s.trim();
    let (number, scale) = if let Some(n) = s.strip_suffix("ms") {
        (n, 1e-3)
    } else if let Some(n) = s.strip_suffix('s') {
        (n, 1.0)
    } else if let Some(n) = s.strip_suffix('m') {
        (n, 60.0)
    } else {
        (s, 1.0)
    };
    let value: f64 = number.parse().map_err(|_| {
        parameter(
            flag,
            format!("\"{s}\" is not a time such as 30s, 1.5m or 20ms"),
        )
    })?;
    if !(value.is_finite() && value >= 0.0) {
        return Err(parameter(
            flag,
            format!("\"{s}\" must be a finite time >= 0"),
        ));
    }
    Ok(value * scale)
}

/// `--fail blue:2@30s`: robot 2 of blue switches off 30 s into the match.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Failure {
    /// The robot's team.
    pub team: Team,
    /// Its number, from 0.
    pub number: u8,
    /// When (s).
    pub at: f64,
}

impl FromStr for Failure {
    type Err = TeamError;
    fn from_str(s: &str) -> Result<Self> {
        let bad = || {
            parameter(
                "--fail",
                format!("\"{s}\" is not TEAM:ROBOT@TIME, for example blue:2@30s"),
            )
        };
        let (who, at) = s.split_once('@').ok_or_else(bad)?;
        let (team, number) = who.split_once(':').ok_or_else(bad)?;
        Ok(Failure {
            team: parse_team(team, "--fail")?,
            number: number.parse().map_err(|_| bad())?,
            at: parse_duration(at, "--fail")?,
        })
    }
}

/// `--join blue@60s`: a new robot joins blue 60 s into the match.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Join {
    /// The team it joins.
    pub team: Team,
    /// When (s).
    pub at: f64,
}

impl FromStr for Join {
    type Err = TeamError;
    fn from_str(s: &str) -> Result<Self> {
        let (team, at) = s.split_once('@').ok_or_else(|| {
            parameter(
                "--join",
                format!("\"{s}\" is not TEAM@TIME, for example blue@60s"),
            )
        })?;
        Ok(Join {
            team: parse_team(team, "--join")?,
            at: parse_duration(at, "--join")?,
        })
    }
}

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
    /// The most robots a hymas team admits.
    pub max_team: usize,
    /// Whether batteries drain during matches (the robots then slow down and their cost
    /// rises).
    pub batteries: bool,
    /// The world model's filter.
    pub filter: FilterConfig,
    /// Extra robot types matches use, added to the simulator's when missing.
    pub robot_types: BTreeMap<String, RobotType>,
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
            max_team: 7,
            batteries: true,
            filter: FilterConfig::default(),
            robot_types,
        }
    }
}

impl TeamConfig {
    /// Checks the ranges.
    pub fn validate(&self) -> Result<()> {
        if self.lineup.is_empty() {
            return Err(parameter("team.lineup", "needs at least one robot type"));
        }
        if !(self.switching_bonus.is_finite() && self.switching_bonus >= 0.0) {
            return Err(parameter(
                "team.switching_bonus",
                "must be a finite number >= 0",
            ));
        }
        if !(1..=11).contains(&self.max_team) {
            return Err(parameter("team.max_team", "must be 1 to 11"));
        }
        Ok(())
    }
}

/// One match's settings (the CLI's flags).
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

    fn validate(&self) -> Result<()> {
        if !(1..=11).contains(&self.team_size) {
            return Err(parameter("--team-size", "must be 1 to 11"));
        }
        if !(self.minutes.is_finite() && self.minutes > 0.0 && self.minutes <= 600.0) {
            return Err(parameter(
                "--minutes",
                "must be a finite number of minutes in (0, 600]",
            ));
        }
        if !(self.loss.is_finite() && (0.0..1.0).contains(&self.loss)) {
            return Err(parameter("--loss", "must be a probability in [0, 1)"));
        }
        if !(self.latency.is_finite() && (0.0..=10.0).contains(&self.latency)) {
            return Err(parameter("--latency", "must be 0 to 10 s"));
        }
        if !(self.noise.is_finite() && (0.0..=100.0).contains(&self.noise)) {
            return Err(parameter("--noise", "must be a finite scale from 0 to 100"));
        }
        for f in &self.failures {
            if usize::from(f.number) >= self.team_size {
                return Err(parameter(
                    "--fail",
                    format!(
                        "{}:{} is not on the field; robots count from 0 to {}",
                        f.team,
                        f.number,
                        self.team_size - 1
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// What happened to one side.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SideReport {
    /// The team that played it.
    pub team: String,
    /// Goals scored.
    pub goals: u32,
    /// Share of the time the side touched the ball last, in [0, 1].
    pub possession: f64,
    /// Shots: the ball leaving a robot of the side toward the goal mouth at speed.
    pub shots: u32,
    /// Role changes of its robots (hymas only), not counting the first roles.
    pub role_changes: u32,
    /// Role changes per minute.
    pub role_changes_per_minute: f64,
    /// For each failure of one of its robots that held a role: seconds until the master's
    /// assignment went on without it (its role held by another, or dropped when fewer
    /// robots play without it).
    pub reassignment_latencies: Vec<f64>,
    /// For each robot that joined: its number, and its first role (none if refused).
    pub joined: Vec<(u8, Option<String>)>,
}

/// A played match.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct MatchReport {
    /// The seed.
    pub seed: u64,
    /// Simulated seconds.
    pub seconds: f64,
    /// Blue's side.
    pub blue: SideReport,
    /// Yellow's side.
    pub yellow: SideReport,
    /// Goals in order: (time, scoring team).
    pub goals: Vec<(f64, Team)>,
}

impl MatchReport {
    /// Blue's goals minus yellow's.
    pub fn goal_difference(&self) -> i64 {
        i64::from(self.blue.goals) - i64::from(self.yellow.goals)
    }
}

/// The port between a hymas team's runtime and the match: percepts in, wheels out.
#[derive(Default)]
struct Port {
    percepts: BTreeMap<u32, Percept>,
    wheels: BTreeMap<u32, WheelSpeeds>,
}

impl hymas_agents::World for Port {
    fn sense(&mut self, robot: hymas_agents::RobotId, percept: &mut Percept) -> bool {
        match self.percepts.get(&robot.0) {
            Some(p) => {
                percept.clone_from(p);
                true
            }
            None => false,
        }
    }
    fn actuate(&mut self, robot: hymas_agents::RobotId, wheels: WheelSpeeds) {
        self.wheels.insert(robot.0, wheels);
    }
    fn step(&mut self, _dt: f64) {}
}

struct HymasState {
    runtime: Lockstep<Port>,
    roles: BTreeMap<u32, Option<String>>,
    assignment: Vec<(hymas_agents::RobotId, String)>,
    /// Failed robots that held a role, and when they failed, until the master drops them.
    pending: Vec<(u8, f64)>,
    paths: Vec<PlannedPath>,
    decisions: Vec<String>,
}

enum Brain {
    Hymas(Box<HymasState>),
    Simple { homes: BTreeMap<u8, Pose> },
}

struct SideState {
    team: Team,
    kind: TeamKind,
    view: SharedView,
    brain: Brain,
    limits: BTreeMap<u8, DriveLimits>,
    report: SideReport,
    shot_armed: bool,
    failed: Vec<u8>,
}

/// A match in progress.
pub struct Match {
    setup: MatchSetup,
    world: World,
    model: WorldModel,
    sides: [SideState; 2],
    shot: Arc<dyn ShotDecision>,
    cycle: u64,
    cycles: u64,
    dt: f64,
    last_touch: Option<Team>,
    possession: [u64; 2],
    goals: Vec<(f64, Team)>,
    half_time_done: bool,
    lineup: Lineup,
    notes: Vec<String>,
    join_type: String,
    /// Events at or before this time (s) have fired.
    fired: f64,
}

fn side_index(team: Team) -> usize {
    match team {
        Team::Blue => 0,
        Team::Yellow => 1,
    }
}

impl Match {
    /// Sets up a match; `shot` is the attackers' shooting decision.
    pub fn new(
        sim: &SimConfig,
        team: &TeamConfig,
        setup: &MatchSetup,
        shot: Arc<dyn ShotDecision>,
    ) -> Result<Self> {
        setup.validate()?;
        team.validate()?;
        for colour in [Team::Blue, Team::Yellow] {
            let joining = setup.joins.iter().filter(|j| j.team == colour).count();
            if setup.team_size + joining > team.max_team {
                return Err(parameter(
                    "--join",
                    format!(
                        "{colour} would have {} robots; team.max_team is {}",
                        setup.team_size + joining,
                        team.max_team
                    ),
                ));
            }
        }
        let mut sim = sim.clone();
        for (name, t) in &team.robot_types {
            sim.robot_types
                .entry(name.clone())
                .or_insert_with(|| t.clone());
        }
        sim.vision.noise_scale *= setup.noise;
        sim.battery.enabled |= team.batteries;
        let types: Vec<String> = (0..setup.team_size)
            .map(|k| team.lineup[k % team.lineup.len()].clone())
            .collect();
        let lineup = Lineup {
            blue: types.clone(),
            yellow: types,
        };
        sim.robot_type(&team.join_type).map_err(|_| {
            parameter(
                "team.join_type",
                format!("unknown robot type \"{}\"", team.join_type),
            )
        })?;
        let world = World::new(&sim, setup.league, &lineup, setup.seed)?;
        let field = world.field().clone();
        let ball_radius = sim.ball.radius;
        let mut filter = team.filter;
        filter.rolling_deceleration = sim.ball.rolling_deceleration;
        let dt = sim.control_dt();
        let cycles = (setup.minutes * 60.0 / dt).round() as u64;
        let make_side = |team_colour: Team, kind: TeamKind| -> Result<SideState> {
            let defends = world.defended_side(team_colour);
            let view: SharedView = Arc::new(RwLock::new(GameView::new(
                field.clone(),
                ball_radius,
                team_colour,
                defends,
            )));
            let mut limits = BTreeMap::new();
            for k in 0..setup.team_size {
                let id = RobotId::new(team_colour, k as u8);
                limits.insert(k as u8, DriveLimits::of(world.robot_type(id)?));
            }
            let brain = match kind {
                TeamKind::Simple => Brain::Simple {
                    homes: (0..setup.team_size)
                        .map(|k| (k as u8, kickoff_pose(&field, defends, k, setup.team_size)))
                        .collect(),
                },
                TeamKind::Hymas => {
                    let salt = if team_colour == Team::Blue { 1 } else { 2 };
                    Brain::Hymas(Box::new(Self::hymas_side(
                        &world,
                        team,
                        setup,
                        team_colour,
                        &view,
                        &shot,
                        dt,
                        salt,
                    )?))
                }
            };
            Ok(SideState {
                team: team_colour,
                kind,
                view,
                brain,
                limits,
                report: SideReport {
                    team: kind.to_string(),
                    ..SideReport::default()
                },
                shot_armed: false,
                failed: Vec::new(),
            })
        };
        let sides = [
            make_side(Team::Blue, setup.blue)?,
            make_side(Team::Yellow, setup.yellow)?,
        ];
        Ok(Self {
            setup: setup.clone(),
            model: WorldModel::new(filter),
            world,
            sides,
            shot,
            cycle: 0,
            cycles,
            dt,
            last_touch: None,
            possession: [0, 0],
            goals: Vec::new(),
            half_time_done: false,
            lineup,
            notes: Vec::new(),
            join_type: team.join_type.clone(),
            fired: f64::NEG_INFINITY,
        })
    }

    #[allow(clippy::too_many_arguments)]
    fn hymas_side(
        world: &World,
        team: &TeamConfig,
        setup: &MatchSetup,
        colour: Team,
        view: &SharedView,
        shot: &Arc<dyn ShotDecision>,
        dt: f64,
        salt: u64,
    ) -> Result<HymasState> {
        // Latency in whole control cycles, as the runtime delivers at cycle starts.
        let cycles = (setup.latency / dt).round() as u32;
        let faults = LinkFaults {
            latency_cycles: [cycles, cycles],
            ..LinkFaults::lossy(setup.loss, setup.seed.wrapping_mul(31).wrapping_add(salt))
        };
        let transport = InProcess::with_faults(faults)?;
        let mut runtime = Lockstep::new(
            Port::default(),
            Box::new(transport),
            dt,
            setup.threads.max(1),
        )?;
        let mut members = Vec::new();
        for k in 0..setup.team_size {
            let id = RobotId::new(colour, k as u8);
            members.push((
                hymas_agents::RobotId(k as u32),
                ability_matrices(world.robot_type(id)?)?,
            ));
        }
        let knowledge = TeamKnowledge {
            abilities: soccer_abilities()?,
            tasks: soccer_tasks()?,
            members,
        };
        let config = MasterConfig {
            switching_bonus: if setup.hysteresis {
                team.switching_bonus
            } else {
                0.0
            },
            max_team: team.max_team,
            ..MasterConfig::default()
        };
        let master = MasterAgent::new(
            knowledge,
            soccer_rules()?,
            config,
            Box::new(SoccerBenefit::new(view.clone())),
        )?
        .with_fact_source(Box::new(SoccerFacts::new(view.clone())));
        runtime.add(Box::new(master))?;
        for k in 0..setup.team_size {
            let id = RobotId::new(colour, k as u8);
            let robot_type = world.robot_type(id)?.clone();
            Self::add_robot_agents(&mut runtime, view, shot, k as u8, &robot_type, false)?;
        }
        Ok(HymasState {
            runtime,
            roles: BTreeMap::new(),
            assignment: Vec::new(),
            pending: Vec::new(),
            paths: Vec::new(),
            decisions: Vec::new(),
        })
    }

    fn add_robot_agents(
        runtime: &mut Lockstep<Port>,
        view: &SharedView,
        shot: &Arc<dyn ShotDecision>,
        number: u8,
        robot_type: &RobotType,
        candidate: bool,
    ) -> Result<()> {
        let robot = hymas_agents::RobotId(u32::from(number));
        let limits = DriveLimits::of(robot_type);
        let radius = robot_type.size / 2.0 * std::f64::consts::SQRT_2;
        let reasoning_config = ReasoningConfig {
            radius,
            // Soccer robots cross a metre in a second: look 0.6 s ahead, not the default 2 s,
            // or every teammate's path conflicts with every other.
            horizon: 0.6,
            ..ReasoningConfig::default()
        };
        let mut reasoning = ReasoningAgent::new(
            robot,
            reasoning_config,
            Box::new(SoccerPolicy::new(view.clone(), number, shot.clone())),
            Box::new(FieldPlanner::new(view.clone(), number)),
        )?;
        if candidate {
            reasoning = reasoning.as_candidate(ability_rows(robot_type));
        }
        let actuator_config = ActuatorConfig {
            radius,
            track: robot_type.track_width,
            max_wheel_speed: robot_type.max_wheel_speed,
            // Walls: the ball is often against one and must still be played.
            reflex_walls: false,
            reflex_robots: true,
            reflex_time: 0.08,
            reflex_margin: 0.005,
            ..ActuatorConfig::default()
        };
        runtime.add(Box::new(reasoning))?;
        runtime.add(Box::new(ActuatorAgent::new(
            robot,
            actuator_config,
            Box::new(SoccerController { limits }),
        )?))?;
        Ok(())
    }

    /// The replay's first line for this match.
    pub fn replay_header(&self, program: &str) -> ReplayHeader {
        ReplayHeader {
            format_version: REPLAY_FORMAT_VERSION,
            program: program.to_owned(),
            title: format!(
                "match {} (blue) vs {} (yellow), seed {}",
                self.setup.blue, self.setup.yellow, self.setup.seed
            ),
            league: self.setup.league,
            field: self.world.field().clone(),
            lineup: self.lineup.clone(),
            blue_defends: Side::Left,
            control_hz: 1.0 / self.dt,
            seed: self.setup.seed,
        }
    }

    /// Whether the match is over.
    pub fn is_over(&self) -> bool {
        self.cycle >= self.cycles
    }

    /// The simulator.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The shared world model.
    pub fn world_model(&self) -> &WorldModel {
        &self.model
    }

    /// The current roles of `team`'s robots (hymas only): (number, role).
    pub fn roles(&self, team: Team) -> Vec<(u8, String)> {
        match &self.sides[side_index(team)].brain {
            Brain::Hymas(h) => h
                .roles
                .iter()
                .filter_map(|(k, r)| r.as_ref().map(|r| (*k as u8, r.clone())))
                .collect(),
            Brain::Simple { .. } => Vec::new(),
        }
    }

    /// The master's current assignment of `team` (hymas only).
    pub fn assignment(&self, team: Team) -> Vec<(u8, String)> {
        match &self.sides[side_index(team)].brain {
            Brain::Hymas(h) => h
                .assignment
                .iter()
                .map(|(r, t)| (r.0 as u8, t.clone()))
                .collect(),
            Brain::Simple { .. } => Vec::new(),
        }
    }

    /// Plays the whole match.
    pub fn play(mut self) -> Result<MatchReport> {
        while !self.is_over() {
            self.step(false)?;
        }
        Ok(self.report())
    }

    /// The statistics so far.
    pub fn report(&self) -> MatchReport {
        let cycles = self.cycle.max(1) as f64;
        let minutes = self.cycle as f64 * self.dt / 60.0;
        let side = |k: usize| {
            let mut r = self.sides[k].report.clone();
            r.possession = self.possession[k] as f64 / cycles;
            r.role_changes_per_minute = if minutes > 0.0 {
                f64::from(r.role_changes) / minutes
            } else {
                0.0
            };
            r
        };
        MatchReport {
            seed: self.setup.seed,
            seconds: self.cycle as f64 * self.dt,
            blue: side(0),
            yellow: side(1),
            goals: self.goals.clone(),
        }
    }

    fn refresh_views(&mut self) {
        let state = self.world.state();
        let time = self.cycle as f64 * self.dt;
        let time_left = (self.cycles as f64 * self.dt - time).max(0.0);
        let score = [
            self.goals.iter().filter(|g| g.1 == Team::Blue).count() as u32,
            self.goals.iter().filter(|g| g.1 == Team::Yellow).count() as u32,
        ];
        for (k, side) in self.sides.iter().enumerate() {
            let mut view = side
                .view
                .write()
                .unwrap_or_else(std::sync::PoisonError::into_inner);
            view.time = time;
            view.time_left = time_left;
            view.defends = self.world.defended_side(side.team);
            view.ball = self.model.ball();
            view.score = (score[k], score[1 - k]);
            view.mates.clear();
            view.opponents.clear();
            for (id, estimate) in self.model.robots() {
                if id.team == side.team {
                    let Some(truth) = state.robot(id) else {
                        continue;
                    };
                    let Some(&limits) = side.limits.get(&id.number) else {
                        continue;
                    };
                    view.mates.push(Mate {
                        number: id.number,
                        estimate,
                        limits,
                        battery: truth.condition.battery,
                        powered: truth.condition.powered && !side.failed.contains(&id.number),
                    });
                } else {
                    view.opponents.push(estimate.pose);
                }
            }
        }
    }

    fn apply_schedule(&mut self, time: f64) -> Result<()> {
        // Each scheduled event fires once, at the first cycle at or after its time.
        let fired = self.fired;
        let failures: Vec<Failure> = self
            .setup
            .failures
            .iter()
            .copied()
            .filter(|f| f.at <= time && f.at > fired)
            .collect();
        let joins: Vec<Join> = self
            .setup
            .joins
            .iter()
            .copied()
            .filter(|j| j.at <= time && j.at > fired)
            .collect();
        self.fired = time;
        for f in failures {
            let id = RobotId::new(f.team, f.number);
            self.world.inject_fault(id, Fault::SwitchedOff)?;
            let side = &mut self.sides[side_index(f.team)];
            side.failed.push(f.number);
            self.notes.push(format!("{id} breaks down"));
            if let Brain::Hymas(h) = &mut side.brain {
                h.runtime
                    .kill_robot(hymas_agents::RobotId(u32::from(f.number)));
                let held_a_role = h.assignment.iter().any(|(r, _)| r.0 == u32::from(f.number));
                if held_a_role {
                    h.pending.push((f.number, time));
                }
            }
        }
        for j in joins {
            self.join(j.team)?;
        }
        Ok(())
    }

    fn join(&mut self, team: Team) -> Result<()> {
        let side_k = side_index(team);
        let defends = self.world.defended_side(team);
        let field = self.world.field().clone();
        let count = self
            .world
            .state()
            .robots
            .iter()
            .filter(|r| r.id.team == team)
            .count();
        // Enter from the touchline of the own half, away from the other robots.
        let x = defends.sign() * field.length * 0.25;
        let y = if count % 2 == 0 { 1.0 } else { -1.0 } * (field.width / 2.0 - 0.08);
        let pose = Pose::new(x, y, -y.signum() * std::f64::consts::FRAC_PI_2);
        let id = self.world.add_robot(team, &self.join_type, pose)?;
        let robot_type = self.world.robot_type(id)?.clone();
        self.notes.push(format!("{id} joins"));
        let side = &mut self.sides[side_k];
        side.limits.insert(id.number, DriveLimits::of(&robot_type));
        match &mut side.brain {
            Brain::Hymas(h) => {
                Self::add_robot_agents(
                    &mut h.runtime,
                    &side.view,
                    &self.shot,
                    id.number,
                    &robot_type,
                    true,
                )?;
                side.report.joined.push((id.number, None));
            }
            Brain::Simple { homes } => {
                homes.insert(id.number, pose);
                side.report.joined.push((id.number, None));
            }
        }
        Ok(())
    }

    fn kickoff(&mut self) -> Result<()> {
        let field = self.world.field().clone();
        let state = self.world.state();
        for side in &self.sides {
            let defends = self.world.defended_side(side.team);
            let n = state
                .robots
                .iter()
                .filter(|r| r.id.team == side.team)
                .count();
            for r in state.robots.iter().filter(|r| r.id.team == side.team) {
                if side.failed.contains(&r.id.number) {
                    continue;
                }
                let k = usize::from(r.id.number);
                let pose = kickoff_pose(&field, defends, k.min(10), n.max(k + 1));
                self.world.place_robot(r.id, pose)?;
            }
        }
        self.world.place_ball([0.0, 0.0], [0.0, 0.0])?;
        self.world.reset_referee();
        // The world model is kept: each placed robot and the ball jump, and a jump restarts
        // that track alone.
        self.last_touch = None;
        Ok(())
    }

    fn hymas_cycle(
        side: &mut SideState,
        model: &WorldModel,
        time: f64,
        want_frame: bool,
    ) -> Vec<(RobotId, WheelCommand)> {
        let team = side.team;
        let Brain::Hymas(h) = &mut side.brain else {
            return Vec::new();
        };
        let port = h.runtime.world_mut();
        port.percepts.clear();
        let mates: Vec<(u8, Pose)> = model
            .robots()
            .filter(|(id, _)| id.team == team)
            .map(|(id, e)| (id.number, e.pose))
            .collect();
        for &(k, pose) in &mates {
            let contacts = mates
                .iter()
                .filter(|(j, p)| *j != k && (p.x - pose.x).hypot(p.y - pose.y) < 0.3)
                .map(|&(j, p)| Contact {
                    point: Point::new(p.x, p.y),
                    radius: 0.05,
                    kind: ContactKind::Robot(hymas_agents::RobotId(u32::from(j))),
                })
                .collect();
            port.percepts.insert(
                u32::from(k),
                Percept {
                    pose: to_agents(pose),
                    contacts,
                },
            );
        }
        let record = h.runtime.step();
        h.paths.clear();
        h.decisions.clear();
        for agent in &record.agents {
            if want_frame {
                for d in &agent.decisions {
                    h.decisions.push(format!("{team} {}: {d}", agent.id));
                }
            }
            match agent.id {
                AgentId::Master => h.assignment = agent.assignment().to_vec(),
                AgentId::Reasoning(r) if agent.alive => {
                    let old = h.roles.get(&r.0).cloned().flatten();
                    if old.as_deref() != agent.role() {
                        if old.is_some() && agent.role().is_some() {
                            side.report.role_changes += 1;
                        }
                        h.roles.insert(r.0, agent.role().map(str::to_owned));
                    }
                    if want_frame && let Some(t) = agent.target() {
                        h.paths.push(PlannedPath {
                            robot: RobotId::new(team, r.0 as u8),
                            points: vec![[t.x, t.y]],
                        });
                    }
                }
                _ => {}
            }
        }
        // Joined robots: their first role.
        for (number, role) in &mut side.report.joined {
            if role.is_none() {
                *role = h
                    .assignment
                    .iter()
                    .find(|(r, _)| r.0 == u32::from(*number))
                    .map(|(_, t)| t.clone());
            }
        }
        // Failed robots: how long until the master goes on without them. Their role is
        // then held by another robot, or left empty when the strategy's first tasks for
        // the fewer robots left do not include it.
        let assignment = &h.assignment;
        h.pending.retain(|(number, at)| {
            let refilled =
                !assignment.is_empty() && assignment.iter().all(|(r, _)| r.0 != u32::from(*number));
            if refilled {
                side.report.reassignment_latencies.push(time - at);
            }
            !refilled
        });
        let port = h.runtime.world_mut();
        std::mem::take(&mut port.wheels)
            .into_iter()
            .filter(|(k, _)| !side.failed.contains(&(*k as u8)))
            .map(|(k, w)| {
                (
                    RobotId::new(team, k as u8),
                    WheelCommand::new(w.left, w.right),
                )
            })
            .collect()
    }

    fn simple_cycle(side: &SideState, shot: &dyn ShotDecision) -> Vec<(RobotId, WheelCommand)> {
        let Brain::Simple { homes } = &side.brain else {
            return Vec::new();
        };
        let view = GameView::read(&side.view);
        let ball = view.ball_position();
        let chaser = view
            .mates
            .iter()
            .filter(|m| m.powered)
            .min_by(|a, b| {
                let da = (a.estimate.pose.x - ball[0]).hypot(a.estimate.pose.y - ball[1]);
                let db = (b.estimate.pose.x - ball[0]).hypot(b.estimate.pose.y - ball[1]);
                da.total_cmp(&db)
            })
            .map(|m| m.number);
        let mut commands = Vec::new();
        for m in view.mates.iter().filter(|m| m.powered) {
            let pose = m.estimate.pose;
            let target = if Some(m.number) == chaser {
                attack(&view, pose, &m.limits, shot).pose
            } else {
                let home = homes.get(&m.number).copied().unwrap_or(pose);
                Pose::new(home.x, home.y, heading_to(home.position(), ball))
            };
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
            let wheels = drive_to(&m.limits, pose, waypoint, m.limits.max_wheel_speed);
            commands.push((RobotId::new(side.team, m.number), wheels));
        }
        commands
    }

    /// Plays one control cycle; returns its replay frame when `want_frame`.
    pub fn step(&mut self, want_frame: bool) -> Result<Option<ReplayFrame>> {
        let time = self.cycle as f64 * self.dt;
        self.notes.clear();
        if !self.half_time_done && self.cycle >= self.cycles / 2 && self.cycles > 1 {
            self.half_time_done = true;
            let blue = self.world.defended_side(Team::Blue);
            self.world.set_blue_defends(blue.opposite());
            for side in &mut self.sides {
                if let Brain::Simple { homes } = &mut side.brain {
                    for home in homes.values_mut() {
                        *home = Pose::new(
                            -home.x,
                            home.y,
                            hymas_sim::wrap_angle(home.theta + std::f64::consts::PI),
                        );
                    }
                }
            }
            self.notes.push("half time: ends changed".to_owned());
            self.kickoff()?;
        }
        self.apply_schedule(time)?;
        if self.cycle == 0 {
            self.model.update(time, None);
            let state = self.world.state();
            // The first frame: the camera's view of the placement.
            let frame = hymas_sim::VisionFrame {
                frame_number: 0,
                time,
                ball: state.ball.position,
                robots: state
                    .robots
                    .iter()
                    .map(|r| hymas_sim::RobotObservation {
                        id: r.id,
                        pose: r.pose,
                    })
                    .collect(),
            };
            self.model.update(time, Some(&frame));
        }
        self.refresh_views();
        let mut commands = Vec::new();
        for side in &mut self.sides {
            let mut c = match side.kind {
                TeamKind::Hymas => Self::hymas_cycle(side, &self.model, time, want_frame),
                TeamKind::Simple => Self::simple_cycle(side, self.shot.as_ref()),
            };
            commands.append(&mut c);
        }
        for &(id, wheels) in &commands {
            let track = self.world.robot_type(id)?.track_width;
            self.model.command(id, wheels, track);
        }
        let output = self.world.step(&commands)?;
        self.cycle += 1;
        let now = self.cycle as f64 * self.dt;
        self.model.update(now, output.vision.as_ref());
        let mut goal = false;
        for event in &output.events {
            match *event {
                RefereeEvent::Goal {
                    time, scored_by, ..
                } => {
                    self.goals.push((time, scored_by));
                    self.sides[side_index(scored_by)].report.goals += 1;
                    self.notes.push(format!("goal for {scored_by}"));
                    goal = true;
                }
                RefereeEvent::BallTouched { robot, .. } => {
                    self.last_touch = Some(robot.team);
                    self.sides[side_index(robot.team)].shot_armed = true;
                    self.sides[side_index(robot.team.opponent())].shot_armed = false;
                }
                RefereeEvent::BallStuck { .. } => {
                    let clear = output
                        .state
                        .robots
                        .iter()
                        .all(|r| r.pose.x.hypot(r.pose.y) > 0.1);
                    if clear {
                        self.world.place_ball([0.0, 0.0], [0.0, 0.0])?;
                        self.world.reset_referee();
                        self.notes
                            .push("ball stuck: replaced on the centre spot".to_owned());
                    }
                }
                RefereeEvent::Timeout { .. } => {}
            }
        }
        if let Some(team) = self.last_touch {
            self.possession[side_index(team)] += 1;
        }
        self.count_shots(&output.state);
        if goal {
            self.kickoff()?;
        }
        if !want_frame {
            return Ok(None);
        }
        let mut annotations = Annotations::default();
        for side in &self.sides {
            if let Brain::Hymas(h) = &side.brain {
                for (k, r) in &h.roles {
                    if let Some(r) = r {
                        annotations.roles.push(RoleLabel {
                            robot: RobotId::new(side.team, *k as u8),
                            role: r.clone(),
                        });
                    }
                }
                annotations.paths.extend(h.paths.iter().cloned());
                annotations.notes.extend(h.decisions.iter().cloned());
            }
        }
        annotations.notes.append(&mut self.notes);
        Ok(Some(ReplayFrame {
            state: output.state,
            vision: output.vision,
            events: output.events,
            annotations,
        }))
    }

    fn count_shots(&mut self, state: &hymas_sim::WorldState) {
        let field = self.world.field();
        let v = state.ball.velocity;
        let speed = v[0].hypot(v[1]);
        if speed < 0.8 {
            return;
        }
        for k in 0..2 {
            if !self.sides[k].shot_armed {
                continue;
            }
            let team = self.sides[k].team;
            let target = self.world.defended_side(team.opponent());
            let line = field.goal_line_x(target);
            let p = state.ball.position;
            let toward = (line - p[0]) * v[0] > 0.0;
            if !toward {
                continue;
            }
            let t = (line - p[0]) / v[0];
            let y = p[1] + v[1] * t;
            if y.abs() < field.goal_width / 2.0 + 0.05 {
                self.sides[k].report.shots += 1;
                self.sides[k].shot_armed = false;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specs_parse_and_bad_ones_name_the_flag() {
        let f: Failure = "blue:2@30s".parse().unwrap();
        assert_eq!((f.team, f.number, f.at), (Team::Blue, 2, 30.0));
        let j: Join = "yellow@1.5m".parse().unwrap();
        assert_eq!((j.team, j.at), (Team::Yellow, 90.0));
        for bad in [
            "blue2@30s",
            "red:1@3s",
            "blue:1@NaN",
            "blue:x@1s",
            "blue:1@-3s",
        ] {
            let e = bad.parse::<Failure>().unwrap_err().to_string();
            assert!(e.starts_with("--fail"), "{e}");
        }
        assert!("hymas".parse::<TeamKind>().is_ok());
        assert!(
            "robots"
                .parse::<TeamKind>()
                .unwrap_err()
                .to_string()
                .contains("hymas and simple")
        );
        assert_eq!(parse_duration("20ms", "--latency").unwrap(), 0.02);
    }
}
