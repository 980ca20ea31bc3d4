//! What the experiments report: the statistics ([`Rate`] with Wilson intervals, the exact
//! McNemar test and paired differences) and the figures, as SVG.

mod figures;
mod stats;

pub use figures::{
    FIGURE_FILES, conversion_figure, goal_difference_figure, learning_figure, write_figures,
};
pub use stats::{PairedDifference, Rate, mcnemar_exact, mcnemar_paired, median, paired_difference};
