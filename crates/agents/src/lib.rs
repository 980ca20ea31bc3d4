//! The hybrid multi-agent runtime of Section 2 of the paper: master, reasoning and actuator
//! agents, the message bus between them, and lockstep and real-time runtimes. It knows
//! nothing of soccer.
//!
//! Filled by issue 6.
