//! rSoccer's VSSGk-v0 on hymas's world: the keeper's start, its rewards and endings, and an
//! attacker that scores on a keeper who does nothing.

use hymas_gym::{GymError, KeeperStep, MAX_STEPS, Team, VssKeeper};

/// Plays an episode from `seed` under `policy` (the observation to the action); its steps.
fn episode(seed: u64, mut policy: impl FnMut(&[f32; 40]) -> [f64; 2]) -> Vec<KeeperStep> {
    let mut task = VssKeeper::new(0).unwrap();
    let mut observation = task.reset(Some(seed)).unwrap();
    let mut steps = Vec::new();
    loop {
        let step = task.step(policy(&observation)).unwrap();
        observation = step.observation;
        let over = step.terminated || step.truncated;
        steps.push(step);
        if over {
            return steps;
        }
    }
}

fn still(_: &[f32; 40]) -> [f64; 2] {
    [0.0, 0.0]
}

/// A keeper that turns to face along its goal line and follows the ball's y within the
/// goal's mouth, from the observation alone (positions over 0.9 m).
fn follow(o: &[f32; 40]) -> [f64; 2] {
    let (ball_y, my_y) = (f64::from(o[1]) * 0.9, f64::from(o[5]) * 0.9);
    let heading = f64::from(o[6]).atan2(f64::from(o[7]));
    // Facing +y or -y, whichever is nearer: the error and which way is forward.
    let (error, forward) = if heading >= 0.0 {
        (heading - std::f64::consts::FRAC_PI_2, 1.0)
    } else {
        (heading + std::f64::consts::FRAC_PI_2, -1.0)
    };
    let speed = (forward * 6.0 * (ball_y.clamp(-0.2, 0.2) - my_y)).clamp(-1.0, 1.0);
    let turn = (2.0 * error).clamp(-1.0, 1.0);
    [speed + turn, speed - turn]
}

fn goals(policy: fn(&[f32; 40]) -> [f64; 2], seeds: std::ops::Range<u64>) -> u32 {
    seeds
        .map(|seed| episode(seed, policy).last().unwrap().shaping.goals_yellow)
        .sum()
}

#[test]
fn a_seed_replays_its_episode_bit_for_bit_and_the_keeper_starts_on_its_line() {
    let bits = |seed| -> Vec<u64> {
        episode(seed, follow)
            .iter()
            .flat_map(|s| {
                s.observation
                    .iter()
                    .map(|v| u64::from(v.to_bits()))
                    .chain([s.reward.to_bits()])
            })
            .collect()
    };
    assert_eq!(bits(4), bits(4));
    assert_ne!(bits(4), bits(5));
    let mut task = VssKeeper::new(0).unwrap();
    for seed in 0..40 {
        task.reset(Some(seed)).unwrap();
        let state = task.state();
        let keeper = state
            .robots
            .iter()
            .find(|r| r.id.team == Team::Blue && r.id.number == 0)
            .unwrap();
        // The physics keeps f32s.
        let start = [keeper.pose.x + 0.70, keeper.pose.y, keeper.pose.theta];
        assert!(start.iter().all(|v| v.abs() < 1e-6), "{start:?}");
        let mut points = vec![state.ball.position];
        points.extend(state.robots.iter().map(|r| [r.pose.x, r.pose.y]));
        for (i, a) in points.iter().enumerate() {
            let on_line = (a[0] + 0.70).abs() < 1e-6 && a[1] == 0.0;
            assert!(on_line || (a[0].abs() <= 0.65 + 1e-9 && a[1].abs() <= 0.55 + 1e-9));
            for b in &points[i + 1..] {
                assert!((a[0] - b[0]).hypot(a[1] - b[1]) >= 0.1);
            }
        }
    }
}

#[test]
fn leaving_the_area_costs_five_and_ends_the_episode() {
    let steps = episode(1, |_| [1.0, 1.0]);
    let last = steps.last().unwrap();
    assert_eq!(last.reward, -5.0);
    assert!(last.terminated && !last.truncated);
    // Out of x = -0.63 at up to 1.2 m/s from -0.70: a few tenths of a second.
    assert!(steps.len() < 20, "{} steps", steps.len());
    let mut task = VssKeeper::new(1).unwrap();
    task.reset(None).unwrap();
    while !task.step([1.0, 1.0]).unwrap().terminated {}
    match task.step([0.0, 0.0]) {
        Err(GymError::EpisodeOver(why)) => assert_eq!(why, "the keeper left its area"),
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        task.step([f64::NAN, 0.0]),
        Err(GymError::EpisodeOver(_))
    ));
    task.reset(None).unwrap();
    assert!(matches!(
        task.step([f64::NAN, 0.0]),
        Err(GymError::NotAnAction { index: 0, .. })
    ));
}

#[test]
fn episodes_end_by_a_goal_a_cleared_ball_or_1200_steps_with_rsoccers_rewards() {
    let endings: Vec<Vec<KeeperStep>> = (0..30).map(|seed| episode(seed, still)).collect();
    let mut seen = [false; 3];
    for steps in &endings {
        let last = steps.last().unwrap();
        let s = last.shaping;
        if s.goals_yellow == 1 {
            assert_eq!((last.reward, s.goal_score), (-2.0, -1));
            seen[0] = true;
        } else if s.ball_leave_area == 2.0 {
            // +2 for the ball leaving the area, plus that step's shaping.
            assert!(
                last.reward >= 2.0 - 0.1 && last.terminated,
                "{}",
                last.reward
            );
            seen[1] = true;
        } else {
            assert!(last.truncated && steps.len() == MAX_STEPS as usize);
            seen[2] = true;
        }
        // The still keeper at x = -0.70 earns 0.1 x 0.1 for its distance to 0.15 m in
        // front of its line on its first step.
        let first = steps[0].shaping.distance_own_goal_bar;
        assert!((first - 0.01).abs() < 1e-6, "{first}");
    }
    assert_eq!(seen, [true; 3], "goal, cleared ball, truncation");
    // A defence pays 1.8: the ball came near the keeper and turned.
    assert!(
        endings
            .iter()
            .any(|e| e.last().unwrap().shaping.defense >= 1.8)
    );
}

#[test]
fn hymas_attacker_scores_on_a_still_keeper_more_than_on_one_that_follows_the_ball() {
    let (on_still, on_follower) = (goals(still, 0..40), goals(follow, 0..40));
    assert!(
        on_still >= 20,
        "{on_still} goals in 40 episodes on a still keeper"
    );
    assert!(on_follower < on_still, "{on_follower} against {on_still}");
}
