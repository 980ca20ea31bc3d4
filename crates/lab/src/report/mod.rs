//! What the experiments report: the statistics ([`Rate`] with Wilson intervals, the exact
//! McNemar test and paired differences) and the figures, as SVG.

mod figures;
mod series_figure;
mod stats;

pub use figures::{FIGURE_FILES, goal_difference_figure, learning_figure, write_figures};
pub use series_figure::{SeriesLine, learning_series_figure};
pub use stats::{PairedDifference, Rate, mcnemar_exact, mcnemar_paired, median, paired_difference};
