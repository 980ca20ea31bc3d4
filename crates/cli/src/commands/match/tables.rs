//! The text forms of `hymas match`'s reports: one match, and a series' means.

use hymas_team::matches::{MatchReport, MeanInterval, SeriesReport};

use crate::support::say::say;

pub(crate) fn print_series(series: &SeriesReport, seeds: &str) {
    let line = |name: &str, m: MeanInterval| {
        say!("{name:<28} {:>7.3}  [{:.3}, {:.3}]", m.mean, m.low, m.high);
    };
    say!(
        "{} matches, {} (blue) vs {} (yellow), {seeds}",
        series.matches,
        series.blue,
        series.yellow,
    );
    say!("{:<28} {:>7}  95% interval", "", "mean");
    line("goal difference (blue)", series.goal_difference);
    line("blue goals", series.blue_goals);
    line("yellow goals", series.yellow_goals);
    line("blue possession", series.blue_possession);
    line("blue shots", series.blue_shots);
    line("yellow shots", series.yellow_shots);
    line(
        "blue role changes / min",
        series.blue_role_changes_per_minute,
    );
    if let Some(latency) = series.blue_reassignment_latency {
        line("blue reassignment (s)", latency);
    }
    if series.blue_breakdowns > 0 {
        say!(
            "blue breakdowns {}, roles refilled {}",
            series.blue_breakdowns,
            series.blue_roles_refilled
        );
    }
    say!(
        "blue wins {}, draws {}, losses {}",
        series.wins,
        series.draws,
        series.losses
    );
}

pub(crate) fn print_match(report: &MatchReport) {
    say!(
        "{} (blue) {} - {} {} (yellow), {:.0} s, seed {}",
        report.blue.team,
        report.blue.goals,
        report.yellow.goals,
        report.yellow.team,
        report.seconds,
        report.seed
    );
    for (name, side) in [("blue", &report.blue), ("yellow", &report.yellow)] {
        say!(
            "{name:<7} possession {:>5.1}%  shots {:>3}  role changes {:>4} ({:.2}/min)",
            100.0 * side.possession,
            side.shots,
            side.role_changes,
            side.role_changes_per_minute
        );
        for latency in &side.reassignment_latencies {
            say!("        a failed robot's role reassigned after {latency:.3} s");
        }
        for (number, role) in &side.joined {
            say!(
                "        robot {number} joined: {}",
                role.map_or("no role", |r| r.name())
            );
        }
    }
    for (time, team) in &report.goals {
        say!("goal  {time:>7.2} s  {team}");
    }
}
