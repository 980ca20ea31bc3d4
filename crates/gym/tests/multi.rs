//! VSSMA-v0: three blue agents against hymas's simple team, through the match layer.

use hymas_gym::VssMulti;

fn actions(t: usize) -> [[f64; 2]; 3] {
    std::array::from_fn(|k| {
        let a = ((k * 3 + t) as f64 * 0.2).sin();
        [0.6 + 0.4 * a, 0.6 - 0.4 * a]
    })
}

fn episode(seed: u64) -> (Vec<u32>, bool, usize) {
    let mut task = VssMulti::new();
    let first = task.reset(seed).unwrap();
    let mut bits: Vec<u32> = first.iter().flatten().map(|v| v.to_bits()).collect();
    for t in 0..1200 {
        let step = task.step(actions(t)).unwrap();
        bits.extend(step.observations.iter().flatten().map(|v| v.to_bits()));
        if step.terminated || step.truncated {
            if step.terminated {
                assert!(step.rewards.iter().all(|r| r.abs() == 10.0));
            }
            return (bits, step.terminated, t + 1);
        }
    }
    unreachable!("an episode ends by 1200 steps");
}

#[test]
fn a_seed_replays_the_episode_and_it_ends_by_a_goal_or_1200_steps() {
    let (bits, _, steps) = episode(4);
    assert!(steps <= 1200);
    assert_eq!(episode(4).0, bits);
    assert_ne!(episode(5).0, bits);
    let ends: Vec<(bool, usize)> = (0..6)
        .map(|seed| {
            let (_, goal, steps) = episode(seed);
            (goal, steps)
        })
        .collect();
    assert!(ends.iter().any(|e| e.0), "no goal in 6 episodes: {ends:?}");
    assert!(
        ends.iter().any(|e| !e.0 && e.1 == 1200),
        "none ran its 1200 steps: {ends:?}"
    );
}

#[test]
fn each_robot_sees_itself_first_and_bad_actions_are_refused() {
    let mut task = VssMulti::new();
    assert!(
        task.step(actions(0))
            .unwrap_err()
            .to_string()
            .contains("call reset")
    );
    let observations = task.reset(1).unwrap();
    // Robot 1 first sees itself, then robot 0, which robot 0 sees first.
    assert_eq!(observations[1][11..18], observations[0][4..11]);
    assert_eq!(observations[0][0..4], observations[2][0..4]);
    let mut bad = actions(0);
    bad[2][0] = f64::NAN;
    let error = task.step(bad).unwrap_err().to_string();
    assert!(error.contains("robot 2's action 0 is NaN"), "{error}");
}
