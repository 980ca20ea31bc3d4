//! `hymas serve`: the web viewer on 127.0.0.1.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use anyhow::Context;
use clap::Args;

use crate::support::number_arg::{byte_size, number_in};
use crate::support::say::tell;
use hymas_lab::config::Config;

/// `hymas serve` flags.
#[derive(Debug, Args)]
pub struct ServeArgs {
    /// The port on 127.0.0.1.
    #[arg(long, default_value_t = 8000)]
    port: u16,
    /// The experiment database whose experiments and trials the page lists and re-runs.
    #[arg(long, value_name = "FILE", default_value = "hymas.db")]
    db: PathBuf,
    /// The folder replays may be opened from by path (files under it; symlinks out of it
    /// are refused).
    #[arg(long, value_name = "DIR", default_value = ".")]
    replays: PathBuf,
    /// The largest replay opened or uploaded, in bytes or with a unit (200MiB, 4GiB).
    #[arg(long, value_name = "SIZE", default_value = "4GiB", value_parser = byte_size)]
    max_replay_bytes: u64,
    /// Seconds a replay may take to open (and an upload to send its next bytes).
    #[arg(long, value_name = "SECONDS", default_value_t = 10.0, value_parser = number_in(0.1, 3600.0))]
    replay_time_limit: f64,
    /// Also answer to this host name, as the browser names the server behind an SSH tunnel
    /// or proxy: NAME or NAME:PORT (repeatable). 127.0.0.1, localhost and [::1] on the
    /// server's port are always allowed.
    #[arg(long, value_name = "NAME")]
    allow_host: Vec<String>,
}

/// Serves until interrupted.
pub fn run(args: ServeArgs, config: &Config) -> anyhow::Result<ExitCode> {
    let factory = hymas_viewer::MatchFactory {
        sim: config.sim.clone(),
        team: config.team.clone(),
    };
    let limits = hymas_viewer::ReplayLimits {
        root: args.replays.clone(),
        max_bytes: args.max_replay_bytes,
        time_limit: Duration::from_secs_f64(args.replay_time_limit),
    };
    let mut viewer = hymas_viewer::Viewer::new(config.sim.clone(), Some(args.db.clone()))?
        .with_factory(std::sync::Arc::new(factory))
        .with_replays(limits)
        .context("--replays")?;
    for name in &args.allow_host {
        viewer = viewer.allow_host(name).context("--allow-host")?;
    }
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()
        .context("starting the async runtime")?;
    runtime.block_on(async move {
        let listener = hymas_viewer::bind(args.port)
            .await
            .with_context(|| format!("listening on 127.0.0.1:{}", args.port))?;
        let address = listener.local_addr().context("reading the bound address")?;
        tell!(
            "hymas viewer on http://{address}/ (database {}, replays from {})\n\
             token for scripts (the page has it): X-Hymas-Token: {}",
            args.db.display(),
            viewer.replay_limits().root.display(),
            viewer.token(),
        );
        viewer.serve(listener).await.context("serving the viewer")
    })?;
    Ok(ExitCode::SUCCESS)
}
