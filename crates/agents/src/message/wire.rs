//! The wire format of every message type: one encode/decode pair per type, so a type's
//! format can change in one place (by overriding the pair); JSON today.

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::error::{Error, Result};

/// A message type as bytes and back.
pub trait Wire: Serialize + DeserializeOwned {
    /// What the type is, in words, for decoding errors.
    const WHAT: &'static str;

    /// The message as bytes.
    fn encode(&self) -> Vec<u8> {
        serde_json::to_vec(self).unwrap_or_default()
    }

    /// A message from bytes made by [`Wire::encode`].
    fn decode(bytes: &[u8]) -> Result<Self> {
        serde_json::from_slice(bytes).map_err(|e| Error::Decode {
            what: Self::WHAT,
            reason: e.to_string(),
        })
    }
}

/// Implements [`Wire`] with the default format for each `type => "name"`; the caller has
/// `Wire` in scope.
macro_rules! named {
    ($($message:ty => $what:literal),* $(,)?) => {
        $(impl Wire for $message {
            const WHAT: &'static str = $what;
        })*
    };
}

pub(super) use named;
