//! The hymas web viewer: an HTTP and WebSocket server with an embedded page that draws live
//! matches, replays and experiment trials.
//!
//! Filled by issue 8.
