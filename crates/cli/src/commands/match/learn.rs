//! `hymas match --series N --learn`: a series in which blue learns to shoot while it plays,
//! its matches in order, each starting from the shots of those before; with `--db` each
//! match is stored as it ends and a stopped series resumes from the store. With
//! `--learning-figure` or `--compare-model` the same seeds are also played by frozen arms
//! (the geometric rule; the given offline model), for the paired comparison.

use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use hymas_lab::report::{SeriesLine, learning_series_figure};
use hymas_lab::store::{Store, learning_series_key};
use hymas_team::learning::{Knowledge, learning_physics};
use hymas_team::matches::{
    ArmComparison, BlueKnowledge, IndexRange, LearningSeriesReport, LearningSummary, LearningWatch,
    MatchLine, MatchReport, MatchSetup, SeriesReport, play_learning_series_from,
    play_series_of_blue,
};
use hymas_team::shooting::{GeometricShot, ShotDecision};
use hymas_watch::Watching;

use crate::commands::r#match::args::{
    MatchArgs, check_knowledge, inputs, read_knowledge_text, shot_decision, with_flag,
};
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
    let known = args
        .knowledge
        .as_deref()
        .map(read_knowledge_text)
        .transpose()?;
    if let (Some(path), Some((knowledge, _))) = (&args.knowledge, &known) {
        check_knowledge(path, knowledge, config, setup)?;
    }
    let start = Start::of(args, config, known.as_ref())?;
    let (played, arms) = play_beside_arms(config, setup, shot, n, store, args, start);
    let (reports, resumed) = played?;
    let arms = arms.transpose()?;
    // Ctrl-C after the learner's last match can still cut the arms short.
    let arms_cut = arms
        .as_ref()
        .is_some_and(|arms| arms.iter().any(|(_, r)| r.len() < n as usize));
    let interrupted = reports.len() < n as usize || arms_cut;
    if reports.is_empty() {
        tell!("interrupted before the first match was over: nothing to report");
        return Ok(crate::support::interrupt::exit_code());
    }
    let series = SeriesReport::of(setup, &reports);
    let comparison = match arms {
        Some(arms) if !interrupted => compare_arms(&series, arms, args, setup)?,
        _ => Vec::new(),
    };
    let seeds = format!(
        "seeds {}",
        IndexRange::starting_at(setup.seed, reports.len() as u64)
    );
    if let Some(path) = &args.save_knowledge {
        save_knowledge(
            path,
            config,
            setup,
            known.as_ref().map(|(k, _)| k),
            &reports,
        )?;
    }
    let learning = LearningSummary::after(
        known.as_ref().map_or(0, |(k, _)| k.experience.len()),
        &reports,
    );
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
        if arms_cut && reports.len() == n as usize {
            tell!(
                "interrupted: the learner played all {n} matches ({seeds}){resume}, the frozen arms did not: no comparison"
            );
        } else {
            tell!(
                "interrupted: {} of {n} matches played ({seeds}){resume}",
                reports.len()
            );
        }
        return Ok(crate::support::interrupt::exit_code());
    }
    Ok(std::process::ExitCode::SUCCESS)
}

/// What a learning series starts from beyond its flags: the knowledge read (with its
/// text's SHA-256), and the frozen arms but the geometric rule, each with its name.
struct Start<'a> {
    known: Option<&'a (Knowledge, String)>,
    frozen: Vec<FrozenArm>,
}

/// A frozen arm: its name, and blue as it plays (a hymas yellow plays as against the
/// learner).
type FrozenArm = (String, BlueKnowledge);

impl<'a> Start<'a> {
    /// The start `args` ask for, from `known`: the arms of --compare-model and of the
    /// same team frozen at its starting knowledge.
    fn of(
        args: &MatchArgs,
        config: &Config,
        known: Option<&'a (Knowledge, String)>,
    ) -> anyhow::Result<Self> {
        let mut frozen: Vec<FrozenArm> = Vec::new();
        let team = &config.team;
        if let Some(path) = args.compare_model.as_deref() {
            let model =
                shot_decision(Some(path)).map_err(|e| anyhow::anyhow!("--compare-model: {e}"))?;
            let name = format!("frozen {}", model.name());
            frozen.push((
                name,
                BlueKnowledge {
                    team: team.clone(),
                    shot: model,
                },
            ));
        }
        if let Some((knowledge, _)) = known
            && (knowledge.model.is_some() || !knowledge.attackers.is_empty())
        {
            let blue = knowledge.blue(team).map_err(with_flag)?;
            frozen.push(("frozen knowledge".to_owned(), blue));
        }
        Ok(Self { known, frozen })
    }
}

/// Writes what blue knows after the series' `reports` (and `known` before them) to `path`.
fn save_knowledge(
    path: &Path,
    config: &Config,
    setup: &MatchSetup,
    known: Option<&Knowledge>,
    reports: &[MatchReport],
) -> anyhow::Result<()> {
    let physics = learning_physics(&config.sim, &config.team, setup).map_err(with_flag)?;
    let mut experience = known.map(|k| k.experience.clone()).unwrap_or_default();
    experience.extend(
        reports
            .iter()
            .flat_map(|r| r.blue.shot_records.iter().cloned()),
    );
    let mut attacks = known.map(|k| k.attacks.clone()).unwrap_or_default();
    attacks.extend(
        reports
            .iter()
            .flat_map(|r| r.blue.attack_records.iter().copied()),
    );
    let n = reports.len() as u64;
    let matches = known.map_or(0, |k| k.matches) + n;
    let mut knowledge = Knowledge::learned(
        config.team.learning,
        physics,
        (matches, setup.seed + n),
        experience,
    )
    .map_err(|e| anyhow::anyhow!("--save-knowledge {}: {e}", path.display()))?;
    if config.team.learning.attackers {
        knowledge = knowledge
            .with_attacks((&config.sim, &config.team, setup), attacks)
            .map_err(with_flag)?;
    }
    let text = knowledge
        .to_json()
        .map_err(|e| anyhow::anyhow!("--save-knowledge {}: {e}", path.display()))?;
    output::write("--save-knowledge", path, text.as_bytes())?;
    tell!(
        "knowledge of {matches} matches ({} shots, {} attack records) written to {}",
        knowledge.experience.len(),
        knowledge.attacks.len(),
        path.display()
    );
    Ok(())
}

/// Plays the learner and, when a figure or a model to compare with asks for them, the
/// frozen arms beside it. The arms need
/// nothing from the learner but its seeds: they play on the core its matches (one after
/// another) leave free, and stop when it stops.
fn play_beside_arms(
    config: &Config,
    setup: &MatchSetup,
    shot: &Arc<dyn ShotDecision>,
    n: u32,
    store: Option<&mut Store>,
    args: &MatchArgs,
    start: Start<'_>,
) -> (Played, Option<anyhow::Result<Arms>>) {
    let wants_arms = args.learning_figure.is_some() || args.compare_model.is_some();
    let Start { known, frozen } = start;
    if wants_arms {
        tell!("playing the frozen arms on the same seeds beside the learner");
    }
    let bars = indicatif::MultiProgress::new();
    let learner_stopped = AtomicBool::new(false);
    std::thread::scope(|scope| {
        let arms = wants_arms.then(|| {
            let (bars, stopped) = (&bars, &learner_stopped);
            scope.spawn(move || play_arms(config, (setup, shot), frozen, n, bars, stopped))
        });
        let played = play(config, setup, (shot, known), n, store, args, &bars);
        if !played
            .as_ref()
            .is_ok_and(|(reports, _)| reports.len() == n as usize)
        {
            learner_stopped.store(true, Ordering::Relaxed);
        }
        let arms = arms.map(|arms| arms.join().unwrap_or_else(|e| std::panic::resume_unwind(e)));
        (played, arms)
    })
}

/// The learner's matches and how many came from the store.
type Played = anyhow::Result<(Vec<MatchReport>, usize)>;

/// Each frozen arm's name and matches.
type Arms = Vec<(String, Vec<MatchReport>)>;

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
    if let Some(path) = &args.save_knowledge {
        let mut others = inputs(args);
        others.extend(args.db.as_deref().map(|db| ("--db", db)));
        output::check(
            "--save-knowledge",
            path,
            &output::Kind::Knowledge,
            &others,
            args.force,
        )?;
    }
    Ok(())
}

/// Plays the series with a progress bar, from the matches the store already has, storing
/// each as it ends; returns the matches and how many came from the store.
fn play(
    config: &Config,
    setup: &MatchSetup,
    (shot, known): (&Arc<dyn ShotDecision>, Option<&(Knowledge, String)>),
    n: u32,
    mut store: Option<&mut Store>,
    args: &MatchArgs,
    bars: &indicatif::MultiProgress,
) -> Played {
    // A series from knowledge is another series than one from nothing.
    let start = match known {
        Some((_, digest)) => format!("{}; knowledge sha256 {digest}", shot.name()),
        None => shot.name().to_owned(),
    };
    let key = learning_series_key(config, setup, &start, args.shot_model.as_deref());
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
    let bar = bars.add(bar(u64::from(n), "learning   "));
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
    let known = known.map_or((&[][..], &[][..]), |(k, _)| {
        (&k.experience[..], &k.attacks[..])
    });
    let reports = play_learning_series_from(
        &config.sim,
        &config.team,
        setup,
        shot,
        (u64::from(n), known),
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

/// Plays the frozen arms (the geometric rule; `model`, when given) on the series' `n`
/// seeds, one after the other, each stopped when the learner stops; a hymas yellow shoots
/// with `shot`, as against the learner.
fn play_arms(
    config: &Config,
    (setup, shot): (&MatchSetup, &Arc<dyn ShotDecision>),
    frozen: Vec<FrozenArm>,
    n: u32,
    bars: &indicatif::MultiProgress,
    learner_stopped: &AtomicBool,
) -> anyhow::Result<Arms> {
    let geometric = BlueKnowledge {
        team: config.team.clone(),
        shot: Arc::new(GeometricShot),
    };
    let mut arms = vec![(format!("frozen {}", geometric.shot.name()), geometric)];
    arms.extend(frozen);
    let bar = bars.add(bar(u64::from(n) * arms.len() as u64, "frozen arms"));
    let watch = Watching {
        done: |_: &MatchReport| bar.inc(1),
        stop: || crate::support::interrupt::requested() || learner_stopped.load(Ordering::Relaxed),
    };
    let mut played = Vec::new();
    for (name, arm) in arms {
        let (team, blue) = (&config.team, Some(&arm));
        let reports = play_series_of_blue(&config.sim, team, setup, (shot, blue), n.into(), &watch)
            .map_err(with_flag)?;
        played.push((name, reports));
    }
    bar.finish_and_clear();
    Ok(played)
}

/// Compares the learner with each frozen arm, and draws the figure when asked.
fn compare_arms(
    learner: &SeriesReport,
    arms: Arms,
    args: &MatchArgs,
    setup: &MatchSetup,
) -> anyhow::Result<Vec<ArmComparison>> {
    let figure = args.learning_figure.as_deref();
    let window = args.compare_window.map(|w| w as usize);
    let n = learner.matches;
    let mut comparison = Vec::new();
    let line = |name: &str, series: &SeriesReport| SeriesLine {
        name: name.to_owned(),
        conversions: series
            .blue_shots_by_match
            .iter()
            .map(|t| t.conversion)
            .collect(),
        goal_differences: series
            .by_match
            .iter()
            .map(MatchLine::goal_difference)
            .collect(),
    };
    let mut lines = vec![line("learner", learner)];
    for (name, reports) in arms {
        let arm = SeriesReport::of(setup, &reports);
        comparison.push(ArmComparison::of_window(&name, learner, &arm, window));
        lines.push(line(&name, &arm));
    }
    if let Some(path) = figure {
        let title = format!(
            "Conversion and goal difference per match, {} (blue) vs {} (yellow), seeds {}",
            learner.blue,
            learner.yellow,
            IndexRange::starting_at(setup.seed, n as u64)
        );
        learning_series_figure(path, &title, &lines, ArmComparison::window(n).min(20))?;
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
            let g = e.paired_goal_difference;
            say!(
                "{end} {:>3} matches: goal difference learner {:+.2}, {} {:+.2}, paired difference {:+.2} [{:+.2}, {:+.2}]",
                e.matches,
                e.learner_goal_difference,
                c.arm,
                e.arm_goal_difference,
                g.mean,
                g.low,
                g.high
            );
        }
    }
}
