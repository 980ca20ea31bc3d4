//! One full lockstep cycle of a 10-robot toy team on one thread: the master (heartbeats,
//! reassignment every cycle, rules), 10 reasoning agents (go-to policy, straight-line
//! planner, intentions to every teammate, negotiation) and 10 actuators (controller,
//! reflexes), with the toy world's sensing and step and the full cycle record.
//! `cargo bench -p hymas-agents --bench cycle`

#[path = "../tests/common/mod.rs"]
mod common;

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};

fn cycle(c: &mut Criterion) {
    let (world, agents) = common::grid_team(10, &["keeper", "striker", "support"]);
    let mut rt = common::lockstep(world, agents, common::perfect(), 1);
    // Past the start-up transient: roles assigned, robots under way.
    rt.run(120, |_| {});
    c.bench_function("lockstep_cycle_10_robots", |b| {
        b.iter(|| black_box(rt.step().messages.len()))
    });
}

criterion_group!(benches, cycle);
criterion_main!(benches);
