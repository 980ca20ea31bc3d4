//! A learning series' figure: for the learner and each frozen arm, played on the same
//! seeds in order, each match's conversion and goal difference as faint dots and their
//! moving means as lines, one panel each.

use std::path::Path;

use plotters::prelude::*;

use super::figures::{Area, figure_error, save_svg};
use crate::error::{LabError, Result};

/// One line of the figure: an arm's name and its matches in order.
#[derive(Debug, Clone, PartialEq)]
pub struct SeriesLine {
    /// The learner, or a frozen arm.
    pub name: String,
    /// Each match's conversion (goals from committed shots over those shots).
    pub conversions: Vec<f64>,
    /// Each match's goal difference.
    pub goal_differences: Vec<f64>,
}

/// What one panel draws of each line.
struct Panel {
    y_desc: &'static str,
    percent: bool,
    of: fn(&SeriesLine) -> &[f64],
}

const COLOURS: [RGBColor; 4] = [
    RGBColor(70, 130, 180),
    RGBColor(150, 150, 150),
    RGBColor(200, 90, 70),
    RGBColor(60, 160, 90),
];

/// The moving means of `values` over `window` matches, at the window's middle.
fn moving(values: &[f64], window: usize) -> Vec<(f64, f64)> {
    (window..=values.len())
        .map(|end| {
            let mean = values[end - window..end].iter().sum::<f64>() / window as f64;
            (end as f64 - window as f64 / 2.0, mean)
        })
        .collect()
}

/// Draws `lines` (the same seeds, in order) into `path`: conversion above, goal
/// difference below, each with its moving mean over `window` matches.
///
/// # Errors
///
/// No match to draw, or a file that cannot be written.
pub fn learning_series_figure(
    path: &Path,
    title: &str,
    lines: &[SeriesLine],
    window: usize,
) -> Result<()> {
    let n = lines.iter().map(|l| l.conversions.len()).max().unwrap_or(0);
    if n == 0 {
        return Err(LabError::Protocol("no matches to draw".into()));
    }
    let window = window.max(1);
    let panels = [
        Panel {
            y_desc: "conversion (goals / committed shots)",
            percent: true,
            of: |l| &l.conversions,
        },
        Panel {
            y_desc: "goal difference",
            percent: false,
            of: |l| &l.goal_differences,
        },
    ];
    let draw = |root: Area<'_>| -> std::result::Result<(), Box<dyn std::error::Error>> {
        root.fill(&WHITE)?;
        let root = root.titled(title, ("sans-serif", 18))?;
        for (area, panel) in root.split_evenly((2, 1)).into_iter().zip(&panels) {
            draw_panel(&area, panel, lines, (n, window))?;
        }
        root.present()?;
        Ok(())
    };
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| figure_error(path, &e))?;
    }
    save_svg(path, (900, 820), draw)
}

/// One panel: each line's per-match values as dots, kept inside the range its moving
/// means set (a match's own value can be far out), and the means as lines.
fn draw_panel(
    area: &Area<'_>,
    panel: &Panel,
    lines: &[SeriesLine],
    (n, window): (usize, usize),
) -> std::result::Result<(), Box<dyn std::error::Error>> {
    let means: Vec<f64> = lines
        .iter()
        .flat_map(|l| moving((panel.of)(l), window))
        .map(|(_, mean)| mean)
        .collect();
    let (low, high) = if panel.percent {
        let top = means.iter().copied().fold(0.02f64, f64::max);
        (0.0, (top * 2.5).min(1.0) * 1.1)
    } else {
        let low = means.iter().copied().fold(0.0f64, f64::min);
        let high = means.iter().copied().fold(0.0f64, f64::max);
        (low - 3.0, high + 3.0)
    };
    let mut chart = ChartBuilder::on(area)
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(0.0..n as f64, low..high)?;
    let percent = panel.percent;
    chart
        .configure_mesh()
        .x_desc("match")
        .y_desc(panel.y_desc)
        .x_label_formatter(&|x| format!("{x:.0}"))
        .y_label_formatter(&|y| {
            if percent {
                format!("{:.0}%", 100.0 * y)
            } else if y.abs() < 1e-9 {
                "0".to_owned()
            } else {
                format!("{y:+.1}")
            }
        })
        .draw()?;
    let inside = |v: f64| v.clamp(low + 0.01 * (high - low), high - 0.01 * (high - low));
    for (line, &colour) in lines.iter().zip(COLOURS.iter().cycle()) {
        let values = (panel.of)(line);
        chart.draw_series(values.iter().enumerate().map(|(k, &v)| {
            Circle::new((k as f64 + 0.5, inside(v)), 2, colour.mix(0.35).filled())
        }))?;
        chart
            .draw_series(LineSeries::new(
                moving(values, window),
                colour.stroke_width(3),
            ))?
            .label(format!("{}, mean of {window} matches", line.name))
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], colour.stroke_width(3)));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()?;
    Ok(())
}
