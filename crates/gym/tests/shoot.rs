//! The shooting task plays the protocol's own trials: the same outcomes as the experiment's
//! runs, and what the attacker saw at Step 1 as the observation.

use hymas_gym::{GymError, SHOOT_OBSERVATIONS, ShootTask, Split, Trial};
use hymas_lab::config::Config;
use hymas_lab::policies::CenterPolicy;
use hymas_lab::protocol::run_trials;
use hymas_watch::Unwatched;

#[test]
fn a_named_trial_shot_at_the_centre_ends_as_the_experiments_centre_rule_ended_it() {
    let arena = Config::default().experiment().arena().unwrap();
    let records = run_trials(&arena, 1, Split::Evaluation, 24, &CenterPolicy, &Unwatched).unwrap();
    let mut task = ShootTask::new(0).unwrap();
    for record in &records {
        let trial = Trial {
            seed: 1,
            split: Split::Evaluation,
            index: record.index,
        };
        let observation = task.reset(None, Some(trial)).unwrap();
        assert_eq!(observation.len(), SHOOT_OBSERVATIONS);
        let f = record.step1;
        assert_eq!(
            observation[2..8],
            [
                f.d1,
                f.theta_d1,
                f.d2,
                f.theta_d2,
                record.mouth[0],
                record.mouth[1]
            ]
        );
        let step = task.step(0.0).unwrap();
        assert_eq!(step.reward == 1.0, record.success, "trial {}", record.index);
        assert_eq!(step.reason, record.reason.name());
        assert_eq!(step.duration.to_bits(), record.duration.to_bits());
    }
    assert!(records.iter().any(|r| r.success) && records.iter().any(|r| !r.success));
}

#[test]
fn unnamed_episodes_are_drawn_from_the_seed_and_bad_shots_are_refused() {
    let mut task = ShootTask::new(0).unwrap();
    let first = task.reset(Some(5), None).unwrap();
    let trial = task.trial().unwrap();
    assert_eq!(trial.split, Split::Collection);
    let second = task.reset(None, None).unwrap();
    assert_ne!(first, second);
    assert_eq!(task.reset(Some(5), None).unwrap(), first);
    let nan = task.step(f64::NAN).unwrap_err().to_string();
    assert!(nan.contains("action 0 is NaN"), "{nan}");
    task.step(0.1).unwrap();
    assert!(matches!(task.step(0.1), Err(GymError::EpisodeOver(_))));
}
