//! `hymas agent master` and `hymas agent robot`: one process of a team whose agents talk
//! over zenoh (`hymas-net`), with its own camera on the simulator's vision group. Parsing
//! and printing only.

use std::net::{Ipv4Addr, SocketAddr, SocketAddrV4};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, UNIX_EPOCH};

use clap::{Args, Subcommand, ValueEnum};
use hymas_agents::AgentKind;
use hymas_league::FIRASIM_WHEEL_RADIUS;
use hymas_net::process::{AgentProcess, CameraEndpoints, ProcessOptions, run_process};
use hymas_net::{DEFAULT_MASTER_ADDRESS, NetConfig};
use hymas_sim::{League, Team};
use hymas_team::matches::MatchSetup;

use crate::support::choice::choice;
use crate::support::league_args::team_size;
use crate::support::number_arg::number_in;
use crate::support::output::{self, Kind};
use crate::support::say::{say, tell};
use hymas_lab::config::Config;

/// The processes of a team.
#[derive(Debug, Subcommand)]
pub enum AgentCommand {
    /// The team's master agent: roles, breakdowns, joins.
    Master(MasterArgs),
    /// One robot's reasoning and actuator agents (or one of them).
    Robot(RobotArgs),
}

/// Which of a robot's agents a process runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Only {
    /// The reasoning agent alone (on a host).
    Reasoning,
    /// The actuator agent alone (on the robot).
    Actuator,
}

/// Flags every team process takes.
#[derive(Debug, Args)]
pub struct ProcessArgs {
    /// The team's colour (in the simulator, and its key space on the network), as `hymas
    /// play --color`; `--team` is read as before.
    #[arg(long = "color", alias = "team", value_parser = choice::<Team>())]
    team: Team,
    /// This agent's certificates (`hymas certs issue`): mutual TLS on every link and the
    /// team's access control. Required unless --insecure.
    #[arg(long, value_name = "DIR")]
    tls: Option<PathBuf>,
    /// Plain TCP, without certificates: any process that reaches an endpoint can read and
    /// forge the team's messages. For a machine of your own only.
    #[arg(long, conflicts_with = "tls")]
    insecure: bool,
    /// Connect to these zenoh endpoints (repeatable) [default: the master's,
    /// tls/127.0.0.1:7447, or tcp/ with --insecure].
    #[arg(long, value_name = "ENDPOINT")]
    connect: Vec<String>,
    /// Listen on these zenoh endpoints (repeatable) [default: tls/127.0.0.1:0 (tcp/ with
    /// --insecure), any free port; the master's on tls/127.0.0.1:7447].
    #[arg(long, value_name = "ENDPOINT")]
    listen: Vec<String>,
    /// zenoh's multicast scouting (off by default: slow or broken in containers).
    #[arg(long)]
    multicast_scouting: bool,
    /// The field.
    #[arg(long, default_value = "small", value_parser = choice::<League>())]
    league: League,
    /// Robots a side [default: 3 on the small field, 5 on the middle one].
    #[arg(long, value_parser = clap::value_parser!(u8).range(1..=7))]
    team_size: Option<u8>,
    /// The match's length in minutes, for the team's sense of time left.
    #[arg(long, default_value_t = 10.0, value_parser = number_in(0.001, 600.0))]
    minutes: f64,
    /// Vision in: the simulator's camera.
    #[arg(long, default_value = "224.0.0.1:10002", value_name = "ADDR:PORT")]
    vision: SocketAddrV4,
    /// The simulator's command port (actuators send wheel speeds there).
    #[arg(long, default_value = "127.0.0.1:20011", value_name = "ADDR:PORT")]
    commands: SocketAddr,
    /// The interface multicast is joined on.
    #[arg(long, default_value = "127.0.0.1", value_name = "ADDR")]
    interface: Ipv4Addr,
    /// Wheel radius (m) turning rim speeds into the rad/s sent.
    #[arg(long, default_value_t = FIRASIM_WHEEL_RADIUS, value_parser = number_in(0.001, 1.0))]
    wheel_radius: f64,
    /// Cycle 0 of the team's clock, Unix milliseconds (processes given the same epoch
    /// number their cycles alike) [default: when the process starts].
    #[arg(long, value_name = "MS")]
    epoch_ms: Option<u64>,
    /// Stop after this many wall seconds [default: at a signal].
    #[arg(long, value_parser = number_in(0.0, 86_400.0))]
    seconds: Option<f64>,
    /// Append decisions and counts to this file, one JSON object a line: a new file, or the
    /// events file of an earlier process (a restarted robot's); any other file is refused.
    #[arg(long, value_name = "FILE")]
    events: Option<PathBuf>,
    /// With --events: replace whatever the file holds, even the --config file.
    #[arg(long)]
    force: bool,
    /// Print a JSON report at the end.
    #[arg(long)]
    json: bool,
}

/// Flags of `hymas agent master`.
#[derive(Debug, Args)]
pub struct MasterArgs {
    #[command(flatten)]
    common: ProcessArgs,
}

/// Flags of `hymas agent robot`.
#[derive(Debug, Args)]
pub struct RobotArgs {
    #[command(flatten)]
    common: ProcessArgs,
    /// The robot's number in the team, from 0.
    #[arg(long, value_parser = clap::value_parser!(u8).range(0..=6))]
    id: u8,
    /// Run one of its agents only.
    #[arg(long, value_enum)]
    only: Option<Only>,
    /// Ask the master to join (a robot restarted or added).
    #[arg(long)]
    candidate: bool,
    /// The attackers' shooting decision: a model from `hymas shoot train` [default: the
    /// geometric rule].
    #[arg(long, value_name = "FILE")]
    shot_model: Option<PathBuf>,
}

pub fn run(command: AgentCommand, config: &Config) -> anyhow::Result<ExitCode> {
    hymas_net::zenoh_log_from_env();
    let (common, which, shot_model) = match &command {
        AgentCommand::Master(args) => (&args.common, AgentProcess::Master, None),
        AgentCommand::Robot(args) => (
            &args.common,
            AgentProcess::Robot {
                number: args.id,
                only: args.only.map(|o| match o {
                    Only::Reasoning => AgentKind::Reasoning,
                    Only::Actuator => AgentKind::Actuator,
                }),
                candidate: args.candidate,
            },
            args.shot_model.as_deref(),
        ),
    };
    let options = options(common, which, shot_model, config)?;
    if common.insecure {
        tell!(
            "warning: --insecure: plain TCP, no certificates: any process that reaches this \
             one's endpoints can read and forge its team's messages"
        );
    }
    crate::support::interrupt::catch("cycle");
    let report = run_process(&options, which, crate::support::interrupt::flag())?;
    if common.json {
        say!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        let misses: u64 = report.deadline_misses.values().sum();
        say!(
            "{}: {:.1} s, {} frames, {} deadlines missed, {} messages sent, {} received",
            report.process,
            report.seconds,
            report.frames,
            misses,
            report.transport.sent,
            report.transport.received
        );
    }
    Ok(if crate::support::interrupt::requested() {
        crate::support::interrupt::exit_code()
    } else {
        ExitCode::SUCCESS
    })
}

fn options(
    common: &ProcessArgs,
    which: AgentProcess,
    shot_model: Option<&std::path::Path>,
    config: &Config,
) -> anyhow::Result<ProcessOptions> {
    if common.tls.is_none() && !common.insecure {
        anyhow::bail!(
            "--tls DIR is needed: the certificates `hymas certs issue` made for this agent \
             (or --insecure, for plain TCP that any process can join)"
        );
    }
    let league = common.league;
    let team_size = team_size(&config.sim, league, common.team_size);
    let colour = common.team;
    let mut setup = MatchSetup::new(league, team_size, 1);
    setup.minutes = common.minutes;
    if let AgentProcess::Robot { number, .. } = which
        && usize::from(number) >= team_size
    {
        anyhow::bail!(
            "--id {number}: a team of {team_size} has robots 0 to {}",
            team_size - 1
        );
    }
    let master_listens = which == AgentProcess::Master;
    let mut net = NetConfig {
        multicast_scouting: common.multicast_scouting,
        tls: common.tls.clone(),
        ..NetConfig::default()
    };
    let master = net.endpoint(DEFAULT_MASTER_ADDRESS);
    net.listen = if common.listen.is_empty() && master_listens && common.connect.is_empty() {
        vec![master.clone()]
    } else if common.listen.is_empty() {
        vec![net.endpoint("127.0.0.1:0")]
    } else {
        common.listen.clone()
    };
    net.connect = if common.connect.is_empty() && !master_listens {
        vec![master]
    } else {
        common.connect.clone()
    };
    net.check()?;
    if let Some(path) = &common.events {
        let inputs: Vec<_> = shot_model
            .iter()
            .map(|&model| ("--shot-model", model))
            .collect();
        output::check("--events", path, &Kind::Events, &inputs, common.force)?;
        if common.force {
            std::fs::File::create(path).map_err(|e| {
                anyhow::anyhow!("--events {}: cannot replace it: {e}", path.display())
            })?;
        }
    }
    Ok(ProcessOptions {
        team_name: colour.to_string(),
        colour,
        sim: config.sim.clone(),
        team: config.team.clone(),
        setup,
        net,
        camera: CameraEndpoints {
            vision: common.vision,
            commands: common.commands,
            interface: common.interface,
            wheel_radius: common.wheel_radius,
        },
        epoch: common
            .epoch_ms
            .map(|ms| UNIX_EPOCH + Duration::from_millis(ms)),
        seconds: common.seconds,
        events: common.events.clone(),
        shot: crate::commands::r#match::args::shot_decision(shot_model)?,
        notice: |text| tell!("{text}"),
    })
}
