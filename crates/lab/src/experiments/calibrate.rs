//! Calibration: with the defenders' region fixed, bisect their top wheel speed until the
//! random policy scores the paper's 59.7%.

use serde::{Deserialize, Serialize};

use crate::error::{LabError, Result};
use crate::policies::RandomPolicy;
use crate::protocol::{ShootArena, ShootConfig, Split, run_trials, success_count};
use hymas_watch::Watch;

/// One step of the search.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CalibrationStep {
    /// The defenders' top wheel speed tried (m/s).
    pub defender_max_wheel_speed: f64,
    /// The random policy's success rate there.
    pub rate: f64,
}

/// The search's settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CalibrationTarget {
    /// The rate to reach (0.597 in the paper).
    pub rate: f64,
    /// Stop once within this of the rate (0.005: half a point).
    pub tolerance: f64,
    /// Trials per step, from the calibration split.
    pub trials: u64,
    /// The run seed.
    pub seed: u64,
    /// The speed range searched (m/s).
    pub speeds: [f64; 2],
    /// The most steps taken.
    pub max_steps: u32,
}

impl Default for CalibrationTarget {
    fn default() -> Self {
        Self {
            rate: 0.597,
            tolerance: 0.005,
            trials: 10_000,
            seed: 1,
            speeds: [0.02, 1.5],
            max_steps: 14,
        }
    }
}

/// What a search found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Calibration {
    /// Every step measured, in order.
    pub steps: Vec<CalibrationStep>,
    /// The step closest to the target rate, once one is measured.
    pub closest: Option<CalibrationStep>,
    /// Whether the watch stopped the search (the step under way is not among `steps`).
    pub interrupted: bool,
}

/// Bisects the defenders' top speed (faster defenders, fewer goals) and reports every step
/// to `on_step` as it is measured, and every trial to `watch`, which may stop the search
/// between trials. Fails when the target lies outside what the region allows at the ends
/// of the speed range.
pub fn calibrate(
    sim: &hymas_sim::SimConfig,
    shoot: &ShootConfig,
    target: &CalibrationTarget,
    watch: &(dyn Watch + Sync),
    on_step: &mut dyn FnMut(&CalibrationStep),
) -> Result<Calibration> {
    let mut search = Calibration {
        steps: Vec::new(),
        closest: None,
        interrupted: false,
    };
    let outcome = bisect(sim, shoot, target, watch, &mut |step| {
        on_step(&step);
        search.steps.push(step);
    });
    match outcome {
        Ok(()) => {}
        Err(LabError::Interrupted) => search.interrupted = true,
        Err(error) => return Err(error),
    }
    search.closest = search.steps.iter().copied().min_by(|a, b| {
        (a.rate - target.rate)
            .abs()
            .total_cmp(&(b.rate - target.rate).abs())
    });
    Ok(search)
}

/// The search itself, telling `measured` of each step.
fn bisect(
    sim: &hymas_sim::SimConfig,
    shoot: &ShootConfig,
    target: &CalibrationTarget,
    watch: &(dyn Watch + Sync),
    measured: &mut dyn FnMut(CalibrationStep),
) -> Result<()> {
    let mut measure = |speed: f64| -> Result<CalibrationStep> {
        let config = ShootConfig {
            defender_max_wheel_speed: speed,
            ..shoot.clone()
        };
        let arena = ShootArena::new(sim, &config)?;
        let records = run_trials(
            &arena,
            target.seed,
            Split::Calibration,
            target.trials,
            &RandomPolicy,
            watch,
        )?;
        let step = CalibrationStep {
            defender_max_wheel_speed: speed,
            rate: success_count(&records) as f64 / target.trials as f64,
        };
        measured(step);
        Ok(step)
    };
    let [mut slow, mut fast] = target.speeds;
    let slowest = measure(slow)?;
    let fastest = measure(fast)?;
    if slowest.rate < target.rate - target.tolerance
        || fastest.rate > target.rate + target.tolerance
    {
        return Err(LabError::Protocol(format!(
            "the defenders' region makes {:.1}% unreachable: the random policy scores {:.1}% with the slowest defenders ({slow} m/s) and {:.1}% with the fastest ({fast} m/s); change the region (shoot.defender_lateral) first",
            target.rate * 100.0,
            slowest.rate * 100.0,
            fastest.rate * 100.0,
        )));
    }
    for _ in 0..target.max_steps {
        let step = measure((slow + fast) / 2.0)?;
        if (step.rate - target.rate).abs() <= target.tolerance {
            break;
        }
        if step.rate > target.rate {
            slow = step.defender_max_wheel_speed;
        } else {
            fast = step.defender_max_wheel_speed;
        }
    }
    Ok(())
}
