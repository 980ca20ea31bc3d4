//! Long work watched: told as each unit of it is done, and asked before each whether to
//! stop (a user's Ctrl-C). One trait for every long job in hymas (a run of shooting trials,
//! a series of matches, a network's training steps), so that a progress bar, a stop flag or
//! a binding's callback is written once and fits them all. [`Watch<D>`] is told of each
//! unit with what it was (`D`: a trial's record, a match's report, the objective after a
//! training step); a closure is a watch that never stops, [`Watching`] pairs one with a
//! stop, and [`Unwatched`] is the watch of work nobody watches.
//!
//! ```
//! use std::cell::Cell;
//! use hymas_watch::{Watch, Watching};
//!
//! /// Sums the units of `work` until its watch says stop.
//! fn sum(work: &[u32], watch: &dyn Watch<u32>) -> u32 {
//!     let mut total = 0;
//!     for unit in work {
//!         if watch.stopped() {
//!             break;
//!         }
//!         total += unit;
//!         watch.done(unit);
//!     }
//!     total
//! }
//!
//! let seen = Cell::new(0);
//! let watch = Watching {
//!     done: |_: &u32| seen.set(seen.get() + 1),
//!     stop: || seen.get() == 2,
//! };
//! assert_eq!(sum(&[1, 2, 3], &watch), 3);
//! assert_eq!(sum(&[1, 2, 3], &|_: &u32| {}), 6);
//! ```
#![deny(missing_docs)]

/// What watches long work: told of each unit done, with what it was, and asked before each
/// unit whether to stop. Work that runs on several threads asks for `Watch<D> + Sync`.
pub trait Watch<D: ?Sized = ()> {
    /// One unit of the work is done.
    fn done(&self, unit: &D);
    /// Whether to stop before the next unit; never, unless said.
    fn stopped(&self) -> bool {
        false
    }
}

/// A closure is told of each unit and never stops the work.
impl<D: ?Sized, F: Fn(&D)> Watch<D> for F {
    fn done(&self, unit: &D) {
        self(unit)
    }
}

/// Told of each unit by `done`, and stops the work when `stop` says so.
#[derive(Debug, Clone, Copy)]
pub struct Watching<F, S> {
    /// Called with each unit done.
    pub done: F,
    /// Whether to start no more units.
    pub stop: S,
}

impl<D: ?Sized, F: Fn(&D), S: Fn() -> bool> Watch<D> for Watching<F, S> {
    fn done(&self, unit: &D) {
        (self.done)(unit)
    }
    fn stopped(&self) -> bool {
        (self.stop)()
    }
}

/// The watch of work nobody watches: told of nothing, never stops it.
#[derive(Debug, Clone, Copy, Default)]
pub struct Unwatched;

impl<D: ?Sized> Watch<D> for Unwatched {
    fn done(&self, _unit: &D) {}
}

// The README's examples run as doctests, so that they cannot go stale.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
