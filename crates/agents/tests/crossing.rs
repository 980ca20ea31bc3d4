//! Negotiation (Sec. 2 (4)): in 100 seeded crossings, robots that do not negotiate collide
//! in some, and robots that do collide in none and all arrive, at 0% and 20% message loss.

use crate::common;

use common::*;

/// Runs crossing `seed` for up to 30 s; returns (collisions, all arrived).
fn run(seed: u64, negotiation: bool, loss: f64) -> (usize, bool) {
    let (world, agents, goals) = crossing_team(seed, negotiation);
    let transport = if loss > 0.0 {
        lossy(loss, seed ^ 0x5eed)
    } else {
        perfect()
    };
    let mut rt = lockstep(world, agents, transport, 1);
    for _ in 0..1800 {
        rt.step();
        if arrived(rt.world(), &goals) {
            break;
        }
    }
    (rt.world().collisions(), arrived(rt.world(), &goals))
}

#[test]
fn without_negotiation_some_crossings_collide() {
    let colliding = (0..100).filter(|&s| run(s, false, 0.0).0 > 0).count();
    eprintln!("{colliding} of 100 crossings collide without negotiation");
    assert!(colliding >= 10, "{colliding} of 100 collided");
}

#[test]
fn with_negotiation_no_crossing_collides_and_all_robots_arrive() {
    for seed in 0..100 {
        let (collisions, arrived) = run(seed, true, 0.0);
        assert_eq!(collisions, 0, "seed {seed}");
        assert!(arrived, "seed {seed}");
    }
}

#[test]
fn with_negotiation_and_20_percent_loss_no_crossing_collides_and_all_arrive() {
    for seed in 0..100 {
        let (collisions, arrived) = run(seed, true, 0.2);
        assert_eq!(collisions, 0, "seed {seed}");
        assert!(arrived, "seed {seed}");
    }
}
