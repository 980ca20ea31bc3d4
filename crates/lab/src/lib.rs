//! Experiments on the hymas team: the shooting protocol of Section 4.3, calibration,
//! evaluation and statistics, and the SQLite store that keeps every trial.
//!
//! Filled by issue 5.
