//! The agent abstraction: a state machine driven by messages and ticks, unaware of the
//! runtime that drives it.

use crate::context::Context;
use crate::id::AgentId;
use crate::message::Envelope;
use crate::trace::KindRecord;
use crate::transport::Presence;

/// An agent of the architecture. A runtime calls, once per control cycle, [`Agent::on_message`]
/// for every message delivered that cycle (in (sent cycle, sender, sequence) order) and then
/// [`Agent::on_tick`]. Agents never read a clock or a random source: time, percepts and the
/// outbox come through the [`Context`], so the same agent runs under any runtime.
pub trait Agent: Send {
    /// The agent's address.
    fn id(&self) -> AgentId;

    /// One delivered message.
    fn on_message(&mut self, envelope: &Envelope, ctx: &mut Context<'_>);

    /// An agent appeared or vanished (a network transport's liveliness), before the
    /// cycle's messages. Agents in one process never see one.
    fn on_presence(&mut self, presence: &Presence, ctx: &mut Context<'_>) {
        let _ = (presence, ctx);
    }

    /// The cycle's own work, after the messages.
    fn on_tick(&mut self, ctx: &mut Context<'_>);

    /// The agent's part of the cycle record (role, stage, targets...), of its own kind. The
    /// runtime adds `id`, `alive` and the decisions of the cycle.
    fn record(&self) -> KindRecord;
}
