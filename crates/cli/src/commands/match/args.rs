//! The flags of `hymas match`, and the setup and shooting decision they make.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::Context;
use clap::Args;
use hymas_team::learning::Knowledge;
use hymas_team::matches::{BlueKnowledge, Failure, Join, MatchSetup, TeamKind, parse_duration};
use hymas_team::shooting::{GeometricShot, ShotDecision};
use hymas_team::{MatchField, TeamError};

use crate::support::choice::{PLAYED_BY_HYMAS, choice_of, text_form};
use crate::support::league_args::LeagueArgs;
use hymas_lab::config::Config;

/// Flags of `hymas match`.
#[derive(Debug, Args)]
pub struct MatchArgs {
    #[command(flatten)]
    league: LeagueArgs,
    /// Length of the match in minutes (two halves).
    #[arg(long, default_value_t = 5.0)]
    minutes: f64,
    /// Seed of the match (the first of a series).
    #[arg(long, default_value_t = 1, value_parser = crate::support::number_arg::seed)]
    seed: u64,
    /// Blue's team.
    #[arg(long, default_value = "hymas", value_parser = choice_of(&PLAYED_BY_HYMAS))]
    blue: TeamKind,
    /// Yellow's team.
    #[arg(long, default_value = "simple", value_parser = choice_of(&PLAYED_BY_HYMAS))]
    yellow: TeamKind,
    /// A breakdown, TEAM:ROBOT@TIME (robots count from 0), e.g. blue:2@30s; repeatable.
    #[arg(long, value_parser = text_form::<Failure>)]
    fail: Vec<Failure>,
    /// A robot joining, TEAM@TIME, e.g. blue@60s; repeatable.
    #[arg(long, value_parser = text_form::<Join>)]
    join: Vec<Join>,
    /// Probability that an agent message is lost.
    #[arg(long, default_value_t = 0.0)]
    loss: f64,
    /// Extra delay of agent messages, e.g. 20ms.
    #[arg(long, default_value = "0ms", value_parser = parse_duration)]
    latency: f64,
    /// Vision noise scale (1: the simulator's default noise).
    #[arg(long, default_value_t = 1.0)]
    noise: f64,
    /// Role assignment without hysteresis (switching bonus 0).
    #[arg(long)]
    no_hysteresis: bool,
    /// The attackers' shooting model (from `hymas shoot train`); the geometric rule without.
    #[arg(long, value_name = "MODEL")]
    pub(crate) shot_model: Option<PathBuf>,
    /// Store each match whole in this database, in one transaction: its report and every
    /// committed shot of both sides (what the decision saw, the angle, the outcome). A match
    /// stored already, with the same seed and settings, is not stored again; with --learn,
    /// the series resumes from the store.
    #[arg(long, value_name = "FILE")]
    pub(crate) db: Option<PathBuf>,
    /// Write the match as a replay (JSON Lines) to FILE.
    #[arg(long, value_name = "FILE")]
    pub(crate) record: Option<PathBuf>,
    /// With --series: draw the goal differences as an SVG histogram into FILE.
    #[arg(long, value_name = "FILE")]
    pub(crate) figure: Option<PathBuf>,
    /// With --series: blue learns to shoot while it plays ([team.learning] in the config),
    /// the matches in order, each from the shots of those before; it starts from
    /// --shot-model's model or the geometric rule.
    #[arg(long)]
    pub(crate) learn: bool,
    /// With --learn: draw each match's conversion with a moving mean, for the learner and
    /// the frozen arms played on the same seeds, into FILE.svg.
    #[arg(long, value_name = "FILE")]
    pub(crate) learning_figure: Option<PathBuf>,
    /// With --learn: also play this model, frozen, on the same seeds, and compare the
    /// learner with it and with the frozen geometric rule.
    #[arg(long, value_name = "MODEL")]
    pub(crate) compare_model: Option<PathBuf>,
    /// With --learn and frozen arms: compare over N matches at each end of the series
    /// (default 50, or half a series shorter than 100; at most half the series).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
    pub(crate) compare_window: Option<u32>,
    /// Blue starts from this knowledge (`--save-knowledge` of an earlier learning series):
    /// with --learn, from its shots, as that series would have gone on; without, frozen,
    /// shooting with the model it learned.
    #[arg(long, value_name = "FILE")]
    pub(crate) knowledge: Option<PathBuf>,
    /// With --learn: write what blue knows at the end of the series (its shots, and the
    /// model the next match would start from) into FILE, for --knowledge.
    #[arg(long, value_name = "FILE")]
    pub(crate) save_knowledge: Option<PathBuf>,
    /// Play N matches with seeds seed..seed+N-1 and report means with 95% intervals.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=10000))]
    pub(crate) series: Option<u32>,
    /// With --series: play only part I of K of it (a fixed run of its matches, the same on
    /// every machine) and write the part to --out, for `hymas merge`.
    #[arg(long, value_name = "I/K", value_parser = crate::commands::parts::part_spec)]
    pub(crate) part: Option<crate::commands::parts::PartSpec>,
    /// With --part: the part file to write.
    #[arg(long, value_name = "FILE")]
    pub(crate) out: Option<PathBuf>,
    /// Print JSON.
    #[arg(long)]
    pub(crate) json: bool,
    /// Write --record or --figure even over an input or a file of another kind.
    #[arg(long)]
    pub(crate) force: bool,
}

/// The flag that sets `field`.
fn flag(field: MatchField) -> &'static str {
    match field {
        MatchField::TeamSize => "--team-size",
        MatchField::Minutes => "--minutes",
        MatchField::Loss => "--loss",
        MatchField::Latency => "--latency",
        MatchField::Noise => "--noise",
        MatchField::Failures => "--fail",
        MatchField::Joins => "--join",
        MatchField::Seed => "--seed",
    }
}

/// A team error, with a setup field named by its flag.
pub(crate) fn with_flag(error: TeamError) -> anyhow::Error {
    match error {
        TeamError::Match { field, message } => anyhow::anyhow!("{}: {message}", flag(field)),
        other => other.into(),
    }
}

/// The files the match reads, which its outputs must not replace.
pub(crate) fn inputs(args: &MatchArgs) -> Vec<(&'static str, &Path)> {
    let models = args.shot_model.iter().map(|path| ("--shot-model", path));
    let compared = args
        .compare_model
        .iter()
        .map(|path| ("--compare-model", path));
    let known = args.knowledge.iter().map(|path| ("--knowledge", path));
    models
        .chain(compared)
        .chain(known)
        .map(|(flag, path)| (flag, path.as_path()))
        .collect()
}

/// The setup and shooting decision from the flags, and blue's own knowledge when it plays
/// frozen with `--knowledge` (a hymas yellow then shoots by the geometric rule and keeps
/// the config's beliefs).
pub(crate) fn setup(
    args: &MatchArgs,
    config: &Config,
) -> anyhow::Result<(MatchSetup, Arc<dyn ShotDecision>, Option<BlueKnowledge>)> {
    let (league, team_size) = args.league.resolve(&config.sim);
    let mut setup = MatchSetup::new(league, team_size, args.seed);
    setup.minutes = args.minutes;
    setup.blue = args.blue;
    setup.yellow = args.yellow;
    setup.failures = args.fail.clone();
    setup.joins = args.join.clone();
    setup.loss = args.loss;
    setup.latency = args.latency;
    setup.noise = args.noise;
    setup.hysteresis = !args.no_hysteresis;
    if let (Some(path), false) = (&args.knowledge, args.learn) {
        if args.shot_model.is_some() {
            anyhow::bail!(
                "--knowledge FILE shoots with its own model when blue does not learn; leave out --shot-model"
            );
        }
        let knowledge = read_knowledge(path)?;
        check_knowledge(path, &knowledge, config, &setup)?;
        // Knowledge of attackers alone leaves blue shooting by its starting rule.
        if knowledge.model.is_none() && knowledge.attackers.is_empty() {
            anyhow::bail!(
                "--knowledge {}: its shots were too few to train a model, so a frozen team has nothing to shoot with; play it with --learn",
                path.display()
            );
        }
        let blue = knowledge
            .blue(&config.team)
            .map_err(|e| anyhow::anyhow!("--knowledge {}: {e}", path.display()))?;
        return Ok((setup, shot_decision(None)?, Some(blue)));
    }
    Ok((setup, shot_decision(args.shot_model.as_deref())?, None))
}

/// The knowledge in `path`, its text's SHA-256 (hex), each refusal naming the flag.
pub(crate) fn read_knowledge_text(path: &Path) -> anyhow::Result<(Knowledge, String)> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("--knowledge: cannot read {}", path.display()))?;
    let knowledge = Knowledge::from_json(&text)
        .map_err(|e| anyhow::anyhow!("--knowledge {}: {e}", path.display()))?;
    let digest = <sha2::Sha256 as sha2::Digest>::digest(text.as_bytes());
    let hex = digest.iter().map(|b| format!("{b:02x}")).collect();
    Ok((knowledge, hex))
}

/// Refuses `knowledge` (read from `path`) learned in matches of other kinematics than
/// those of `setup`.
pub(crate) fn check_knowledge(
    path: &Path,
    knowledge: &Knowledge,
    config: &Config,
    setup: &MatchSetup,
) -> anyhow::Result<()> {
    let physics = hymas_team::learning::learning_physics(&config.sim, &config.team, setup)
        .map_err(with_flag)?;
    knowledge
        .check_physics(&physics)
        .map_err(|e| anyhow::anyhow!("--knowledge {}: {e}", path.display()))
}

/// The knowledge in `path`.
pub(crate) fn read_knowledge(path: &Path) -> anyhow::Result<Knowledge> {
    read_knowledge_text(path).map(|(knowledge, _)| knowledge)
}

/// The attackers' shooting decision: `--shot-model`'s model, or the geometric rule.
pub(crate) fn shot_decision(
    shot_model: Option<&std::path::Path>,
) -> anyhow::Result<Arc<dyn ShotDecision>> {
    Ok(match shot_model {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("--shot-model: cannot read {}", path.display()))?;
            Arc::new(
                hymas_team::shooting::ShotModel::from_json(&text)
                    .map_err(|e| anyhow::anyhow!("--shot-model {}: {e}", path.display()))?,
            )
        }
        None => Arc::new(GeometricShot),
    })
}
