//! Many trials at once, spread over threads, each on its own seeded streams.

use rayon::prelude::*;

use crate::error::{LabError, Result};
use crate::policies::ShotPolicy;
use crate::protocol::{Purpose, ShootArena, Split, TrialRecord, stream};
use hymas_watch::Watch;

/// Plays trials `0..count` of `split` under `seed` with `policy`, in parallel on the
/// current rayon pool. The records come back in trial order and do not depend on the
/// number of threads: every trial draws only from its own streams.
pub fn run_trials(
    arena: &ShootArena,
    seed: u64,
    split: Split,
    count: u64,
    policy: &dyn ShotPolicy,
    progress: &(dyn Watch + Sync),
) -> Result<Vec<TrialRecord>> {
    let [records] = run_trials_each(arena, (seed, split), count, &[policy], progress)?
        .try_into()
        .expect("one policy, one list of records");
    Ok(records)
}

/// [`run_trials`] of each of `policies` on the same trials, each trial set up once for
/// all of them ([`ShootArena::run_each`]): the records of each policy, in the order of
/// `policies`, each as `run_trials` gives them. Each unit of `progress` is one trial of
/// one policy.
pub fn run_trials_each(
    arena: &ShootArena,
    (seed, split): (u64, Split),
    count: u64,
    policies: &[&dyn ShotPolicy],
    progress: &(dyn Watch + Sync),
) -> Result<Vec<Vec<TrialRecord>>> {
    let by_trial = (0..count)
        .into_par_iter()
        .map(|index| {
            if progress.stopped() {
                return Err(LabError::Interrupted);
            }
            let records = arena.run_each((seed, split, index), policies.len(), |k, view| {
                let mut rng = stream(seed, split, index, Purpose::Policy);
                policies[k].choose(view, &mut rng)
            });
            for _ in policies {
                progress.done(&());
            }
            records
        })
        .collect::<Result<Vec<_>>>()?;
    let mut by_policy: Vec<Vec<TrialRecord>> = policies
        .iter()
        .map(|_| Vec::with_capacity(by_trial.len()))
        .collect();
    for records in by_trial {
        for (policy, record) in by_policy.iter_mut().zip(records) {
            policy.push(record);
        }
    }
    Ok(by_policy)
}

/// Two policies' outcomes on the same trials, one `(first succeeded, second succeeded)`
/// pair a trial, for the paired statistics.
pub(crate) fn outcome_pairs<'a>(
    first: &'a [TrialRecord],
    second: &'a [TrialRecord],
) -> impl Iterator<Item = (bool, bool)> + 'a {
    first
        .iter()
        .zip(second)
        .map(|(a, b)| (a.success, b.success))
}

/// The share of successes in `records`.
pub fn success_count(records: &[TrialRecord]) -> u64 {
    records.iter().filter(|r| r.success).count() as u64
}
