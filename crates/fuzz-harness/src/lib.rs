//! The bodies of hymas's fuzz targets, one function per parser of user input, on stable
//! Rust so they can be tested without a fuzzer.
//!
//! Each function takes arbitrary bytes, feeds them to one parser and must never panic,
//! whatever the bytes. When the parser accepts them, the function checks an invariant of
//! what it returned (written back and read again it is the same value; the validation
//! passed, so using the value does not panic either) and panics if that fails, so the
//! fuzzer reports it. The cargo-fuzz targets in `fuzz/` each call one of these, and
//! `tests/corpus.rs` replays the checked-in corpus (`fuzz/corpus/`) and the inputs of
//! fixed crashes (`fuzz/regressions/`) through them on stable.

#![deny(missing_docs)]

mod lab;
mod league;
mod model;
mod replay;
mod text;

pub use lab::{lab_columns, lab_store};
pub use league::league_datagram;
pub use model::{rbf_csv, rbf_model, roles_problem};
pub use replay::replay_jsonl;
pub use text::{config_toml, rules_toml, viewer_command};

/// A harness function: arbitrary bytes in, a panic only when an invariant fails.
pub type Harness = fn(&[u8]);

/// Every harness function by the name of its fuzz target (and of its folders under
/// `fuzz/corpus/` and `fuzz/regressions/`).
pub const TARGETS: &[(&str, Harness)] = &[
    ("config_toml", config_toml),
    ("roles_problem", roles_problem),
    ("rules_toml", rules_toml),
    ("rbf_csv", rbf_csv),
    ("rbf_model", rbf_model),
    ("replay_jsonl", replay_jsonl),
    ("lab_store", lab_store),
    ("lab_columns", lab_columns),
    ("viewer_command", viewer_command),
    ("league_datagram", league_datagram),
];

// The README's examples run as doctests, so that they cannot go stale.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
