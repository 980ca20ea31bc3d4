//! `hymas launch`: a whole match as separate processes. The world (`hymas sim serve` in
//! real time), for a hymas team its master and one process per robot (per agent when
//! split), for the simple team one `hymas play`; faults injected on schedule (SIGKILL,
//! SIGSTOP, restarts); every process it started stopped at the end, also when it is
//! interrupted. Its report is read from the processes' events files.

mod faults;
mod report;
mod spawn;

pub use faults::{Fault, FaultKind};
pub use report::{
    FaultReport, LaunchReport, Loss, MasterRestart, Percentiles, ProcessUsage, Score,
};
pub use spawn::{Hosts, LaunchOptions, LaunchPorts, launch};
