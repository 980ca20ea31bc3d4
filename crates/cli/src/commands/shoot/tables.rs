//! The JSON and tables of `hymas shoot reproduce` (the paper's table), `show` (a stored
//! trial beside its re-run), and the tables of `hymas shoot variants` (each variant of the paper's regression beside
//! random angles, with its paired differences to hymas's choices and to random) and of
//! `hymas shoot learn` (the learning curve, then the learner against offline rbf-success).

use hymas_lab::experiments::{LearnReport, Outcome, PolicyReport, ReproduceReport, VariantsReport};
use hymas_lab::policies::PolicyKind;
use hymas_lab::protocol::TrialRecord;
use hymas_lab::report::{PairedDifference, Rate};
use hymas_team::matches::IndexRange;

use crate::support::say::say;

/// Prints `report`, rates over the first `first` trials beside those over all of them.
pub(super) fn print_variants(report: &VariantsReport, first: u64) {
    let c = report.collection;
    say!(
        "collection (random angles, seed {}): {}/{} = {:.1}%; every variant learns from its {} successes",
        report.seed,
        c.successes,
        c.trials,
        c.rate * 100.0,
        c.successes
    );
    let evaluated = report.random.rate.trials;
    say!(
        "scored on {evaluated} {} scenarios{}",
        report.scenarios.name(),
        if report.scenarios == hymas_lab::protocol::Split::Collection {
            format!(
                " (the first {} are those the networks learned from)",
                c.trials.min(evaluated)
            )
        } else {
            String::new()
        }
    );
    say!();
    say!(
        "| {:<13} | {:<50} | {:<16} | {:<22} | {:<22} | {:<9} | {:<22} |",
        "variant",
        "what changes",
        format!("first {first}"),
        format!("{evaluated} (95% CI)"),
        "vs paper (95% CI)",
        "McNemar p",
        "vs random (95% CI)"
    );
    say!(
        "|{:-<15}|{:-<52}|{:-<18}|{:-<24}|{:-<24}|{:-<11}|{:-<24}|",
        "",
        "",
        "",
        "",
        "",
        "",
        ""
    );
    let (head, all) = rates(&report.random, first);
    say!(
        "| {:<13} | {:<50} | {head:<16} | {all:<22} | {:<22} | {:<9} | {:<22} |",
        "random",
        "uniform over the mouth (the paper's 597/1000)",
        "",
        "",
        ""
    );
    for variant in &report.variants {
        let (head, all) = rates(&variant.policy, first);
        say!(
            "| {:<13} | {:<50} | {head:<16} | {all:<22} | {:<22} | {:<9} | {:<22} |",
            variant.variant,
            variant.variant.description(),
            points(variant.against_paper),
            p_value(variant.mcnemar_p),
            points(variant.over_random)
        );
    }
    say!(
        "Differences in percentage points, trial by trial on the same scenarios; McNemar p \
         against paper. The paper's regression scored 224/300 (74.7%), random angles 597/1000 \
         (59.7%): +15.0."
    );
}

/// Prints the learning curve of `report`, then the learner beside offline rbf-success.
pub(super) fn print_learning(report: &LearnReport) {
    say!(
        "| {:<12} | {:<7} | {:<8} | {:<8} |",
        "shots",
        "model",
        "scored",
        "explored"
    );
    say!("|{:-<14}|{:-<9}|{:-<10}|{:-<10}|", "", "", "", "");
    let mut from = 0;
    for point in &report.curve {
        say!(
            "| {:<12} | {:<7} | {:<8} | {:<8} |",
            IndexRange::counted_from_one(from, point.trials).to_string(),
            if point.model_version == 0 {
                "gap".to_owned()
            } else {
                point.model_version.to_string()
            },
            format!("{:.1}%", point.rate * 100.0),
            format!("{:.1}%", point.explored * 100.0)
        );
        from = point.trials;
    }
    say!(
        "learning: {} shots, {}; {:.1}% explored; {} models (the last: {} centres, log-loss {:.4})",
        report.learning.trials,
        rate(report.learning),
        report.exploration_rate * 100.0,
        report.model_versions,
        report.training.centres,
        report.training.cv_score
    );
    say!("learner, greedy:       {}", rate(report.final_rate));
    say!("offline rbf-success:   {}", rate(report.offline_rate));
    say!(
        "learner - offline: {} points, McNemar p {} on the same {} scenarios",
        points(report.difference),
        p_value(report.mcnemar_p),
        report.final_rate.trials
    );
}

fn rate(r: Rate) -> String {
    format!(
        "{}/{} = {:.1}% (95% CI {:.1}-{:.1}%)",
        r.successes,
        r.trials,
        r.rate * 100.0,
        r.ci95_low * 100.0,
        r.ci95_high * 100.0
    )
}

fn rates(policy: &PolicyReport, first: u64) -> (String, String) {
    let r = policy.rate;
    (
        format!(
            "{}/{first} ({:.1}%)",
            policy.successes_300,
            policy.rate_300 * 100.0
        ),
        format!(
            "{:.1}% ({:.1}-{:.1}%)",
            r.rate * 100.0,
            r.ci95_low * 100.0,
            r.ci95_high * 100.0
        ),
    )
}

/// Small p-values in scientific notation, the others as decimals.
fn p_value(p: f64) -> String {
    if p < 1e-3 {
        format!("{p:.1e}")
    } else {
        format!("{p:.3}")
    }
}

/// A difference in percentage points with its interval.
fn points(d: PairedDifference) -> String {
    format!(
        "{:+.1} ({:+.1} to {:+.1})",
        d.difference * 100.0,
        d.ci95_low * 100.0,
        d.ci95_high * 100.0
    )
}

pub(super) fn print_table(report: &ReproduceReport, oracle: bool, first: u64) {
    let paper = |policy: PolicyKind| match policy.paper_result() {
        Some((successes, trials)) => format!(
            "{successes}/{trials} ({:.1}%)",
            successes as f64 / trials as f64 * 100.0
        ),
        None => "-".to_owned(),
    };
    let c = report.collection;
    say!(
        "collection (random angles, seed {}): {}/{} = {:.1}% (95% CI {:.1}-{:.1}%); paper 597/1000 (59.7%)",
        report.seed,
        c.successes,
        c.trials,
        c.rate * 100.0,
        c.ci95_low * 100.0,
        c.ci95_high * 100.0
    );
    let evaluated = (report.policies.get(&PolicyKind::Random)).map_or(0, |p| p.rate.trials);
    say!();
    say!(
        "| {:<11} | {:<16} | {:<16} | {:<26} | {:<12} |",
        "policy",
        "paper",
        format!("hymas, first {first}"),
        format!("hymas, {evaluated} (95% CI)"),
        "McNemar p"
    );
    say!(
        "|{:-<13}|{:-<18}|{:-<18}|{:-<28}|{:-<14}|",
        "",
        "",
        "",
        "",
        ""
    );
    for name in &report.order {
        let p = &report.policies[name];
        let head = format!("{}/{first} ({:.1}%)", p.successes_300, p.rate_300 * 100.0);
        let all = format!(
            "{:.1}% ({:.1}-{:.1}%)",
            p.rate.rate * 100.0,
            p.rate.ci95_low * 100.0,
            p.rate.ci95_high * 100.0
        );
        let mcnemar = report
            .mcnemar_p
            .get(name)
            .map_or("-".to_owned(), |p| format!("{p:.2e}"));
        say!(
            "| {name:<11} | {:<16} | {head:<16} | {all:<26} | {mcnemar:<12} |",
            paper(*name)
        );
    }
    if !oracle {
        say!("(oracle: run with --oracle)");
    }
    say!("McNemar p: rbf-success against that policy on the same {evaluated} scenarios.");
}

pub(super) fn print_rate(what: &str, outcome: &Outcome) {
    let rate = outcome.rate();
    say!(
        "{what}: {}/{} goals, {:.1}% (95% CI {:.1}-{:.1}%), stored as experiment {}",
        rate.successes,
        rate.trials,
        rate.rate * 100.0,
        rate.ci95_low * 100.0,
        rate.ci95_high * 100.0,
        outcome.id
    );
}

pub(super) fn print_trial(stored: &TrialRecord, rerun: &TrialRecord) {
    say!(
        "trial {} ({}): theta_s = {:+.4} rad ({:+.2} deg)",
        stored.index,
        stored.split.name(),
        stored.theta_s,
        stored.theta_s.to_degrees()
    );
    let f = stored.step1;
    say!(
        "  step 1 (seen): d1 = {:.3} m, theta_d1 = {:+.4} rad, d2 = {:.3} m, theta_d2 = {:+.4} rad",
        f.d1,
        f.theta_d1,
        f.d2,
        f.theta_d2
    );
    match stored.step3 {
        Some(f) => say!(
            "  step 3 (true): d1 = {:.3} m, theta_d1 = {:+.4} rad, d2 = {:.3} m, theta_d2 = {:+.4} rad; turns A = {:+.1}, {:+.1} deg",
            f.d1,
            f.theta_d1,
            f.d2,
            f.theta_d2,
            stored.turns[0].to_degrees(),
            stored.turns[1].to_degrees()
        ),
        None => say!("  step 3: the ball never came within the trigger distance"),
    }
    say!(
        "  stored: {} after {:.3} s; re-run: {} after {:.3} s",
        stored.reason.name(),
        stored.duration,
        rerun.reason.name(),
        rerun.duration
    );
    for event in rerun.events.iter().flatten() {
        say!(
            "  event: {}",
            serde_json::to_string(event).unwrap_or_default()
        );
    }
    say!(
        "  {:>6} {:>15} {:>22} {:>22}",
        "t s",
        "ball",
        "defender 1",
        "defender 2"
    );
    for frame in rerun.trace.iter().flatten().step_by(6) {
        say!(
            "  {:>6.3} ({:+.3}, {:+.3}) ({:+.3}, {:+.3}) {:<9} ({:+.3}, {:+.3}) {:<9}",
            frame.time,
            frame.ball[0],
            frame.ball[1],
            frame.defenders[0].x,
            frame.defenders[0].y,
            format!("{:?}", frame.phases[0]).to_lowercase(),
            frame.defenders[1].x,
            frame.defenders[1].y,
            format!("{:?}", frame.phases[1]).to_lowercase()
        );
    }
}
