//! The league's wire protocol: the protobuf messages of FIRASim (the IEEE Very Small Size
//! league's simulator) and of VSSReferee (its referee), and the decoding and encoding of
//! the UDP datagrams that carry them, within limits.
//!
//! The messages are derived by hand with prost, tag for tag as upstream's `.proto` files
//! (no protoc, no build script): [`fira`] for FIRASim's, [`referee`] for VSSReferee's.
//! [`decode`] and the four `decode_*` functions refuse a datagram over [`MAX_DATAGRAM`]
//! bytes, one that is not a valid encoding, and one holding a NaN or infinite number;
//! [`encode`] refuses to send what the other end would refuse. `tests/golden/` holds
//! datagrams made by the reference implementations (rSoccer's Python modules, protoc).
//!
//! On it: [`Arena`] (the hymas simulator as FIRASim's world, with hymas's referee in
//! VSSReferee's flow), [`serve`] (`hymas sim serve`: the arena on FIRASim's sockets) and
//! [`play`] (`hymas play`: a team as a client of any such simulator). `docs/league.md` has
//! the message tables, units and sources.

#![deny(missing_docs)]

mod arena;
pub mod bench;
mod check;
mod client;
mod finite;
pub mod fira;
mod flow;
pub mod referee;
mod serve;
mod wire;

pub use arena::{
    Applied, Arena, ArenaConfig, ArenaError, Dropped, FIRASIM_WHEEL_RADIUS, MAX_REPLACEMENT_SPEED,
    MAX_TEAM_SIZE, RefereeMode, Replacements,
};
pub use client::{ClientEndpoints, Ended, PlayOptions, PlayReport, play, vision_frame};
pub use flow::{
    Calls, Decision, Flow, FlowTimings, Placements, STUCK_SECONDS, STUCK_SPEED, TimingError,
    quadrant,
};
pub use serve::{
    Endpoints, Mode, Recorder, ServeOptions, ServeReport, Status, listen, sender, serve,
};

pub use wire::{
    Datagram, MAX_DATAGRAM, WireError, decode, decode_command, decode_environment, decode_packet,
    decode_placement, encode,
};

// The README's examples run as doctests, so that they cannot go stale.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
