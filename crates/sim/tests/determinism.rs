//! Reproducibility: a seed fixes every frame bit for bit, and a snapshot resumes a run
//! exactly as if it had never been taken.

use hymas_sim::{League, Lineup, PlayerId, SimConfig, StepOutput, Team, WheelCommand, World};

/// Commands that make robots collide with each other, the walls and the ball.
fn commands(step: u64) -> Vec<(PlayerId, WheelCommand)> {
    let mut out = Vec::new();
    for team in [Team::Blue, Team::Yellow] {
        for number in 0..3u8 {
            let phase = step as f64 * 0.05 + f64::from(number);
            let left = 1.2 * phase.sin();
            let right = 1.2 * (phase * 1.3).cos();
            out.push((PlayerId::new(team, number), WheelCommand::new(left, right)));
        }
    }
    out
}

fn record(world: &mut World, from: u64, steps: u64) -> Vec<u8> {
    let mut bytes = Vec::new();
    for step in from..from + steps {
        let StepOutput {
            state,
            vision,
            events,
        } = world.step(&commands(step)).unwrap();
        for value in [
            serde_json::to_vec(&state).unwrap(),
            serde_json::to_vec(&vision).unwrap(),
            serde_json::to_vec(&events).unwrap(),
        ] {
            bytes.extend(value);
        }
    }
    bytes
}

fn new_world(seed: u64) -> World {
    World::new(
        &SimConfig::default(),
        League::Small,
        &Lineup::uniform(3),
        seed,
    )
    .unwrap()
}

#[test]
fn the_same_seed_and_commands_give_byte_identical_frames() {
    let a = record(&mut new_world(11), 0, 600);
    let b = record(&mut new_world(11), 0, 600);
    assert!(a == b, "two runs with seed 11 differ");
}

#[test]
fn a_different_seed_gives_different_noisy_frames() {
    let mut first = new_world(11);
    let mut second = new_world(12);
    let a = first.step(&[]).unwrap().vision;
    let b = second.step(&[]).unwrap().vision;
    assert_ne!(a, b);
    assert_eq!(
        first.state(),
        second.state(),
        "the physics does not depend on the seed"
    );
}

#[test]
fn snapshot_restore_and_step_equals_never_snapshotting() {
    let mut straight = new_world(5);
    let reference = record(&mut straight, 0, 400);

    let mut interrupted = new_world(5);
    let mut bytes = record(&mut interrupted, 0, 200);
    let snapshot = interrupted.snapshot();
    // Wander off, then come back: the detour must leave no trace.
    record(&mut interrupted, 200, 77);
    interrupted.restore(&snapshot);
    bytes.extend(record(&mut interrupted, 200, 200));
    assert!(
        bytes == reference,
        "resuming from a snapshot changed the run"
    );
}

#[test]
fn results_do_not_depend_on_the_thread_running_them() {
    let here = record(&mut new_world(9), 0, 300);
    let handles: Vec<_> = (0..2)
        .map(|_| std::thread::spawn(|| record(&mut new_world(9), 0, 300)))
        .collect();
    for handle in handles {
        assert!(handle.join().unwrap() == here);
    }
}
