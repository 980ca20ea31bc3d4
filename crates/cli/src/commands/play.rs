//! `hymas play`: the hymas team (or the simple one) as a client of any FIRASim-compatible
//! simulator: `hymas sim serve`, FIRASim, or the league's real setup. Parsing and printing
//! only; the client is in `hymas-league`.

use std::net::{Ipv4Addr, SocketAddr, SocketAddrV4};
use std::process::ExitCode;
use std::time::Duration;

use clap::Args;
use hymas_league::{ClientEndpoints, Ended, FIRASIM_WHEEL_RADIUS, PlayOptions, play};
use hymas_sim::{League, Side, Team};
use hymas_team::matches::{MatchSetup, RemoteTeam, TeamKind};

use crate::support::choice::{PLAYED_BY_HYMAS, choice, choice_of};
use crate::support::league_args::team_size;
use crate::support::number_arg::number_in;
use crate::support::say::say;
use hymas_lab::config::Config;

/// Flags of `hymas play`.
#[derive(Debug, Args)]
pub struct PlayArgs {
    /// The team's colour.
    #[arg(long, value_parser = choice::<Team>())]
    color: Team,
    /// Which team plays.
    #[arg(long, default_value = "hymas", value_parser = choice_of(&PLAYED_BY_HYMAS))]
    team: TeamKind,
    /// The field.
    #[arg(long, default_value = "small", value_parser = choice::<League>())]
    league: League,
    /// Robots a side [default: the league's `team_size`: 3 on the small field, 5 on the middle one].
    #[arg(long, value_parser = clap::value_parser!(u8).range(1..=11))]
    team_size: Option<u8>,
    /// Vision in.
    #[arg(long, default_value = "224.0.0.1:10002", value_name = "ADDR:PORT")]
    vision: SocketAddrV4,
    /// The simulator's command port.
    #[arg(long, default_value = "127.0.0.1:20011", value_name = "ADDR:PORT")]
    commands: SocketAddr,
    /// Referee commands in.
    #[arg(long, default_value = "224.5.23.2:10003", value_name = "ADDR:PORT")]
    referee_addr: SocketAddrV4,
    /// Placements out.
    #[arg(long, default_value = "224.5.23.2:10004", value_name = "ADDR:PORT")]
    placements_addr: SocketAddrV4,
    /// The interface multicast is joined and sent on.
    #[arg(long, default_value = "127.0.0.1", value_name = "ADDR")]
    interface: Ipv4Addr,
    /// The attackers' shooting decision: a model from `hymas shoot train` [default: the
    /// geometric rule].
    #[arg(long, value_name = "FILE")]
    shot_model: Option<std::path::PathBuf>,
    /// Stop once a frame's time reaches this (s) [default: when the frames stop].
    #[arg(long, value_parser = number_in(0.0, 86_400.0))]
    seconds: Option<f64>,
    /// The match's length in minutes, for the team's sense of time left.
    #[arg(long, default_value_t = 10.0, value_parser = number_in(0.001, 600.0))]
    minutes: f64,
    /// Wheel radius (m) turning rim speeds into the rad/s sent.
    #[arg(long, default_value_t = FIRASIM_WHEEL_RADIUS, value_parser = number_in(0.001, 1.0))]
    wheel_radius: f64,
    /// Print a JSON report at the end.
    #[arg(long)]
    json: bool,
}

pub fn run(args: &PlayArgs, config: &Config) -> anyhow::Result<ExitCode> {
    let league = args.league;
    let team_size = team_size(&config.sim, league, args.team_size);
    let colour = args.color;
    // As FIRASim: blue defends the left goal.
    let defends = match colour {
        Team::Blue => Side::Left,
        Team::Yellow => Side::Right,
    };
    let kind = args.team;
    let mut setup = MatchSetup::new(league, team_size, 1);
    setup.minutes = args.minutes;
    setup.blue = kind;
    setup.yellow = kind;
    let shot = crate::commands::r#match::args::shot_decision(args.shot_model.as_deref())?;
    let mut team = RemoteTeam::new(&config.sim, &config.team, &setup, colour, defends, shot)?;
    let options = PlayOptions {
        colour,
        endpoints: ClientEndpoints {
            vision: args.vision,
            commands: args.commands,
            referee: args.referee_addr,
            placements: args.placements_addr,
            interface: args.interface,
        },
        seconds: args.seconds,
        wheel_radius: args.wheel_radius,
        silence: Duration::from_secs(2),
    };
    crate::support::interrupt::catch("frame");
    let report = play(&mut team, &options, crate::support::interrupt::flag())?;
    if args.json {
        say!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        say!(
            "{} frames played to {:.2} s: blue {} - {} yellow ({} referee calls, {} placements sent)",
            report.frames,
            f64::from(report.last_step_ms) / 1000.0,
            report.goals_blue,
            report.goals_yellow,
            report.referee_calls,
            report.placements_sent
        );
    }
    Ok(if report.ended == Ended::Interrupted {
        crate::support::interrupt::exit_code()
    } else {
        ExitCode::SUCCESS
    })
}
