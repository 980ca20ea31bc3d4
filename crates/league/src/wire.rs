//! Datagrams: decoding and encoding the four messages that cross the network, within the
//! size limit and with finite numbers only.

use crate::finite::Finite;
use crate::{fira, referee};

/// The largest datagram accepted or sent, in bytes. rSoccer, the league's Python client,
/// reads vision with `recvfrom(1024)`: a longer datagram is cut there and fails to parse,
/// so nothing longer may go out, and nothing longer is expected in.
pub const MAX_DATAGRAM: usize = 1024;

/// Why a datagram was refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum WireError {
    /// Longer than [`MAX_DATAGRAM`]; checked before anything is parsed.
    #[error("{kind}: {len} bytes, over the {max}-byte limit", max = MAX_DATAGRAM)]
    Oversized {
        /// The message expected.
        kind: &'static str,
        /// The datagram's (or the encoding's) length in bytes.
        len: usize,
    },
    /// The datagram ends inside a field (a length, fixed-width number or varint running
    /// past the end): cut short on the way. Holds nothing of the bytes.
    #[error("{kind}: cut short inside a field")]
    Truncated {
        /// The message expected.
        kind: &'static str,
    },
    /// Not a valid protobuf encoding of the message (a bad wire type or tag, a varint too
    /// long). Holds nothing of the bytes.
    #[error("{kind}: not a valid encoding")]
    Malformed {
        /// The message expected.
        kind: &'static str,
    },
    /// A double is NaN or infinite.
    #[error("{kind}: {path} is not a finite number")]
    NonFinite {
        /// The message expected.
        kind: &'static str,
        /// The field's path, `cmd.robot_commands[2].wheel_left`.
        path: String,
    },
}

/// A message sent as one UDP datagram.
pub trait Datagram: prost::Message + Default + Clone + PartialEq + std::fmt::Debug {
    /// The message's full protobuf name, for errors.
    const KIND: &'static str;

    /// The path of the first NaN or infinite double, if any.
    fn non_finite(&self) -> Option<String>;
}

macro_rules! datagram {
    ($ty:ty, $kind:literal) => {
        impl Datagram for $ty {
            const KIND: &'static str = $kind;

            fn non_finite(&self) -> Option<String> {
                Finite::non_finite(self)
            }
        }
    };
}

datagram!(fira::Packet, "fira_message.sim_to_ref.Packet");
datagram!(fira::Environment, "fira_message.sim_to_ref.Environment");
datagram!(referee::VssRefCommand, "VSSRef.ref_to_team.VSSRef_Command");
datagram!(
    referee::VssRefPlacement,
    "VSSRef.team_to_ref.VSSRef_Placement"
);

/// Decodes one datagram as `M`: refused when longer than [`MAX_DATAGRAM`], not a valid
/// encoding, or holding a NaN or infinite double.
///
/// A datagram cut short is refused as truncated when the cut falls inside a field. When it falls between two fields, what is left is a valid encoding of fewer
/// fields, and prost decodes it: protobuf has no end marker, so this cannot be told from a
/// message that had fewer fields to begin with.
///
/// # Errors
///
/// [`WireError::Oversized`], [`WireError::Truncated`], [`WireError::Malformed`] or
/// [`WireError::NonFinite`].
pub fn decode<M: Datagram>(bytes: &[u8]) -> Result<M, WireError> {
    let kind = M::KIND;
    if bytes.len() > MAX_DATAGRAM {
        return Err(WireError::Oversized {
            kind,
            len: bytes.len(),
        });
    }
    let msg = M::decode(bytes).map_err(|_| {
        if cut_short(bytes) {
            WireError::Truncated { kind }
        } else {
            WireError::Malformed { kind }
        }
    })?;
    match msg.non_finite() {
        Some(path) => Err(WireError::NonFinite { kind, path }),
        None => Ok(msg),
    }
}

/// Whether bytes that failed to decode end inside a top-level field: a key, varint,
/// fixed-width number or length-delimited field running past the end. Nested messages lie
/// within their field's length, so a datagram cut on the way shows at the top level.
fn cut_short(bytes: &[u8]) -> bool {
    /// A varint: `None` when the bytes end inside it, `Some(None)` when it is too long.
    fn varint(buf: &mut &[u8]) -> Option<Option<u64>> {
        let mut value = 0u64;
        for shift in 0..10 {
            let (&byte, rest) = buf.split_first()?;
            *buf = rest;
            value |= u64::from(byte & 0x7f) << (7 * shift);
            if byte & 0x80 == 0 {
                return Some(Some(value));
            }
        }
        Some(None)
    }
    let mut buf = bytes;
    while !buf.is_empty() {
        let Some(key) = varint(&mut buf) else {
            return true;
        };
        let Some(key) = key else { return false };
        let width = match key & 7 {
            0 => match varint(&mut buf) {
                None => return true,
                Some(None) => return false,
                Some(Some(_)) => 0,
            },
            1 => 8,
            2 => match varint(&mut buf) {
                None => return true,
                Some(None) => return false,
                Some(Some(len)) => usize::try_from(len).unwrap_or(usize::MAX),
            },
            5 => 4,
            _ => return false,
        };
        if width > buf.len() {
            return true;
        }
        buf = &buf[width..];
    }
    false
}

/// Encodes `msg` as one datagram, refusing it when a double is NaN or infinite (the other
/// end would refuse it) or when the encoding is longer than [`MAX_DATAGRAM`].
///
/// # Errors
///
/// [`WireError::NonFinite`] or [`WireError::Oversized`].
pub fn encode<M: Datagram>(msg: &M) -> Result<Vec<u8>, WireError> {
    let kind = M::KIND;
    if let Some(path) = msg.non_finite() {
        return Err(WireError::NonFinite { kind, path });
    }
    let len = msg.encoded_len();
    if len > MAX_DATAGRAM {
        return Err(WireError::Oversized { kind, len });
    }
    Ok(msg.encode_to_vec())
}

/// A team's or referee's [`fira::Packet`] (commands, replacements), as FIRASim receives it.
///
/// # Errors
///
/// As [`decode`].
pub fn decode_packet(bytes: &[u8]) -> Result<fira::Packet, WireError> {
    decode(bytes)
}

/// FIRASim's [`fira::Environment`], as a team receives it.
///
/// # Errors
///
/// As [`decode`].
pub fn decode_environment(bytes: &[u8]) -> Result<fira::Environment, WireError> {
    decode(bytes)
}

/// The referee's [`referee::VssRefCommand`], as a team receives it.
///
/// # Errors
///
/// As [`decode`].
pub fn decode_command(bytes: &[u8]) -> Result<referee::VssRefCommand, WireError> {
    decode(bytes)
}

/// A team's [`referee::VssRefPlacement`], as the referee receives it.
///
/// # Errors
///
/// As [`decode`].
pub fn decode_placement(bytes: &[u8]) -> Result<referee::VssRefPlacement, WireError> {
    decode(bytes)
}
