//! `hymas serve`: the web viewer on 127.0.0.1.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;

use crate::config::Config;

/// `hymas serve` flags.
#[derive(Debug, Args)]
pub struct ServeArgs {
    /// The port on 127.0.0.1.
    #[arg(long, default_value_t = 8000)]
    port: u16,
    /// The experiment database whose experiments and trials the page lists and re-runs.
    #[arg(long, value_name = "FILE", default_value = "hymas.db")]
    db: PathBuf,
}

/// Serves until interrupted.
pub fn run(args: ServeArgs, config: &Config) -> anyhow::Result<ExitCode> {
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()
        .context("starting the async runtime")?;
    let factory = hymas_viewer::MatchFactory {
        sim: config.sim.clone(),
        team: config.team.clone(),
    };
    let viewer = hymas_viewer::Viewer::new(config.sim.clone(), Some(args.db.clone()))
        .with_factory(std::sync::Arc::new(factory));
    runtime.block_on(async move {
        let listener = hymas_viewer::bind(args.port)
            .await
            .with_context(|| format!("listening on 127.0.0.1:{}", args.port))?;
        let address = listener.local_addr().context("reading the bound address")?;
        eprintln!(
            "hymas viewer on http://{address}/ (database {})",
            args.db.display()
        );
        viewer.serve(listener).await.context("serving the viewer")
    })?;
    Ok(ExitCode::SUCCESS)
}
