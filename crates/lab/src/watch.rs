//! Long work watched: told of each trial done, and asked before each whether to stop (a
//! user's Ctrl-C). Work that stops returns [`crate::LabError::Interrupted`] and stores
//! nothing of the experiment under way: an experiment is stored whole or not at all.

/// What watches a run of trials.
pub trait Watch: Sync {
    /// One trial is done.
    fn tick(&self);
    /// Whether to stop before the next trial; never, unless said.
    fn stopped(&self) -> bool {
        false
    }
}

/// A closure is told of each trial and never stops the work.
impl<F: Fn() + Sync> Watch for F {
    fn tick(&self) {
        self()
    }
}
