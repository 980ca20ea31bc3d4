//! Every robot an agent: seeded, each team seeing the field from its own end, goals paid
//! to one team and charged to the other.

use hymas_gym::{AGENTS, VssPlayers, agent_name};

fn actions(t: usize) -> [[f64; 2]; AGENTS] {
    std::array::from_fn(|k| {
        let a = ((k * 5 + t) as f64 * 0.23).sin();
        [a, (a * 1.7).cos()]
    })
}

fn episode(seed: u64, steps: usize) -> Vec<u64> {
    let mut players = VssPlayers::new(0).unwrap();
    let mut bits: Vec<u64> = (players.reset(Some(seed)).unwrap().iter().flatten())
        .map(|v| u64::from(v.to_bits()))
        .collect();
    for t in 0..steps {
        let step = players.step(actions(t)).unwrap();
        bits.extend(
            step.observations
                .iter()
                .flatten()
                .map(|v| u64::from(v.to_bits())),
        );
        bits.extend(step.rewards.iter().map(|r| r.to_bits()));
        if step.terminated || step.truncated {
            break;
        }
    }
    bits
}

#[test]
fn a_seed_replays_every_agents_episode_bit_for_bit() {
    assert_eq!(episode(3, 300), episode(3, 300));
    assert_ne!(episode(3, 300), episode(4, 300));
}

#[test]
fn yellow_sees_the_ball_turned_half_a_turn_and_itself_first() {
    let mut players = VssPlayers::new(0).unwrap();
    let observations = players.reset(Some(9)).unwrap();
    let (blue, yellow) = (&observations[0], &observations[3]);
    for k in 0..4 {
        assert_eq!(yellow[k], -blue[k], "ball value {k}");
    }
    // Yellow 0 sees itself first, where blue 0 sees yellow 0 among the opponents: the same
    // robot, turned.
    assert_eq!(yellow[4], -blue[25]);
    assert_eq!(yellow[5], -blue[26]);
    // And blue 1 sees itself first, blue 0 among its mates.
    assert_eq!(observations[1][11..18], blue[4..11]);
}

#[test]
fn a_goal_pays_one_team_ten_and_charges_the_other_ten() {
    let mut players = VssPlayers::new(0).unwrap();
    let mut goals = 0;
    for seed in 0..40 {
        players.reset(Some(seed)).unwrap();
        for t in 0..1200 {
            let step = players.step(actions(t)).unwrap();
            if step.terminated {
                let (blue, yellow) = step.rewards.split_at(3);
                assert!(blue.iter().all(|r| r.abs() == 10.0));
                assert!(yellow.iter().all(|r| *r == -blue[0]));
                goals += 1;
                break;
            }
            if step.truncated {
                break;
            }
        }
        if goals >= 1 {
            return;
        }
    }
    panic!("no goal in 40 episodes");
}

#[test]
fn a_bad_action_is_refused_naming_its_agent() {
    let mut players = VssPlayers::new(0).unwrap();
    assert!(
        players
            .step(actions(0))
            .unwrap_err()
            .to_string()
            .contains("call reset")
    );
    players.reset(Some(1)).unwrap();
    let mut bad = actions(0);
    bad[4][1] = f64::INFINITY;
    let error = players.step(bad).unwrap_err().to_string();
    assert!(
        error.contains("agent yellow_1's action 1 is inf"),
        "{error}"
    );
    assert_eq!(agent_name(0), "blue_0");
    assert!(players.step(actions(0)).is_ok());
}
