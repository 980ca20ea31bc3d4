//! `hymas sim serve`: hymas's simulator behind FIRASim's interface, for any VSSS team's
//! client. Parsing and printing only; the server is in `hymas-league`.

use std::io::IsTerminal;
use std::net::{Ipv4Addr, SocketAddr, SocketAddrV4};
use std::process::ExitCode;
use std::time::Duration;

use clap::Args;
use hymas_league::{
    Arena, ArenaConfig, Endpoints, FIRASIM_WHEEL_RADIUS, FlowTimings, MAX_TEAM_SIZE, Mode,
    RefereeMode, Replacements, ServeOptions, serve,
};
use hymas_sim::League;

use crate::support::choice::choice;
use crate::support::number_arg::number_in;
use crate::support::say::{say, tell, tell_partial};
use hymas_lab::config::Config;

/// Flags of `hymas sim serve`.
#[derive(Debug, Args)]
pub struct ServeArgs {
    /// The field: small is FIRASim's default (1.50 x 1.30 m), middle its --5v5.
    #[arg(long, default_value = "small", value_parser = choice::<League>())]
    league: League,
    /// Robots a side, 1 to 7 (a larger frame would not fit in 1024 bytes) [default: 3 on
    /// the small field, 5 on the middle one].
    #[arg(long)]
    team_size: Option<usize>,
    /// How time runs.
    #[arg(long, default_value = "realtime", value_parser = choice::<Mode>())]
    mode: Mode,
    /// Real-time and sync modes: simulated seconds per wall second.
    #[arg(long, default_value_t = 1.0, value_parser = number_in(0.01, 1000.0))]
    speed: f64,
    /// Length of the match in simulated minutes [default: two halves of 5].
    #[arg(long, default_value_t = 10.0, value_parser = number_in(0.001, 1440.0))]
    minutes: f64,
    /// Vision out: a multicast group or a unicast address.
    #[arg(long, default_value = "224.0.0.1:10002", value_name = "ADDR:PORT")]
    vision: SocketAddrV4,
    /// Also send each frame to this address (repeatable).
    #[arg(long, value_name = "ADDR:PORT")]
    vision_unicast: Vec<SocketAddr>,
    /// Where commands and replacements arrive.
    #[arg(long, default_value = "0.0.0.0:20011", value_name = "ADDR:PORT")]
    commands: SocketAddr,
    /// Who runs the set pieces.
    #[arg(long, default_value = "internal", value_parser = choice::<RefereeMode>())]
    referee: RefereeMode,
    /// Whose replacements are taken: the referee's (a team's are refused while hymas's
    /// referee runs, as in the league) or anyone's.
    #[arg(long, default_value = "referee", value_parser = choice::<Replacements>())]
    replacements: Replacements,
    /// Referee commands out (internal referee).
    #[arg(long, default_value = "224.5.23.2:10003", value_name = "ADDR:PORT")]
    referee_addr: SocketAddrV4,
    /// Team placements in (internal referee).
    #[arg(long, default_value = "224.5.23.2:10004", value_name = "ADDR:PORT")]
    placements_addr: SocketAddrV4,
    /// The interface multicast goes out on and is joined on.
    #[arg(long, default_value = "127.0.0.1", value_name = "ADDR")]
    interface: Ipv4Addr,
    /// Lockstep: seconds of silence after which a team is no longer waited for.
    #[arg(long, default_value_t = 1.0, value_parser = number_in(0.01, 3600.0))]
    lockstep_timeout: f64,
    /// Lockstep: the first step waits until this many teams have sent commands (2 makes a
    /// run repeat whichever client starts first).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u8).range(1..=2))]
    wait_for_teams: u8,
    /// Placement window of a kick-off or free ball, simulated s [default: 4, or 0.25 in
    /// lockstep].
    #[arg(long, value_parser = number_in(0.0, 600.0))]
    placement_seconds: Option<f64>,
    /// Placement window after a goal, simulated s [default: 8, or 0.5 in lockstep].
    #[arg(long, value_parser = number_in(0.0, 600.0))]
    goal_placement_seconds: Option<f64>,
    /// From STOP to GAME_ON, simulated s [default: 4, or 0.25 in lockstep].
    #[arg(long, value_parser = number_in(0.0, 600.0))]
    stop_seconds: Option<f64>,
    /// Wheel radius (m) turning the commands' rad/s into rim speed [default: FIRASim's
    /// VSSS robot, 0.02].
    #[arg(long, default_value_t = FIRASIM_WHEEL_RADIUS, value_parser = number_in(0.001, 1.0))]
    wheel_radius: f64,
    /// Seed of the world (camera noise and anything random in the physics).
    #[arg(long, default_value_t = 1, value_parser = crate::support::number_arg::seed)]
    seed: u64,
    /// Record every step as a replay: written to FILE.partial in whole lines, flushed
    /// every second, renamed to FILE at the end (the viewer opens either).
    #[arg(long, value_name = "FILE")]
    record: Option<std::path::PathBuf>,
    /// Write --record even over a file that is not a replay.
    #[arg(long)]
    force: bool,
    /// Print a JSON report at the end.
    #[arg(long)]
    json: bool,
}

/// A replay being written: `FILE.partial`, flushed every second.
struct Recording {
    partial: std::path::PathBuf,
    writer: hymas_sim::ReplayWriter<std::io::BufWriter<std::fs::File>>,
    flushed: std::time::Instant,
}

impl Recording {
    /// Checks `path` and its `.partial` as replay outputs and starts writing.
    fn start(path: &std::path::Path, arena: &Arena, force: bool) -> anyhow::Result<Self> {
        let partial = crate::commands::r#match::partial_path(path);
        for p in [path, partial.as_path()] {
            crate::support::output::check(
                "--record",
                p,
                &crate::support::output::Kind::Replay,
                &[],
                force,
            )?;
        }
        let file = std::fs::File::create(&partial)
            .map_err(|e| anyhow::anyhow!("--record: cannot create {}: {e}", partial.display()))?;
        let header = arena.replay_header(&format!("hymas {}", env!("CARGO_PKG_VERSION")));
        let writer = hymas_sim::ReplayWriter::new(std::io::BufWriter::new(file), &header)
            .map_err(|e| anyhow::anyhow!("--record {}: {e}", partial.display()))?;
        Ok(Self {
            partial,
            writer,
            flushed: std::time::Instant::now(),
        })
    }

    fn frame(&mut self, frame: &hymas_sim::ReplayFrame) -> std::io::Result<()> {
        let named = |e: hymas_sim::ReplayError| {
            std::io::Error::other(format!("--record {}: {e}", self.partial.display()))
        };
        self.writer.frame(frame).map_err(named)?;
        if self.flushed.elapsed() >= crate::commands::r#match::RECORD_FLUSH {
            self.writer.flush().map_err(named)?;
            self.flushed = std::time::Instant::now();
        }
        Ok(())
    }

    /// Writes the rest and renames `FILE.partial` to `path`.
    fn finish(self, path: &std::path::Path) -> anyhow::Result<()> {
        let shown = self.partial.display().to_string();
        let file = self
            .writer
            .finish()
            .map_err(|e| anyhow::anyhow!("--record {shown}: {e}"))?
            .into_inner()
            .map_err(|e| anyhow::anyhow!("--record {shown}: {}", e.error()))?;
        file.sync_all()
            .map_err(|e| anyhow::anyhow!("--record {shown}: {e}"))?;
        std::fs::rename(&self.partial, path).map_err(|e| {
            anyhow::anyhow!("--record: cannot rename {shown} to {}: {e}", path.display())
        })
    }
}

impl ServeArgs {
    fn timings(&self) -> FlowTimings {
        let base = if self.mode == Mode::Lockstep {
            FlowTimings::LOCKSTEP
        } else {
            FlowTimings::VSSREFEREE
        };
        FlowTimings {
            placement: self.placement_seconds.unwrap_or(base.placement),
            after_goal: self.goal_placement_seconds.unwrap_or(base.after_goal),
            stop: self.stop_seconds.unwrap_or(base.stop),
        }
    }
}

/// The arena the flags ask for, checked before any socket opens.
fn arena(args: &ServeArgs, config: &Config, referee: RefereeMode) -> anyhow::Result<Arena> {
    let league = args.league;
    let team_size = args
        .team_size
        .unwrap_or(config.sim.league_spec(league).team_size);
    if !(1..=MAX_TEAM_SIZE).contains(&team_size) {
        anyhow::bail!(
            "--team-size {team_size}: 1 to {MAX_TEAM_SIZE} here (a frame of more robots is \
             over the 1024 bytes FIRASim's clients read)"
        );
    }
    Arena::new(ArenaConfig {
        sim: config.sim.clone(),
        league,
        team_size,
        seed: args.seed,
        wheel_radius: args.wheel_radius,
        duration: args.minutes * 60.0,
        referee,
        timings: args.timings(),
        replacements: args.replacements,
    })
    .map_err(anyhow::Error::from)
}

fn options(args: &ServeArgs, referee: RefereeMode) -> ServeOptions {
    ServeOptions {
        mode: args.mode,
        speed: args.speed,
        lockstep_timeout: Duration::from_secs_f64(args.lockstep_timeout),
        wait_for_teams: usize::from(args.wait_for_teams),
        referee_on_wire: referee == RefereeMode::Internal,
        endpoints: Endpoints {
            vision: args.vision,
            vision_unicast: args.vision_unicast.clone(),
            commands: args.commands,
            referee: args.referee_addr,
            placements: args.placements_addr,
            interface: args.interface,
        },
    }
}

pub fn run(args: &ServeArgs, config: &Config) -> anyhow::Result<ExitCode> {
    let referee = args.referee;
    let arena = arena(args, config, referee)?;
    let options = options(args, referee);
    let team_size = arena.world().state().robots.len() / 2;
    crate::support::interrupt::catch("step");
    if !args.json {
        tell!(
            "serving {team_size} a side, {} mode: vision {}, commands {}",
            args.mode,
            args.vision,
            args.commands
        );
    }
    let mut recording = args
        .record
        .as_deref()
        .map(|path| Recording::start(path, &arena, args.force))
        .transpose()?;
    let mut record_frame = |frame: &hymas_sim::ReplayFrame| match &mut recording {
        Some(r) => r.frame(frame),
        None => Ok(()),
    };
    let record: Option<hymas_league::Recorder<'_>> =
        args.record.is_some().then_some(&mut record_frame as _);
    let shows_status = std::io::stderr().is_terminal();
    let report = serve(arena, &options, crate::support::interrupt::flag(), &mut |status| {
        if shows_status {
            tell_partial!(
                "\r{:.1} s simulated, {} steps, blue {} - {} yellow, {} dropped, {:.1}x real time  ",
                status.sim_seconds,
                status.steps,
                status.goals[0],
                status.goals[1],
                status.dropped,
                status.speed
            );
        }
    }, record)
    .map_err(|e| anyhow::anyhow!("{e}"))?;
    if shows_status {
        tell!("");
    }
    if let (Some(r), Some(path), None) = (recording, &args.record, &report.record_error) {
        r.finish(path)?;
    }
    if args.json {
        say!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        say!(
            "{} steps ({:.1} s simulated in {:.1} s), blue {} - {} yellow, {} datagrams dropped",
            report.steps,
            report.sim_seconds,
            report.wall_seconds,
            report.goals_blue,
            report.goals_yellow,
            report.dropped.total()
        );
    }
    if let Some(error) = &report.record_error {
        anyhow::bail!(
            "{error}: the replay stops there, at the last whole frame; the match was served to \
             its end"
        );
    }
    Ok(if report.interrupted {
        crate::support::interrupt::exit_code()
    } else {
        ExitCode::SUCCESS
    })
}
