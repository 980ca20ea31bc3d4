//! `hymas sim run`: a seeded random-wheel game, then the final state and referee events.

use std::process::ExitCode;

use clap::{Args, Subcommand};
use hymas_geom::norm;
use hymas_sim::{Lineup, PlayerId, RefereeEvent, WheelCommand, World, WorldState};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use crate::config::Config;
use crate::league_args::LeagueArgs;
use crate::number_arg::number_in;

/// `hymas sim ...`
#[derive(Debug, Subcommand)]
pub enum SimCommand {
    /// Play every robot with random wheel speeds, then print the final state and events.
    Run(RunArgs),
}

/// Flags of `hymas sim run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Seed of the wheel policy and the camera noise.
    #[arg(long, default_value_t = 1)]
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

/// How often each robot picks new random wheel speeds (s).
const POLICY_PERIOD: f64 = 0.5;
/// Seed stream of the wheel policy; the camera uses its own.
const POLICY_STREAM: u64 = 2;

#[derive(Serialize)]
struct RunReport<'a> {
    seed: u64,
    seconds: f64,
    frames_dropped: u64,
    final_state: &'a WorldState,
    events: &'a [RefereeEvent],
}

pub fn run(command: SimCommand, config: &Config) -> anyhow::Result<ExitCode> {
    let SimCommand::Run(args) = command;
    let (league, team_size) = args.league.resolve(&config.sim);
    let mut world = World::new(&config.sim, league, &Lineup::uniform(team_size), args.seed)?;
    let mut rng = ChaCha8Rng::seed_from_u64(args.seed);
    rng.set_stream(POLICY_STREAM);
    let steps = (args.seconds * config.sim.physics.control_hz).round() as u64;
    let period = (POLICY_PERIOD * config.sim.physics.control_hz)
        .round()
        .max(1.0) as u64;
    let ids: Vec<PlayerId> = world.state().robots.iter().map(|r| r.id).collect();
    let mut commands: Vec<(PlayerId, WheelCommand)> = Vec::new();
    let mut events = Vec::new();
    let mut dropped = 0;
    let mut state = world.state();
    for step in 0..steps {
        if step % period == 0 {
            commands.clear();
            for &id in &ids {
                let top = world.robot_type(id)?.max_wheel_speed;
                let left = rng.random_range(-top..=top);
                let right = rng.random_range(-top..=top);
                commands.push((id, WheelCommand::new(left, right)));
            }
        }
        let output = world.step(&commands)?;
        dropped += u64::from(output.vision.is_none());
        events.extend(output.events);
        state = output.state;
    }
    let report = RunReport {
        seed: args.seed,
        seconds: state.time,
        frames_dropped: dropped,
        final_state: &state,
        events: &events,
    };
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print_table(&report);
    }
    Ok(ExitCode::SUCCESS)
}

fn print_table(report: &RunReport<'_>) {
    let state = report.final_state;
    println!(
        "seed {}, {:.2} s simulated ({} steps), {} vision frames dropped",
        report.seed, state.time, state.step, report.frames_dropped
    );
    let ball = state.ball;
    println!(
        "ball at ({:+.3}, {:+.3}) m, moving ({:+.3}, {:+.3}) m/s",
        ball.position[0], ball.position[1], ball.velocity[0], ball.velocity[1]
    );
    println!(
        "{:<10} {:>8} {:>8} {:>8} {:>8}",
        "robot", "x m", "y m", "theta", "speed"
    );
    for robot in &state.robots {
        println!(
            "{:<10} {:>+8.3} {:>+8.3} {:>+8.3} {:>8.3}",
            robot.id.to_string(),
            robot.pose.x,
            robot.pose.y,
            robot.pose.theta,
            norm(robot.velocity)
        );
    }
    println!("{} referee events", report.events.len());
    for event in report.events {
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
        println!("{line}");
    }
}
