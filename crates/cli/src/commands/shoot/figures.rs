//! The figures' folder of `hymas shoot reproduce`, checked before any work.

use std::path::Path;

use hymas_lab::report::FIGURE_FILES;

use crate::support::output::{self, Kind};

/// Before any work: the figures' folder exists (or is made) and takes files, and every
/// figure already there is an SVG.
pub(super) fn check_figures(folder: &Path, db: &Path, force: bool) -> anyhow::Result<()> {
    std::fs::create_dir_all(folder).map_err(|e| {
        anyhow::anyhow!(
            "--figures {}: cannot make the folder: {e}",
            folder.display()
        )
    })?;
    for name in FIGURE_FILES {
        let path = folder.join(name);
        output::check(
            "--figures",
            &path,
            &Kind::Svg,
            &[("the database (--db)", db)],
            force,
        )?;
    }
    Ok(())
}
