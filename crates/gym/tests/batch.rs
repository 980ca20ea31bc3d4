//! A batch of tasks steps each as it would step alone, whatever the number of threads, and
//! resets an ended episode at the next step.

use hymas_gym::{OBSERVATIONS, VssBatch, VssTask};

/// The action task `k` takes at step `t`.
fn action(k: usize, t: usize) -> [f64; 2] {
    let a = ((k * 7 + t) as f64 * 0.31).sin();
    [a, 1.0 - a.abs()]
}

/// Each step's observations, rewards and flags of `n` tasks seeded 40.., as a batch on
/// `threads` threads.
fn batched(n: usize, threads: usize, steps: usize) -> Vec<(Vec<u32>, Vec<u64>, Vec<bool>)> {
    let mut batch = VssBatch::new(n, threads).unwrap();
    let seeds: Vec<u64> = (40..40 + n as u64).collect();
    let first = batch.reset(Some(&seeds)).unwrap();
    let mut out = vec![(first.iter().map(|v| v.to_bits()).collect(), vec![], vec![])];
    for t in 0..steps {
        let actions: Vec<f64> = (0..n).flat_map(|k| action(k, t)).collect();
        let step = batch.step(&actions).unwrap();
        let flags = step
            .terminated
            .iter()
            .zip(&step.truncated)
            .map(|(a, b)| *a || *b);
        out.push((
            step.observations.iter().map(|v| v.to_bits()).collect(),
            step.rewards.iter().map(|r| r.to_bits()).collect(),
            flags.collect(),
        ));
    }
    out
}

#[test]
fn a_batch_gives_the_same_bits_on_one_thread_and_on_two_or_more() {
    let one = batched(5, 1, 300);
    assert_eq!(one, batched(5, 2, 300));
    // Uneven runs (2, 2, 1), and more threads than tasks.
    assert_eq!(one, batched(5, 3, 300));
    assert_eq!(one, batched(5, 8, 300));
}

#[test]
fn each_task_of_a_batch_plays_as_it_would_alone_and_is_reset_the_step_after_it_ends() {
    let (n, steps) = (3, 1500);
    let batch = batched(n, 2, steps);
    let mut ends = 0;
    for k in 0..n {
        let mut task = VssTask::new(0).unwrap();
        let first = task.reset(Some(40 + k as u64)).unwrap();
        let row = |t: usize| &batch[t].0[k * OBSERVATIONS..(k + 1) * OBSERVATIONS];
        assert_eq!(row(0), first.map(f32::to_bits));
        let mut ended = false;
        for t in 0..steps {
            let (observation, reward, done) = if ended {
                // NEXT_STEP: the step after the end resets, with no reward.
                (task.reset(None).unwrap(), 0.0, false)
            } else {
                let step = task.step(action(k, t)).unwrap();
                (
                    step.observation,
                    step.reward,
                    step.terminated || step.truncated,
                )
            };
            assert_eq!(
                row(t + 1),
                observation.map(f32::to_bits),
                "task {k}, step {t}"
            );
            assert_eq!(batch[t + 1].1[k], reward.to_bits(), "task {k}, step {t}");
            assert_eq!(batch[t + 1].2[k], done);
            ends += usize::from(done);
            ended = done;
        }
    }
    // 1500 steps run past 1200: every task's first episode ended by then.
    assert!(ends >= n, "{ends} episodes ended");
}

#[test]
fn a_bad_action_is_refused_by_environment_before_any_task_moves() {
    let mut batch = VssBatch::new(2, 2).unwrap();
    let before = batch.step(&[0.0; 4]).unwrap_err().to_string();
    assert!(before.contains("call reset"), "{before}");
    batch.reset(Some(&[1, 2])).unwrap();
    let nan = batch
        .step(&[0.0, 0.0, 0.5, f64::NAN])
        .unwrap_err()
        .to_string();
    assert!(nan.contains("environment 1's action 1 is NaN"), "{nan}");
    let short = batch.step(&[0.0; 3]).unwrap_err().to_string();
    assert!(
        short.contains("3 action values for 2 environments"),
        "{short}"
    );
    assert!(VssBatch::new(0, 1).is_err() && VssBatch::new(1, 0).is_err());
    let seeds = batch.reset(Some(&[1])).unwrap_err().to_string();
    assert!(seeds.contains("1 seeds for 2 environments"), "{seeds}");
}
