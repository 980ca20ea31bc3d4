//! `hymas roles ...`: role assignment from a JSON problem file (format in `docs/formats.md`).

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::Subcommand;
use hymas_roles::ProblemFile;

/// `hymas roles ...`
#[derive(Debug, Subcommand)]
pub enum RolesCommand {
    /// Assign roles for greatest total benefit and explain each robot's result.
    Solve {
        /// The problem: abilities, tasks, robots, reward and cost (JSON).
        #[arg(long, value_name = "FILE")]
        input: PathBuf,
        /// Print the result as JSON instead of text.
        #[arg(long)]
        json: bool,
    },
}

pub fn run(command: RolesCommand) -> anyhow::Result<ExitCode> {
    let RolesCommand::Solve { input, json } = command;
    let text = std::fs::read_to_string(&input)
        .with_context(|| format!("cannot read problem file {}", input.display()))?;
    let file = ProblemFile::from_json(&text).with_context(|| input.display().to_string())?;
    let report = file.solve()?;
    let text = if json {
        serde_json::to_string_pretty(&report)? + "\n"
    } else {
        report.to_string()
    };
    // A closed pipe (`| head`) is the reader's choice, not an error.
    match std::io::stdout().lock().write_all(text.as_bytes()) {
        Err(error) if error.kind() != std::io::ErrorKind::BrokenPipe => Err(error.into()),
        _ => Ok(ExitCode::SUCCESS),
    }
}
