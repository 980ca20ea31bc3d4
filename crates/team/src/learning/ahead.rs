//! Grid searches run ahead of the match that needs them. A learner's first model of a match
//! needs a grid search on the first shots of its experience, seeded by the match, and a
//! series' matches are played one after another: the next match's search can read the shots
//! known now and run beside this match's play, rather than hold the next match's kick-off.

use std::sync::{Arc, Mutex, PoisonError};
use std::thread::JoinHandle;

use crate::learning::{ShotOutcome, ShotRecord};
use crate::shooting::{ShotModel, ShotModelError, ShotPhysics, ShotSample, SuccessSettings};

/// The searches a series has started for matches still to come, shared by its learners:
/// each learner takes the one made for it, if any, and starts the next match's. A learner
/// uses a search only when it was made with its seed, for the size it needs, from the same
/// first shots, so that a match plays the same with it as without.
#[derive(Clone, Default)]
pub struct SearchesAhead(Arc<Mutex<Option<Ahead>>>);

/// A search under way: for which seed and size, from which shots.
struct Ahead {
    seed: u64,
    size: usize,
    /// The shot records whose usable shots are the `size` the search reads.
    records: Vec<ShotRecord>,
    job: JoinHandle<Result<SuccessSettings, ShotModelError>>,
}

impl SearchesAhead {
    /// Starts, on a thread of its own, the search with `seed` of `samples`, the first
    /// `size` usable shots, which are those of `records`, in place of any search not taken
    /// yet (a search that is never taken is left to finish on its own).
    pub(crate) fn start(
        &self,
        physics: &ShotPhysics,
        (seed, size): (u64, usize),
        records: &[ShotRecord],
        samples: Vec<ShotSample>,
    ) {
        let records = records.to_vec();
        let physics = physics.clone();
        let job = std::thread::spawn(move || {
            ShotModel::search_success(&samples, &physics, seed).map(|(_, _, settings)| settings)
        });
        *self.lock() = Some(Ahead {
            seed,
            size,
            records,
            job,
        });
    }

    /// The settings of the search started for `seed` and `size` from the first shots of
    /// `experience`, waiting for it to end; `None` when there is no such search, or it
    /// failed (a learner then searches itself and meets the same failure).
    pub(crate) fn take(
        &self,
        seed: u64,
        size: usize,
        experience: &[ShotRecord],
    ) -> Option<SuccessSettings> {
        let mut slot = self.lock();
        let ahead = slot.as_ref()?;
        let same_shots = experience.starts_with(&ahead.records);
        if (ahead.seed, ahead.size) != (seed, size) || !same_shots {
            return None;
        }
        let ahead = slot.take()?;
        drop(slot);
        ahead.job.join().ok()?.ok()
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Option<Ahead>> {
        self.0.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

impl std::fmt::Debug for SearchesAhead {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let ahead = self.lock();
        let under_way = ahead.as_ref().map(|a| (a.seed, a.size));
        f.debug_struct("SearchesAhead")
            .field("under_way", &under_way)
            .finish()
    }
}

/// The same searches, shared.
impl PartialEq for SearchesAhead {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }
}

/// The records of `experience` up to and including its `size`-th usable shot; `None` when
/// it has fewer.
pub(crate) fn usable_prefix(experience: &[ShotRecord], size: usize) -> Option<&[ShotRecord]> {
    if size == 0 {
        return Some(&[]);
    }
    let mut usable = 0;
    for (k, record) in experience.iter().enumerate() {
        usable += usize::from(record.outcome != ShotOutcome::PlayedOn);
        if usable == size {
            return Some(&experience[..=k]);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learning::learner::tests::{physics, record};
    use crate::learning::training_samples;

    #[test]
    fn a_search_ahead_is_taken_once_and_only_for_its_seed_size_and_first_shots() {
        let experience: Vec<ShotRecord> = (0..60).map(record).collect();
        let ahead = SearchesAhead::default();
        let first = usable_prefix(&experience, 40).unwrap();
        ahead.start(&physics(), (7, 40), first, training_samples(first));
        assert_eq!(ahead.take(8, 40, &experience), None, "another seed");
        assert_eq!(ahead.take(7, 45, &experience), None, "another size");
        let mut other = experience.clone();
        other[3].theta_s += 0.01;
        assert_eq!(ahead.take(7, 40, &other), None, "other first shots");
        // A longer experience with the same first shots: the settings the learner's own
        // search would choose.
        let longer: Vec<ShotRecord> = (0..70).map(record).collect();
        let settings = ahead.take(7, 40, &longer).expect("the search");
        let samples = training_samples(&experience);
        let (_, _, own) = ShotModel::search_success(&samples[..40], &physics(), 7).unwrap();
        assert_eq!(settings, own);
        assert_eq!(ahead.take(7, 40, &longer), None, "taken once");
    }

    #[test]
    fn the_usable_prefix_ends_at_the_last_shot_it_counts() {
        let mut experience: Vec<ShotRecord> = (0..5).map(record).collect();
        experience[1].outcome = ShotOutcome::PlayedOn;
        assert_eq!(usable_prefix(&experience, 2).map(<[_]>::len), Some(3));
        assert_eq!(usable_prefix(&experience, 4).map(<[_]>::len), Some(5));
        assert_eq!(usable_prefix(&experience, 5), None);
        assert_eq!(usable_prefix(&experience, 0).map(<[_]>::len), Some(0));
    }
}
