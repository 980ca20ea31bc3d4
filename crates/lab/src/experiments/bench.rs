//! Wall-clock timings of the shooting experiment, for `hymas bench shoot`.

use std::path::Path;
use std::time::Instant;

use crate::error::Result;
use crate::experiments::{ExperimentConfig, ReproduceOptions, reproduce};
use crate::policies::RandomPolicy;
use crate::protocol::{ShootArena, Split, run_trials};
use crate::report::write_figures;
use crate::store::Store;
use hymas_watch::Unwatched;

/// Seconds `trials` collection trials of run seed 1 take with random angles on the
/// current rayon pool; nothing is stored.
pub fn time_collection(arena: &ShootArena, trials: u64) -> Result<f64> {
    let started = Instant::now();
    run_trials(
        arena,
        1,
        Split::Collection,
        trials,
        &RandomPolicy,
        &Unwatched,
    )?;
    Ok(started.elapsed().as_secs_f64())
}

/// Seconds of a whole reproduction with the default options (no oracle) into a new
/// database at `db`, its figures written into `figures`.
pub fn time_reproduction(
    experiment: &ExperimentConfig,
    arena: &ShootArena,
    db: &Path,
    figures: &Path,
) -> Result<f64> {
    let started = Instant::now();
    let mut store = Store::open(db)?;
    let reproduction = reproduce(
        &mut store,
        experiment,
        &ReproduceOptions::default(),
        &Unwatched,
    )?;
    write_figures(arena, &reproduction, figures)?;
    Ok(started.elapsed().as_secs_f64())
}
