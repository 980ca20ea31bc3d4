//! Threads that each own a share of a batch's work and are handed a round of it by
//! spinning, not by waking a sleeping thread: on a virtual machine waking an idle core
//! takes tens of microseconds, as long as a step of a few worlds (a rayon pool made
//! 2 environments on 2 threads slower than on 1 here). A hand spins for up to
//! [`SPIN`] after a round before it parks, so that back-to-back rounds never wait for a
//! wake-up; a pause longer than that costs one.
//!
//! Threads do not survive a fork: a round in a process other than the one that started
//! the hands starts them again, so that a forked child (Gymnasium's `AsyncVectorEnv`,
//! stable-baselines3's `SubprocVecEnv`) never waits on its parent's threads.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, PoisonError};
use std::thread::{self, JoinHandle};
use std::time::{Duration, Instant};

use crate::error::{GymError, Result};

/// How long a hand spins for the next round before it parks.
const SPIN: Duration = Duration::from_millis(1);

/// What a hand and the caller share.
struct Shared<R> {
    /// The hand's share of the work, its input and output.
    run: Mutex<R>,
    /// Rounds posted by the caller.
    posted: AtomicU64,
    /// Rounds the hand finished.
    finished: AtomicU64,
    quit: AtomicBool,
}

/// One thread and its share.
struct Hand<R> {
    shared: Arc<Shared<R>>,
    thread: Option<JoinHandle<()>>,
    /// The process that started the thread.
    process: u32,
}

/// Threads each owning one `R`, working on it in rounds with `work`.
pub(crate) struct Crew<R: Send + 'static> {
    hands: Vec<Hand<R>>,
    work: fn(&mut R),
}

impl<R: Send + 'static> Crew<R> {
    /// One thread for each of `runs`.
    pub(crate) fn new(runs: Vec<R>, work: fn(&mut R)) -> Result<Self> {
        let hands = runs
            .into_iter()
            .map(|run| Hand {
                shared: Arc::new(Shared {
                    run: Mutex::new(run),
                    posted: AtomicU64::new(0),
                    finished: AtomicU64::new(0),
                    quit: AtomicBool::new(false),
                }),
                thread: None,
                process: 0,
            })
            .collect();
        let mut crew = Self { hands, work };
        crew.start()?;
        Ok(crew)
    }

    /// A round: `give` sets each hand's input, the hands work while the caller runs `mine`,
    /// then `take` reads each hand's output, in the hands' order.
    pub(crate) fn round(
        &mut self,
        mut give: impl FnMut(usize, &mut R),
        mine: impl FnOnce(),
        mut take: impl FnMut(usize, &mut R),
    ) -> Result<()> {
        self.start()?;
        for (k, hand) in self.hands.iter().enumerate() {
            give(k, &mut lock(&hand.shared.run));
            hand.shared.posted.fetch_add(1, Ordering::Release);
            if let Some(thread) = &hand.thread {
                thread.thread().unpark();
            }
        }
        mine();
        for (k, hand) in self.hands.iter().enumerate() {
            hand.wait()?;
            take(k, &mut lock(&hand.shared.run));
        }
        Ok(())
    }

    /// Starts the threads not running in this process.
    fn start(&mut self) -> Result<()> {
        let me = std::process::id();
        for (k, hand) in self.hands.iter_mut().enumerate() {
            if hand.thread.is_some() && hand.process == me {
                continue;
            }
            // A forked child inherits the counters but not the thread: the new one starts
            // from the rounds already finished. The parent's handle names a thread this
            // process does not have; it is forgotten, not detached.
            std::mem::forget(hand.thread.take());
            let shared = hand.shared.clone();
            let work = self.work;
            let thread = thread::Builder::new()
                .name(format!("hymas-env-{}", k + 1))
                .spawn(move || serve(&shared, work))
                .map_err(|error| GymError::Invalid(format!("cannot start a thread: {error}")))?;
            hand.thread = Some(thread);
            hand.process = me;
        }
        Ok(())
    }
}

impl<R> Hand<R> {
    /// Waits for the hand to finish the round posted last.
    fn wait(&self) -> Result<()> {
        let posted = self.shared.posted.load(Ordering::Relaxed);
        let since = Instant::now();
        while self.shared.finished.load(Ordering::Acquire) != posted {
            if since.elapsed() < SPIN {
                std::hint::spin_loop();
                continue;
            }
            if self.thread.as_ref().is_none_or(JoinHandle::is_finished) {
                return Err(GymError::Invalid(
                    "an environment thread stopped (a panic, a bug in hymas)".into(),
                ));
            }
            thread::yield_now();
        }
        Ok(())
    }
}

impl<R: Send + 'static> Drop for Crew<R> {
    fn drop(&mut self) {
        let me = std::process::id();
        for hand in &mut self.hands {
            hand.shared.quit.store(true, Ordering::Release);
            if let Some(thread) = hand.thread.take() {
                // A thread of another process (before a fork) is not this one's to wake or
                // join.
                if hand.process == me {
                    thread.thread().unpark();
                    let _ = thread.join();
                } else {
                    std::mem::forget(thread);
                }
            }
        }
    }
}

/// A hand's loop: wait for a round, spinning then parked, and work it.
fn serve<R>(shared: &Shared<R>, work: fn(&mut R)) {
    let mut done = shared.finished.load(Ordering::Acquire);
    loop {
        let since = Instant::now();
        let mut spins = 0u32;
        loop {
            if shared.quit.load(Ordering::Acquire) {
                return;
            }
            if shared.posted.load(Ordering::Acquire) != done {
                break;
            }
            spins = spins.wrapping_add(1);
            // Reading the clock costs more than a spin: every 64th.
            if spins % 64 != 0 || since.elapsed() < SPIN {
                std::hint::spin_loop();
            } else {
                thread::park_timeout(Duration::from_millis(100));
            }
        }
        work(&mut lock(&shared.run));
        done += 1;
        shared.finished.store(done, Ordering::Release);
    }
}

/// A share's lock; a share left by a panicking hand is still the hand's data.
fn lock<R>(run: &Mutex<R>) -> std::sync::MutexGuard<'_, R> {
    run.lock().unwrap_or_else(PoisonError::into_inner)
}
