//! rSoccer's VSS-v0 on hymas's world: seeded, bounded, and ended as rSoccer ends it.

use hymas_gym::{GymError, MAX_STEPS, OBSERVATIONS, VssTask};

/// An episode's observations and rewards, bit for bit, under a fixed action pattern.
fn episode(seed: u64, steps: usize) -> Vec<u64> {
    let mut task = VssTask::new(0).unwrap();
    let mut bits: Vec<u64> = (task.reset(Some(seed)).unwrap())
        .iter()
        .map(|v| u64::from(v.to_bits()))
        .collect();
    for k in 0..steps {
        let a = (k as f64 * 0.37).sin();
        let step = task.step([a, 1.0 - a]).unwrap();
        bits.extend(step.observation.iter().map(|v| u64::from(v.to_bits())));
        bits.push(step.reward.to_bits());
        if step.terminated || step.truncated {
            break;
        }
    }
    bits
}

#[test]
fn a_seed_replays_its_episode_bit_for_bit_and_another_seed_does_not() {
    assert_eq!(episode(7, 200), episode(7, 200));
    assert_ne!(episode(7, 200), episode(8, 200));
}

#[test]
fn a_reset_without_a_seed_goes_on_with_the_tasks_randomness() {
    let mut task = VssTask::new(3).unwrap();
    let first = task.reset(Some(11)).unwrap();
    let second = task.reset(None).unwrap();
    assert_ne!(first, second);
    let mut again = VssTask::new(5).unwrap();
    assert_eq!(again.reset(Some(11)).unwrap(), first);
    assert_eq!(again.reset(None).unwrap(), second);
}

#[test]
fn observations_are_forty_values_within_the_bounds_and_starts_keep_apart() {
    let mut task = VssTask::new(1).unwrap();
    for seed in 0..50 {
        let observation = task.reset(Some(seed)).unwrap();
        assert_eq!(observation.len(), OBSERVATIONS);
        assert!(
            observation.iter().all(|v| v.abs() <= 1.2),
            "{observation:?}"
        );
        let state = task.state();
        let mut points = vec![state.ball.position];
        points.extend(state.robots.iter().map(|r| [r.pose.x, r.pose.y]));
        for (i, a) in points.iter().enumerate() {
            assert!(a[0].abs() <= 0.65 + 1e-9 && a[1].abs() <= 0.55 + 1e-9);
            for b in &points[i + 1..] {
                assert!((a[0] - b[0]).hypot(a[1] - b[1]) >= 0.1);
            }
        }
    }
}

#[test]
fn an_episode_without_a_goal_is_truncated_at_1200_steps_and_then_refuses_steps() {
    // Standing still, blue 0 never scores; the noisy others rarely do in 30 s, so look for
    // a seed whose episode runs its course.
    let mut task = VssTask::new(0).unwrap();
    let mut seed = 0;
    loop {
        task.reset(Some(seed)).unwrap();
        let mut last = None;
        for _ in 0..MAX_STEPS {
            let step = task.step([0.0, 0.0]).unwrap();
            let over = step.terminated || step.truncated;
            last = Some(step);
            if over {
                break;
            }
        }
        let last = last.unwrap();
        if last.truncated {
            assert!(!last.terminated);
            assert_eq!(task.steps(), MAX_STEPS);
            break;
        }
        assert!(last.terminated && last.reward.abs() == 10.0);
        seed += 1;
        assert!(seed < 20, "no episode of 20 ran its 1200 steps");
    }
    assert!(matches!(
        task.step([0.0, 0.0]),
        Err(GymError::EpisodeOver(_))
    ));
}

#[test]
fn driving_at_the_ball_earns_the_move_reward_and_costs_energy() {
    let mut task = VssTask::new(0).unwrap();
    task.reset(Some(2)).unwrap();
    let mut total = hymas_gym::Shaping::default();
    for _ in 0..40 {
        let step = task.step([1.0, 1.0]).unwrap();
        total = step.shaping;
        if step.terminated {
            break;
        }
    }
    // Full speed for a second: 2e-4 x 2 x 1.198 / 0.026 per step.
    assert!(total.energy < -0.7, "{total:?}");
    assert!(total.moving != 0.0);
}

#[test]
fn a_nan_action_or_a_step_before_reset_is_refused_by_name() {
    let mut task = VssTask::new(0).unwrap();
    let before = task.step([0.0, 0.0]).unwrap_err().to_string();
    assert!(before.contains("call reset"), "{before}");
    task.reset(Some(1)).unwrap();
    let nan = task.step([0.5, f64::NAN]).unwrap_err().to_string();
    assert!(nan.contains("action 1 is NaN"), "{nan}");
    // The refused step changed nothing: the episode goes on.
    assert!(task.step([0.5, 0.5]).is_ok());
}

#[test]
fn a_frame_shows_the_field_the_ball_and_the_robots_where_they_are() {
    let mut task = VssTask::new(0).unwrap();
    task.reset(Some(4)).unwrap();
    let frame = task.render();
    // 1.50 x 1.30 m and 0.12 m round it, at 400 pixels a metre.
    assert_eq!((frame.width, frame.height), (696, 616));
    assert_eq!(frame.rgb.len(), (frame.width * frame.height * 3) as usize);
    let state = task.state();
    let pixel = |[x, y]: [f64; 2]| {
        let column = ((x + 0.75 + 0.12) * 400.0) as usize;
        let row = ((0.65 + 0.12 - y) * 400.0) as usize;
        let at = (row * frame.width as usize + column) * 3;
        [frame.rgb[at], frame.rgb[at + 1], frame.rgb[at + 2]]
    };
    let [r, g, b] = pixel(state.ball.position);
    assert!(r > 200 && g > 80 && g < 160 && b < 60, "ball {r} {g} {b}");
    let blue = state
        .robots
        .iter()
        .find(|r| r.id.team == hymas_gym::Team::Blue)
        .unwrap();
    let [r, _, b] = pixel([blue.pose.x, blue.pose.y]);
    assert!(b > 200 && r < 80, "blue robot {r} {b}");
    let [r, g, b] = pixel([0.3, 0.55]);
    assert!(g > r && g > b, "the carpet {r} {g} {b}");
}
