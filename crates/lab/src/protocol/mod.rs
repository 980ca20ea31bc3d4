//! The shooting protocol of Sec. 4.3, Steps 1 to 5: its parameters and random scenarios
//! ([`ShootConfig`], [`Scenario`]), the seeded streams every draw comes from ([`stream`]),
//! one trial on the simulator ([`ShootArena`]), and many trials spread over threads
//! ([`run_trials`]).

mod run;
mod scenario;
mod streams;
mod trial;

pub use run::{run_trials, run_trials_each, success_count};
pub use scenario::{Scenario, ShootConfig};
pub use streams::{Purpose, Split, UnknownSplit, stream};
pub use trial::{DefenderPhase, Reason, SeenAtStep1, ShootArena, TraceFrame, TrialRecord};

pub(crate) use run::outcome_pairs;
