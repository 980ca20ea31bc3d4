//! A whole match with blue the agent's: one cycle a step, goals as rewards, the match's own
//! end.

use hymas_gym::{Control, MatchTask, TeamKind};
use hymas_sim::League;

fn play(seed: u64, minutes: f64) -> (Vec<u32>, f64, (u32, u32), usize) {
    let mut task = MatchTask::new(League::Small, TeamKind::Simple, minutes, Control::Team).unwrap();
    let first = task.reset(seed).unwrap();
    assert_eq!(first.len(), task.observation_size());
    let mut bits: Vec<u32> = first.iter().map(|v| v.to_bits()).collect();
    let (mut total, mut steps) = (0.0, 0);
    loop {
        // Everyone drives ahead, a little to the left.
        let step = task.step(&vec![[0.9, 1.0]; task.team_size()]).unwrap();
        bits.extend(step.observation.iter().map(|v| v.to_bits()));
        total += step.reward;
        steps += 1;
        if step.terminated {
            return (bits, total, step.score, steps);
        }
    }
}

#[test]
fn a_match_is_one_cycle_a_step_its_goals_the_rewards_and_a_seed_replays_it() {
    let (bits, total, (blue, yellow), steps) = play(2, 1.0);
    assert_eq!(steps, 60 * 60);
    assert_eq!(total, f64::from(blue) - f64::from(yellow));
    assert!(blue + yellow > 0, "no goal in a minute");
    assert_eq!(play(2, 1.0).0, bits);
    assert_ne!(play(3, 1.0).0, bits);
}

#[test]
fn bad_actions_an_external_opponent_and_a_step_after_the_end_are_refused() {
    assert!(MatchTask::new(League::Small, TeamKind::External, 1.0, Control::Team).is_err());
    assert!(MatchTask::new(League::Small, TeamKind::Hymas, f64::NAN, Control::Team).is_err());
    let mut task = MatchTask::new(League::Small, TeamKind::Hymas, 0.05, Control::Team).unwrap();
    assert!(
        task.step(&[[0.0; 2]; 3])
            .unwrap_err()
            .to_string()
            .contains("call reset")
    );
    task.reset(1).unwrap();
    let error = task.step(&[[0.0; 2]; 2]).unwrap_err().to_string();
    assert!(
        error.contains("2 actions for the 3 robots the agent drives"),
        "{error}"
    );
    let error = task
        .step(&[[0.0, 0.0], [f64::NAN, 0.0], [0.0, 0.0]])
        .unwrap_err()
        .to_string();
    assert!(error.contains("robot 1's action 0 is NaN"), "{error}");
    while !task.step(&[[0.0; 2]; 3]).unwrap().terminated {}
    assert!(task.step(&[[0.0; 2]; 3]).is_err());
}

#[test]
fn one_robot_the_agents_and_hymas_the_rest() {
    let mut task = MatchTask::new(League::Small, TeamKind::Simple, 0.2, Control::Robot).unwrap();
    assert_eq!(task.controlled(), 1);
    let first = task.reset(7).unwrap();
    let mut last = first.clone();
    for _ in 0..300 {
        last = task.step(&[[1.0, 1.0]]).unwrap().observation;
    }
    // Robot 0 drove; its teammates moved too, played by hymas.
    assert_ne!(first[5..12], last[5..12]);
    assert_ne!(first[12..19], last[12..19]);
    assert!(task.step(&[[0.0; 2]; 3]).is_err());
}
