//! Learning during play, with no domain in it (Sec. 2 (3): agents learn from their own
//! experience and from each other's): a reasoning agent reports what it experienced to the
//! master, and the master shares the model it learned with every reasoning agent. Both
//! carry their content as text the team's own code writes and reads (JSON, say), and the
//! version of the model involved, which counts up from 1 with each model the master shares.

use serde::{Deserialize, Serialize};

/// One experience a reasoning agent reports to the master.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Experience {
    /// The version of the model that made the decision (0: none shared yet).
    pub model_version: u32,
    /// What happened, in the team's own format.
    pub content: String,
}

/// A model the master shares with every reasoning agent.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelUpdate {
    /// Its version, from 1.
    pub version: u32,
    /// The model, in the team's own format.
    pub content: String,
}
