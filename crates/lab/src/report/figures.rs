//! The experiments' figures, as SVG: Fig. 5 of the paper redrawn from our trials, the
//! policies' success rates with their intervals, rbf-success's predicted probability
//! across the goal mouth for one scenario, a match series' goal differences and the
//! learning curve of `shoot learn`.

use std::path::{Path, PathBuf};

use hymas_sim::{FieldGeometry, Pose, WallShape};
use plotters::coord::cartesian::Cartesian2d;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use crate::error::{LabError, Result};
use crate::experiments::{LearnReport, Reproduction};
use crate::files::write_whole;
use crate::policies::PolicyKind;
use crate::protocol::{ShootArena, Split, TraceFrame, TrialRecord};
use hymas_team::shooting::ShotModel;
use hymas_team::shooting::ShotSituation;

/// The files [`write_figures`] writes in its folder.
pub const FIGURE_FILES: [&str; 3] = [
    "fig5-successful-shots.svg",
    "policies.svg",
    "rbf-success-probability.svg",
];

/// Draws an SVG in memory, then writes it whole ([`write_whole`]): a crash leaves the old
/// figure or the new one.
pub(super) fn save_svg(
    path: &Path,
    size: (u32, u32),
    draw: impl FnOnce(Area<'_>) -> std::result::Result<(), Box<dyn std::error::Error>>,
) -> Result<()> {
    let mut svg = String::new();
    draw(SVGBackend::with_string(&mut svg, size).into_drawing_area())
        .map_err(|e| figure_error(path, &e))?;
    write_whole(path, svg.as_bytes()).map_err(|e| figure_error(path, &e))
}

/// Writes the three figures into `dir` and returns their paths.
pub fn write_figures(
    arena: &ShootArena,
    reproduction: &Reproduction,
    dir: &Path,
) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).map_err(|e| figure_error(dir, &e))?;
    let seed = reproduction.report.seed;
    let successes = &reproduction.trials[&PolicyKind::RbfSuccess];
    let [fig5_name, bars_name, curve_name] = FIGURE_FILES;
    let fig5 = dir.join(fig5_name);
    shots_figure(arena, seed, successes, &fig5)?;
    let bars = dir.join(bars_name);
    policies_figure(reproduction, &bars)?;
    let curve = dir.join(curve_name);
    let model = &reproduction.rbf_success;
    // The scenario, among the first fifty, where the predicted chance varies most across
    // the mouth: the one where the choice of angle matters.
    let spread = |t: &TrialRecord| {
        let Some(view) = t.view() else {
            return f64::NEG_INFINITY;
        };
        let (low, high) = view.mouth;
        let p: Vec<f64> = (0..=20)
            .map(|k| model.success_probability(&view, low + (high - low) * f64::from(k) / 20.0))
            .collect();
        p.iter().copied().fold(f64::NEG_INFINITY, f64::max)
            - p.iter().copied().fold(f64::INFINITY, f64::min)
    };
    let chosen = successes
        .iter()
        .take(50)
        .max_by(|a, b| spread(a).total_cmp(&spread(b)))
        .ok_or_else(|| LabError::Protocol("no evaluation trials to draw".into()))?;
    let view = chosen
        .view()
        .ok_or_else(|| LabError::Protocol("the evaluation trials lack their Step 1 view".into()))?;
    probability_figure(model, chosen, &view, &curve)?;
    Ok(vec![fig5, bars, curve])
}

pub(super) fn figure_error(path: &Path, error: &dyn std::fmt::Display) -> LabError {
    LabError::Protocol(format!("cannot write figure {}: {error}", path.display()))
}

/// Fig. 5: a successful shot with the defenders in different phases (either side of the
/// ball-to-goal line) and one with both on the same side.
fn shots_figure(arena: &ShootArena, seed: u64, trials: &[TrialRecord], path: &Path) -> Result<()> {
    let different = trials
        .iter()
        .find(|t| t.success && t.step1.theta_d1 < 0.0 && t.step1.theta_d2 > 0.0);
    let same = trials
        .iter()
        .find(|t| t.success && t.step1.theta_d1.signum() == t.step1.theta_d2.signum());
    let panels = [
        ("(a) defenders in different phases", different),
        ("(b) defenders in the same phase", same),
    ];
    let mut reruns = Vec::new();
    for (title, trial) in panels {
        let rerun = match trial {
            Some(trial) => Some(arena.run(
                seed,
                Split::Evaluation,
                trial.index,
                |_| trial.theta_s,
                true,
            )?),
            None => None,
        };
        reruns.push((title, rerun));
    }
    save_svg(path, (1200, 560), |root| {
        root.fill(&WHITE)?;
        let halves = root.split_evenly((1, 2));
        for ((title, rerun), area) in reruns.iter().zip(&halves) {
            if let Some(rerun) = rerun {
                draw_shot(arena.field(), rerun, title, area)?;
            }
        }
        root.present()?;
        Ok(())
    })
}

pub(super) type Area<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;

fn draw_shot(
    field: &FieldGeometry,
    trial: &TrialRecord,
    title: &str,
    area: &Area<'_>,
) -> std::result::Result<(), Box<dyn std::error::Error>> {
    let trace = trial.trace.as_deref().unwrap_or_default();
    let start = trace
        .iter()
        .flat_map(|f| [f.attacker.x, f.ball[0], f.defenders[0].x, f.defenders[1].x])
        .fold(-0.2, f64::min);
    let x_range = (start - 0.1)..(field.length / 2.0 + field.goal_depth + 0.05);
    let y_range = -(field.width / 2.0 + 0.05)..(field.width / 2.0 + 0.05);
    let mut chart = ChartBuilder::on(area)
        .caption(
            format!("{title}: theta_s = {:+.1} deg", trial.theta_s.to_degrees()),
            ("sans-serif", 18),
        )
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(40)
        .build_cartesian_2d(x_range, y_range)?;
    chart
        .configure_mesh()
        .x_desc("x (m)")
        .y_desc("y (m)")
        .disable_mesh()
        .draw()?;
    draw_walls(&mut chart, field)?;
    draw_trace(&mut chart, trace)
}

type FieldChart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

fn draw_walls(
    chart: &mut FieldChart<'_, '_>,
    field: &FieldGeometry,
) -> std::result::Result<(), Box<dyn std::error::Error>> {
    for wall in field.walls() {
        match wall {
            WallShape::Box {
                center,
                half_extents,
            } => {
                let corner = |sx: f64, sy: f64| {
                    (
                        center[0] + sx * half_extents[0],
                        center[1] + sy * half_extents[1],
                    )
                };
                chart.draw_series(std::iter::once(Rectangle::new(
                    [corner(-1.0, -1.0), corner(1.0, 1.0)],
                    BLACK.filled(),
                )))?;
            }
            WallShape::Triangle { corners } => {
                chart.draw_series(std::iter::once(Polygon::new(
                    corners.iter().map(|c| (c[0], c[1])).collect::<Vec<_>>(),
                    BLACK.filled(),
                )))?;
            }
        }
    }
    Ok(())
}

/// The robots where they started, the defenders' and the ball's paths, and where they ended.
fn draw_trace(
    chart: &mut FieldChart<'_, '_>,
    trace: &[TraceFrame],
) -> std::result::Result<(), Box<dyn std::error::Error>> {
    let robot = |pose: Pose, colour: RGBColor| {
        let half = 0.0375;
        let (sin, cos) = pose.theta.sin_cos();
        let corners: Vec<(f64, f64)> = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
            .iter()
            .map(|(a, b)| {
                (
                    pose.x + half * (a * cos - b * sin),
                    pose.y + half * (a * sin + b * cos),
                )
            })
            .collect();
        Polygon::new(corners, colour.mix(0.8).filled())
    };
    let yellow = RGBColor(230, 180, 0);
    let blue = RGBColor(30, 90, 220);
    if let (Some(first), Some(last)) = (trace.first(), trace.last()) {
        for (poses, colour) in [
            (vec![first.attacker], blue),
            (first.defenders.to_vec(), yellow),
        ] {
            for pose in poses {
                chart.draw_series(std::iter::once(robot(pose, colour)))?;
            }
        }
        for k in 0..2 {
            chart.draw_series(LineSeries::new(
                trace.iter().map(|f| (f.defenders[k].x, f.defenders[k].y)),
                yellow.stroke_width(2),
            ))?;
            chart.draw_series(std::iter::once(robot(
                last.defenders[k],
                RGBColor(160, 120, 0),
            )))?;
        }
        chart.draw_series(LineSeries::new(
            trace.iter().map(|f| (f.ball[0], f.ball[1])),
            RGBColor(255, 120, 0).stroke_width(2),
        ))?;
        chart.draw_series(std::iter::once(Circle::new(
            (last.ball[0], last.ball[1]),
            4,
            RGBColor(255, 120, 0).filled(),
        )))?;
    }
    Ok(())
}

/// Each policy's success rate over the evaluation trials with its 95% interval, and the
/// paper's reported rates.
fn policies_figure(reproduction: &Reproduction, path: &Path) -> Result<()> {
    let report = &reproduction.report;
    let draw = |root: Area<'_>| -> std::result::Result<(), Box<dyn std::error::Error>> {
        root.fill(&WHITE)?;
        let names = &report.order;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                "Shooting success by policy (95% Wilson intervals)",
                ("sans-serif", 20),
            )
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(0.0..names.len() as f64, 0.0..1.0)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(0)
            .y_desc("success rate")
            .draw()?;
        for (k, name) in names.iter().enumerate() {
            let policy = &report.policies[name];
            let x = k as f64;
            chart.draw_series(std::iter::once(Rectangle::new(
                [(x + 0.2, 0.0), (x + 0.8, policy.rate.rate)],
                RGBColor(70, 130, 180).filled(),
            )))?;
            chart.draw_series(LineSeries::new(
                [
                    (x + 0.5, policy.rate.ci95_low),
                    (x + 0.5, policy.rate.ci95_high),
                ],
                BLACK.stroke_width(2),
            ))?;
            for (line, y) in [
                (name.to_string(), policy.rate.ci95_high + 0.07),
                (
                    format!("{:.1}%", policy.rate.rate * 100.0),
                    policy.rate.ci95_high + 0.035,
                ),
            ] {
                chart.draw_series(std::iter::once(Text::new(
                    line,
                    (x + 0.2, y),
                    ("sans-serif", 14).into_font().color(&BLACK),
                )))?;
            }
            if let Some((successes, trials)) = name.paper_result() {
                chart.draw_series(std::iter::once(Cross::new(
                    (x + 0.5, successes as f64 / trials as f64),
                    8,
                    RED.stroke_width(3),
                )))?;
            }
        }
        chart.draw_series(std::iter::once(Text::new(
            "x: the paper's figure",
            (0.1, 0.96),
            ("sans-serif", 14).into_font().color(&RED),
        )))?;
        root.present()?;
        Ok(())
    };
    save_svg(path, (800, 480), draw)
}

/// rbf-success's predicted probability of scoring across the mouth for `trial`'s scenario.
fn probability_figure(
    model: &ShotModel,
    trial: &TrialRecord,
    view: &ShotSituation,
    path: &Path,
) -> Result<()> {
    let draw = |root: Area<'_>| -> std::result::Result<(), Box<dyn std::error::Error>> {
        root.fill(&WHITE)?;
        let (low, high) = (trial.mouth[0], trial.mouth[1]);
        let to_deg = |a: f64| a.to_degrees();
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!(
                    "rbf-success: P(goal | theta_s), evaluation trial {}",
                    trial.index
                ),
                ("sans-serif", 20),
            )
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(to_deg(low)..to_deg(high), 0.0..1.0)?;
        chart
            .configure_mesh()
            .x_desc("theta_s (degrees from the ball-to-goal-centre line)")
            .y_desc("predicted probability")
            .draw()?;
        let points: Vec<(f64, f64)> = (0..=200)
            .map(|k| {
                let angle = low + (high - low) * f64::from(k) / 200.0;
                let p = model.success_probability(view, angle);
                (to_deg(angle), p)
            })
            .collect();
        chart.draw_series(LineSeries::new(points, BLUE.stroke_width(2)))?;
        chart.draw_series(std::iter::once(Circle::new(
            (
                to_deg(trial.theta_s),
                model.success_probability(view, trial.theta_s),
            ),
            6,
            RED.filled(),
        )))?;
        root.present()?;
        Ok(())
    };
    save_svg(path, (800, 420), draw)
}

/// A series of matches as a histogram of the goal differences (blue - yellow), with the
/// mean and its 95% interval drawn over it.
pub fn goal_difference_figure(
    path: &Path,
    title: &str,
    differences: &[i64],
    mean_interval: (f64, f64, f64),
) -> Result<()> {
    let (Some(&lowest), Some(&highest)) = (differences.iter().min(), differences.iter().max())
    else {
        return Err(LabError::Protocol("no matches to draw".into()));
    };
    let (mean, low, high) = mean_interval;
    let counts = |d: i64| differences.iter().filter(|&&x| x == d).count();
    let tallest = (lowest..=highest).map(counts).max().unwrap_or(1);
    let draw = |root: Area<'_>| -> std::result::Result<(), Box<dyn std::error::Error>> {
        root.fill(&WHITE)?;
        let (x0, x1) = ((lowest.min(-1) as f64) - 0.5, (highest.max(1) as f64) + 0.5);
        let y1 = tallest as f64 * 1.25 + 0.5;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 20))
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(45)
            .build_cartesian_2d(x0..x1, 0.0..y1)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_desc("goal difference (blue - yellow)")
            .y_desc("matches")
            .x_label_formatter(&|x| format!("{x:.0}"))
            .y_label_formatter(&|y| format!("{y:.0}"))
            .draw()?;
        if low.is_finite() && high.is_finite() {
            chart.draw_series(std::iter::once(Rectangle::new(
                [(low, 0.0), (high, y1)],
                RGBColor(255, 215, 0).mix(0.35).filled(),
            )))?;
        }
        for d in lowest..=highest {
            let colour = match d.signum() {
                1 => RGBColor(70, 130, 180),
                0 => RGBColor(160, 160, 160),
                _ => RGBColor(200, 90, 70),
            };
            let x = d as f64;
            chart.draw_series(std::iter::once(Rectangle::new(
                [(x - 0.4, 0.0), (x + 0.4, counts(d) as f64)],
                colour.filled(),
            )))?;
        }
        chart.draw_series(LineSeries::new(
            [(mean, 0.0), (mean, y1)],
            BLACK.stroke_width(2),
        ))?;
        chart.draw_series(LineSeries::new(
            [(0.0, 0.0), (0.0, y1)],
            BLACK.mix(0.4).stroke_width(1),
        ))?;
        chart.draw_series(std::iter::once(Text::new(
            format!("mean {mean:.2}, 95% interval [{low:.2}, {high:.2}] (shaded)"),
            (x0 + 0.2, y1 * 0.95),
            ("sans-serif", 15).into_font().color(&BLACK),
        )))?;
        root.present()?;
        Ok(())
    };
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| figure_error(path, &e))?;
    }
    save_svg(path, (800, 440), draw)
}

/// `shoot learn`'s learning curve: the share of each window's shots that scored and that
/// explored, beside the greedy learner's and offline rbf-success's rates on the evaluation
/// scenarios, each with its 95% interval.
pub fn learning_figure(path: &Path, report: &LearnReport) -> Result<()> {
    let Some(last) = report.curve.last() else {
        return Err(LabError::Protocol("no learning shots to draw".into()));
    };
    let end = last.trials as f64;
    let draw = |root: Area<'_>| -> std::result::Result<(), Box<dyn std::error::Error>> {
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!("Learning while shooting, seed {}", report.seed),
                ("sans-serif", 20),
            )
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(0.0..end * 1.2, 0.0..1.0)?;
        chart
            .configure_mesh()
            .x_desc("learning shots")
            .y_desc("share of shots")
            .x_label_formatter(&|x| format!("{x:.0}"))
            .draw()?;
        let mut from = 0.0;
        let (mut scored, mut explored) = (Vec::new(), Vec::new());
        for point in &report.curve {
            let to = point.trials as f64;
            let middle = (from + to) / 2.0;
            scored.push((middle, point.rate));
            explored.push((middle, point.explored));
            from = to;
        }
        let blue = RGBColor(70, 130, 180);
        let grey = RGBColor(150, 150, 150);
        chart
            .draw_series(LineSeries::new(scored.clone(), blue.stroke_width(2)))?
            .label("scored, per window")
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], blue.stroke_width(2)));
        chart.draw_series(scored.iter().map(|&p| Circle::new(p, 4, blue.filled())))?;
        chart
            .draw_series(LineSeries::new(explored, grey.stroke_width(2)))?
            .label("explored, per window")
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], grey.stroke_width(2)));
        let offsets = [
            (1.07, "learner, greedy", blue),
            (1.14, "offline rbf-success", RED),
        ];
        for ((offset, name, colour), rate) in offsets
            .into_iter()
            .zip([report.final_rate, report.offline_rate])
        {
            let x = end * offset;
            chart.draw_series(LineSeries::new(
                [(x, rate.ci95_low), (x, rate.ci95_high)],
                colour.stroke_width(2),
            ))?;
            chart
                .draw_series(std::iter::once(Circle::new(
                    (x, rate.rate),
                    5,
                    colour.filled(),
                )))?
                .label(format!("{name}: {:.1}% (evaluation)", rate.rate * 100.0))
                .legend(move |(x, y)| Circle::new((x + 10, y), 5, colour.filled()));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::MiddleRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()?;
        root.present()?;
        Ok(())
    };
    save_svg(path, (800, 440), draw)
}
