//! `hymas sim run`: a seeded random-wheel game, then the final state and referee events.

pub(crate) mod serve;

use std::process::ExitCode;

use clap::{Args, Subcommand};
use hymas_geom::norm;
use hymas_sim::{RandomRun, RefereeEvent};

use crate::support::league_args::LeagueArgs;
use crate::support::number_arg::number_in;
use crate::support::say::say;
use hymas_lab::config::Config;

/// `hymas sim ...`
#[derive(Debug, Subcommand)]
pub enum SimCommand {
    /// Play every robot with random wheel speeds, then print the final state and events.
    Run(RunArgs),
    /// Serve the simulator on FIRASim's interface (protobuf over UDP) to any VSSS client.
    Serve(crate::commands::sim::serve::ServeArgs),
}

/// Flags of `hymas sim run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Seed of the wheel policy and the camera noise.
    #[arg(long, default_value_t = 1, value_parser = crate::support::number_arg::seed)]
    seed: u64,
    /// Simulated seconds to run.
    #[arg(long, default_value_t = 10.0, value_parser = number_in(0.0, 86_400.0))]
    seconds: f64,
    #[command(flatten)]
    league: LeagueArgs,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

pub fn run(command: SimCommand, config: &Config) -> anyhow::Result<ExitCode> {
    let args = match command {
        SimCommand::Run(args) => args,
        SimCommand::Serve(args) => return crate::commands::sim::serve::run(&args, config),
    };
    let (league, team_size) = args.league.resolve(&config.sim);
    let report = RandomRun::play(&config.sim, league, team_size, args.seed, args.seconds)?;
    if args.json {
        say!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print_table(&report);
    }
    Ok(ExitCode::SUCCESS)
}

fn print_table(report: &RandomRun) {
    let state = &report.final_state;
    say!(
        "seed {}, {:.2} s simulated ({} steps), {} vision frames dropped",
        report.seed,
        state.time,
        state.step,
        report.frames_dropped
    );
    let ball = state.ball;
    say!(
        "ball at ({:+.3}, {:+.3}) m, moving ({:+.3}, {:+.3}) m/s",
        ball.position[0],
        ball.position[1],
        ball.velocity[0],
        ball.velocity[1]
    );
    say!(
        "{:<10} {:>8} {:>8} {:>8} {:>8}",
        "robot",
        "x m",
        "y m",
        "theta",
        "speed"
    );
    for robot in &state.robots {
        say!(
            "{:<10} {:>+8.3} {:>+8.3} {:>+8.3} {:>8.3}",
            robot.id.to_string(),
            robot.pose.x,
            robot.pose.y,
            robot.pose.theta,
            norm(robot.velocity)
        );
    }
    say!("{} referee events", report.events.len());
    for event in &report.events {
        let line = match event {
            RefereeEvent::Goal {
                time,
                side,
                scored_by,
            } => format!("{time:8.3} s  goal for {scored_by} in the {side:?} goal"),
            RefereeEvent::BallTouched { time, robot } => {
                format!("{time:8.3} s  {robot} touched the ball")
            }
            RefereeEvent::BallStuck { time, position } => format!(
                "{time:8.3} s  ball stuck at ({:+.3}, {:+.3})",
                position[0], position[1]
            ),
            RefereeEvent::Timeout { time } => format!("{time:8.3} s  time is up"),
        };
        say!("{line}");
    }
}
