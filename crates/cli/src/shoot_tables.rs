//! The tables of `hymas shoot variants` (each variant of the paper's regression beside
//! random angles, with its paired differences to hymas's choices and to random) and of
//! `hymas shoot learn` (the learning curve, then the learner against offline rbf-success).

use hymas_lab::experiments::{LearnReport, PolicyReport, VariantsReport};
use hymas_lab::report::{PairedDifference, Rate};

use crate::say::say;

/// Prints `report`, rates over the first `first` trials beside those over all of them.
pub fn print_variants(report: &VariantsReport, first: u64) {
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
pub fn print_learning(report: &LearnReport) {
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
            format!("{from}-{}", point.trials),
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
