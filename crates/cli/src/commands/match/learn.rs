//! `hymas match --series N --learn`: a series in which blue learns to shoot while it plays,
//! its matches in order, each starting from the shots of those before; with `--db` each
//! match is stored as it ends and a stopped series resumes from the store. With
//! `--learning-figure` or `--compare-model` the same seeds are also played by frozen arms
//! (the geometric rule; the given offline model), for the paired comparison.

use std::path::Path;
use std::sync::Arc;

use hymas_lab::store::{Store, learning_series_key};
use hymas_team::matches::{
    ArmComparison, IndexRange, LearningSeriesReport, LearningSummary, LearningWatch, MatchReport,
    MatchSetup, SeriesReport, play_learning_series, play_series,
};
use hymas_team::shooting::{GeometricShot, ShotDecision};
use hymas_watch::Watching;

use crate::commands::r#match::args::{MatchArgs, inputs, shot_decision, with_flag};
use crate::commands::r#match::tables::print_series;
use crate::support::output;
use crate::support::say::{say, tell};
use hymas_lab::config::Config;

/// `--series N --learn`.
pub fn run(
    args: &MatchArgs,
    config: &Config,
    setup: &MatchSetup,
    shot: &Arc<dyn ShotDecision>,
    n: u32,
    store: Option<&mut Store>,
) -> anyhow::Result<std::process::ExitCode> {
    check_flags(args, setup)?;
    let compare_with = args
        .compare_model
        .as_deref()
        .map(|path| shot_decision(Some(path)).map_err(|e| anyhow::anyhow!("--compare-model: {e}")))
        .transpose()?;
    let (reports, resumed) = play(config, setup, shot, n, store, args)?;
    let interrupted = reports.len() < n as usize;
    if reports.is_empty() {
        tell!("interrupted before the first match was over: nothing to report");
        return Ok(crate::support::interrupt::exit_code());
    }
    let series = SeriesReport::of(setup, &reports);
    let comparison = if interrupted || (args.learning_figure.is_none() && compare_with.is_none()) {
        Vec::new()
    } else {
        let figure = args.learning_figure.as_deref();
        frozen_arms(config, setup, compare_with, &series, figure)?
    };
    let seeds = format!(
        "seeds {}",
        IndexRange::starting_at(setup.seed, reports.len() as u64)
    );
    let learning = LearningSummary::of(&reports);
    if args.json {
        let report = LearningSeriesReport {
            series: &series,
            learning,
            resumed,
            comparison,
            interrupted,
        };
        say!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print_series(&series, &seeds);
        print_learning(&learning, &comparison);
    }
    if interrupted {
        let resume = if args.db.is_some() {
            ", stored: run the same command to resume"
        } else {
            ""
        };
        tell!(
            "interrupted: {} of {n} matches played ({seeds}){resume}",
            reports.len()
        );
        return Ok(crate::support::interrupt::exit_code());
    }
    Ok(std::process::ExitCode::SUCCESS)
}

/// The flags --learn refuses, and the figure's path checked before the play.
fn check_flags(args: &MatchArgs, setup: &MatchSetup) -> anyhow::Result<()> {
    if args.record.is_some() {
        anyhow::bail!("--record writes one match; leave it out with --series");
    }
    if args.figure.is_some() {
        anyhow::bail!(
            "--figure draws goal differences of a frozen series; with --learn use --learning-figure"
        );
    }
    if setup.blue != hymas_team::matches::TeamKind::Hymas {
        anyhow::bail!(
            "--learn: blue learns, and a {} side does not; use --blue hymas",
            setup.blue
        );
    }
    if let Some(path) = &args.learning_figure {
        output::check_svg("--learning-figure", path, &inputs(args), args.force)?;
    }
    Ok(())
}

/// Plays the series with a progress bar, from the matches the store already has, storing
/// each as it ends; returns the matches and how many came from the store.
fn play(
    config: &Config,
    setup: &MatchSetup,
    shot: &Arc<dyn ShotDecision>,
    n: u32,
    mut store: Option<&mut Store>,
    args: &MatchArgs,
) -> anyhow::Result<(Vec<MatchReport>, usize)> {
    let key = learning_series_key(config, setup, shot.name(), args.shot_model.as_deref());
    let mut before = match store.as_deref() {
        Some(store) => store.series_matches(&key)?,
        None => Vec::new(),
    };
    before.truncate(n as usize);
    let resumed = before.len();
    if resumed > 0 {
        tell!("resuming: {resumed} of {n} matches already in the store");
    }
    crate::support::interrupt::catch("match");
    let bar = bar(u64::from(n), "learning");
    bar.set_position(resumed as u64);
    let mut keep = |k: u64, report: &MatchReport| -> anyhow::Result<()> {
        if let Some(store) = store.as_deref_mut() {
            store.insert_series_match(&key, k, report)?;
        }
        Ok(())
    };
    let progress = Watching {
        done: |_: &MatchReport| bar.inc(1),
        stop: crate::support::interrupt::requested,
    };
    let mut watch = LearningWatch {
        keep: &mut keep,
        watch: &progress,
    };
    let reports = play_learning_series(
        &config.sim,
        &config.team,
        setup,
        shot,
        u64::from(n),
        before,
        &mut watch,
    )
    .map_err(|e| {
        e.downcast::<hymas_team::TeamError>()
            .map_or_else(|e| e, with_flag)
    })?;
    bar.finish_and_clear();
    Ok((reports, resumed))
}

fn bar(n: u64, what: &str) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(n);
    bar.set_style(
        indicatif::ProgressStyle::with_template(&format!(
            "{what} [{{bar:40}}] {{pos}}/{{len}} matches, {{eta}} left"
        ))
        .expect("the template is valid")
        .progress_chars("=> "),
    );
    bar
}

/// Plays the frozen arms on the series' seeds, compares the learner with each, and draws
/// the figure when asked.
fn frozen_arms(
    config: &Config,
    setup: &MatchSetup,
    model: Option<Arc<dyn ShotDecision>>,
    learner: &SeriesReport,
    figure: Option<&Path>,
) -> anyhow::Result<Vec<ArmComparison>> {
    let n = learner.matches;
    let mut arms: Vec<Arc<dyn ShotDecision>> = vec![Arc::new(GeometricShot)];
    arms.extend(model);
    let mut comparison = Vec::new();
    let mut lines = vec![("learner".to_owned(), learner.blue_shots_by_match.clone())];
    for arm in arms {
        let name = format!("frozen {}", arm.name());
        tell!("playing the {name} arm on the same seeds");
        let reports =
            play_series(&config.sim, &config.team, setup, &arm, n as u64).map_err(with_flag)?;
        let tallies = SeriesReport::of(setup, &reports).blue_shots_by_match;
        comparison.push(ArmComparison::of(
            &name,
            &learner.blue_shots_by_match,
            &tallies,
        ));
        lines.push((name, tallies));
    }
    if let Some(path) = figure {
        let title = format!(
            "Conversion per match, {} (blue) vs {} (yellow), seeds {}",
            learner.blue,
            learner.yellow,
            IndexRange::starting_at(setup.seed, n as u64)
        );
        let conversions: Vec<(String, Vec<f64>)> = lines
            .into_iter()
            .map(|(name, t)| (name, t.iter().map(|t| t.conversion).collect()))
            .collect();
        hymas_lab::report::conversion_figure(
            path,
            &title,
            &conversions,
            ArmComparison::window(n).min(20),
        )?;
    }
    Ok(comparison)
}

fn print_learning(learning: &LearningSummary, comparison: &[ArmComparison]) {
    say!(
        "learning: {} models, {} shots of experience, {:.1}% explored, {} cycles waited for a retrain",
        learning.model_versions,
        learning.experience,
        100.0 * learning.exploration_rate,
        learning.waits
    );
    for c in comparison {
        for (end, e) in [("first", &c.first), ("last", &c.last)] {
            let d = e.paired_difference;
            say!(
                "{end} {:>3} matches: learner {:>5.1}%, {} {:>5.1}%, paired difference {:+.1} [{:+.1}, {:+.1}] points",
                e.matches,
                100.0 * e.learner,
                c.arm,
                100.0 * e.arm,
                100.0 * d.mean,
                100.0 * d.low,
                100.0 * d.high
            );
        }
    }
}
