//! Seeded random streams, one per (run seed, split, trial index, purpose).
//!
//! Each stream is a ChaCha8 generator keyed by those four numbers, so a trial's placements
//! do not depend on how many draws another trial or another purpose made, and two policies
//! evaluated on a split see the same scenarios and the same turn angles.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Which scenarios a trial belongs to; splits never share a scenario.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Split {
    /// Trials whose outcomes train the networks.
    Collection,
    /// Fresh trials every policy is scored on.
    Evaluation,
    /// Trials that tune the protocol's knob.
    Calibration,
}

hymas_sim::text_form!(Split, UnknownSplit, UnknownSplit, [
    Collection => "collection",
    Evaluation => "evaluation",
    Calibration => "calibration",
]);

impl Split {
    fn key(self) -> u64 {
        match self {
            Split::Collection => 1,
            Split::Evaluation => 2,
            Split::Calibration => 3,
        }
    }
}

/// A split's name that is not one.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown split \"{0}\"; expected collection, evaluation or calibration")]
pub struct UnknownSplit(pub String);

/// What a stream is used for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Purpose {
    /// Where the robots and the ball stand.
    Placement,
    /// The defenders' random turns at Step 3.
    Turn,
    /// A policy's own randomness.
    Policy,
    /// The camera's noise (the world's seed).
    Vision,
}

impl Purpose {
    fn key(self) -> u64 {
        match self {
            Purpose::Placement => 1,
            Purpose::Turn => 2,
            Purpose::Policy => 3,
            Purpose::Vision => 4,
        }
    }
}

/// The stream for `purpose` of trial `index` of `split` under run `seed`.
pub fn stream(seed: u64, split: Split, index: u64, purpose: Purpose) -> ChaCha8Rng {
    let mut key = [0u8; 32];
    for (chunk, word) in key
        .chunks_exact_mut(8)
        .zip([seed, split.key(), index, purpose.key()])
    {
        chunk.copy_from_slice(&word.to_le_bytes());
    }
    ChaCha8Rng::from_seed(key)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::RngExt;

    #[test]
    fn streams_differ_by_every_coordinate_and_repeat_for_the_same_one() {
        let draw =
            |seed, split, index, purpose| stream(seed, split, index, purpose).random::<u64>();
        let base = draw(1, Split::Collection, 0, Purpose::Placement);
        assert_eq!(base, draw(1, Split::Collection, 0, Purpose::Placement));
        for other in [
            draw(2, Split::Collection, 0, Purpose::Placement),
            draw(1, Split::Evaluation, 0, Purpose::Placement),
            draw(1, Split::Collection, 1, Purpose::Placement),
            draw(1, Split::Collection, 0, Purpose::Turn),
        ] {
            assert_ne!(base, other);
        }
    }
}
