//! The shooting protocol end to end: determinism across thread counts, each step visible in
//! a trace, misses never scored, and paired scenarios across policies.

use hymas_lab::experiments::{ExperimentConfig, collect};
use hymas_lab::policies::{CenterPolicy, GapPolicy, RandomPolicy, ShotPolicy};
use hymas_lab::protocol::{
    DefenderPhase, Reason, ShootArena, ShootConfig, Split, run_trials, run_trials_each,
};
use hymas_lab::store::Store;
use hymas_sim::{Side, SimConfig};
use hymas_watch::Unwatched;

fn arena() -> ShootArena {
    ShootArena::new(&SimConfig::default(), &ShootConfig::default()).unwrap()
}

fn temp_db(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("hymas-lab-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    let _ = std::fs::remove_file(&path);
    path
}

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}

#[test]
fn the_same_seed_gives_identical_rows_with_one_and_two_threads() {
    let config = ExperimentConfig {
        sim: SimConfig::default(),
        shoot: ShootConfig::default(),
    };
    let mut rows = Vec::new();
    for threads in [1, 2] {
        let path = temp_db(&format!("threads-{threads}.db"));
        let mut store = Store::open(&path).unwrap();
        let outcome = pool(threads)
            .install(|| collect(&mut store, &config, 9, 120, &Unwatched))
            .unwrap();
        let stored = store.trials(outcome.id).unwrap();
        assert_eq!(
            stored, outcome.trials,
            "the store gives back what was written"
        );
        rows.push((
            serde_json::to_string(&stored).unwrap(),
            store.experiments().unwrap(),
        ));
    }
    assert_eq!(rows[0].0, rows[1].0);
    assert_eq!(rows[0].1, rows[1].1);
}

#[test]
fn every_protocol_step_shows_in_the_trace() {
    let arena = arena();
    let field = arena.field().clone();
    let goal = field.goal_center(Side::Right);
    let config = arena.shoot_config().clone();
    let mut checked = 0;
    for index in 0..40 {
        let trial = arena
            .run(2, Split::Evaluation, index, |_| 0.0, true)
            .unwrap();
        let trace = trial.trace.unwrap();
        let to_goal = |b: [f64; 2]| (b[0] - goal[0]).hypot(b[1] - goal[1]);
        // Step 2: while the ball is farther than 1 m, every defender is facing it.
        for frame in trace
            .iter()
            .filter(|f| to_goal(f.ball) > config.trigger_distance + 0.03)
        {
            assert_eq!(
                frame.phases,
                [DefenderPhase::Facing; 2],
                "t = {}",
                frame.time
            );
        }
        let Some(trigger) = trace
            .iter()
            .position(|f| f.phases[0] != DefenderPhase::Facing)
        else {
            continue;
        };
        checked += 1;
        // Step 3 fires when the ball is within 1 m, and the turns are by A.
        assert!(to_goal(trace[trigger - 1].ball) <= config.trigger_distance + 1e-9);
        assert!(trial.step3.is_some());
        let turned = trace
            .iter()
            .skip(trigger)
            .find(|f| f.phases[0] == DefenderPhase::Intercepting);
        if let Some(done) = turned {
            let before = trace[trigger - 1].defenders[0].theta;
            let change = hymas_sim::wrap_angle(done.defenders[0].theta - before);
            assert!(
                (change - trial.turns[0]).abs() < 0.15,
                "turned {change} for A = {}",
                trial.turns[0]
            );
        }
        // Step 4 follows Step 3.
        assert!(
            trace
                .iter()
                .any(|f| f.phases.contains(&DefenderPhase::Intercepting))
                || trial.reason != Reason::Goal
        );
        // Given time to turn, a defender faces the ball by the trigger.
        let frame = &trace[trigger - 1];
        if frame.time >= 0.5 {
            for d in frame.defenders {
                let toward = (frame.ball[1] - d.y).atan2(frame.ball[0] - d.x);
                let error = hymas_sim::wrap_angle(toward - d.theta).abs();
                assert!(
                    error < 0.1,
                    "trial {index}: {error} rad off the ball at {}",
                    frame.time
                );
            }
        }
    }
    assert!(checked >= 20, "only {checked} trials reached Step 3");
}

#[test]
fn a_shot_outside_the_posts_is_never_a_success() {
    let arena = arena();
    let mut misses = 0;
    for index in 0..60 {
        for outside in [-0.08, 0.08] {
            let trial = arena
                .run(
                    3,
                    Split::Evaluation,
                    index,
                    |view| {
                        if outside > 0.0 {
                            view.mouth.1 + outside
                        } else {
                            view.mouth.0 + outside
                        }
                    },
                    true,
                )
                .unwrap();
            assert!(
                !trial.success,
                "trial {index} scored from outside the posts: {trial:?}"
            );
            misses += u32::from(trial.reason == Reason::Missed);
        }
    }
    assert!(
        misses > 30,
        "only {misses} of 120 shots outside the posts were called misses"
    );
    // And every success really ends with the whole ball in the goal.
    for index in 0..60 {
        let trial = arena
            .run(3, Split::Evaluation, index, |_| 0.0, true)
            .unwrap();
        let last = trial.trace.as_ref().unwrap().last().unwrap().ball;
        let inside = arena.field().ball_in_goal(Side::Right, last, 0.02135);
        assert_eq!(trial.success, inside, "trial {index}: {:?}", trial.reason);
    }
}

#[test]
fn two_policies_see_identical_scenarios_and_turns() {
    let arena = arena();
    let a = run_trials(&arena, 4, Split::Evaluation, 50, &RandomPolicy, &Unwatched).unwrap();
    let b = run_trials(&arena, 4, Split::Evaluation, 50, &CenterPolicy, &Unwatched).unwrap();
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(x.step1, y.step1, "trial {}", x.index);
        assert_eq!(x.turns, y.turns);
        assert_eq!(
            arena.scenario(4, Split::Evaluation, x.index).unwrap().turns,
            x.turns
        );
    }
    assert!(a.iter().zip(&b).any(|(x, y)| x.theta_s != y.theta_s));
    let collection = arena.scenario(4, Split::Collection, 0).unwrap();
    let evaluation = arena.scenario(4, Split::Evaluation, 0).unwrap();
    assert_ne!(collection, evaluation, "splits never share a scenario");
}

/// Policies played on trials set up once for all of them give, bit for bit, the records
/// each gives on trials of its own: the world saved at Step 1 and restored for each.
#[test]
fn trials_set_up_once_for_several_policies_give_each_policys_own_records() {
    let arena = arena();
    let gap = GapPolicy::new(&arena);
    let policies: [&dyn ShotPolicy; 3] = [&RandomPolicy, &gap, &CenterPolicy];
    let each = run_trials_each(&arena, (6, Split::Evaluation), 40, &policies, &Unwatched).unwrap();
    assert_eq!(each.len(), 3);
    let bits = |records: &[hymas_lab::protocol::TrialRecord]| format!("{records:?}");
    for (policy, records) in policies.iter().zip(&each) {
        let alone = run_trials(&arena, 6, Split::Evaluation, 40, *policy, &Unwatched).unwrap();
        assert_eq!(bits(records), bits(&alone), "{}", policy.policy_kind());
    }
    // The policies shot differently, so a world not restored would have shown it.
    assert_ne!(bits(&each[0]), bits(&each[1]));
}

#[test]
fn reproduce_gives_the_same_table_with_one_and_two_threads() {
    let config = ExperimentConfig {
        sim: SimConfig::default(),
        shoot: ShootConfig::default(),
    };
    let options = hymas_lab::experiments::ReproduceOptions {
        seed: 5,
        collect_trials: 150,
        eval_trials: 60,
        first: 30,
        oracle: true,
        oracle_candidates: 4,
    };
    let mut reports = Vec::new();
    for threads in [1, 2] {
        let path = temp_db(&format!("reproduce-{threads}.db"));
        let mut store = Store::open(&path).unwrap();
        let reproduction = pool(threads)
            .install(|| {
                hymas_lab::experiments::reproduce(&mut store, &config, &options, &Unwatched)
            })
            .unwrap();
        let rows: Vec<_> = store
            .experiments()
            .unwrap()
            .iter()
            .map(|e| store.trials(e.id).unwrap())
            .collect();
        reports.push((serde_json::to_string(&reproduction.report).unwrap(), rows));
    }
    assert_eq!(reports[0].0, reports[1].0);
    let report: serde_json::Value = serde_json::from_str(&reports[0].0).unwrap();
    let oracle = &report["policies"]["oracle"];
    assert_eq!(
        oracle["trials"], 60,
        "the oracle runs on every scenario: {oracle}"
    );
    assert!(oracle["successes_300"].as_u64() <= oracle["successes"].as_u64());
    assert!(
        reports[0].1 == reports[1].1,
        "stored trials differ between thread counts"
    );
    assert_eq!(
        reports[0].1.len(),
        7,
        "collection, five policies and the oracle"
    );
    let scored: Vec<usize> = reports[0].1.iter().map(Vec::len).collect();
    assert_eq!(
        scored,
        [150, 60, 60, 60, 60, 60, 60],
        "trials stored per experiment"
    );
}

#[test]
fn an_rbf_success_model_keeps_its_physics_and_an_older_file_is_refused() {
    let arena = arena();
    let trials = run_trials(&arena, 1, Split::Collection, 60, &RandomPolicy, &Unwatched).unwrap();
    let physics = arena.physics();
    let (model, _) = hymas_lab::policies::fit_success(&trials, &physics, 1).unwrap();
    assert!(physics.faces_ball);
    assert!(
        model.is_factored(),
        "a trial says which defender touched the ball"
    );
    let json = model.to_json().unwrap();
    let again = hymas_team::shooting::ShotModel::from_json(&json).unwrap();
    assert_eq!(again, model);
    let view = trials[0].view().unwrap();
    let angle = again.angle_for(&view);
    assert!((view.mouth.0..=view.mouth.1).contains(&angle), "{angle}");

    let mut file: serde_json::Value = serde_json::from_str(&json).unwrap();
    file["format_version"] = 1.into();
    let old = hymas_team::shooting::ShotModel::from_json(&file.to_string()).unwrap_err();
    assert!(old.to_string().contains("train it again"), "{old}");
    file["format_version"] = hymas_team::shooting::MODEL_FORMAT_VERSION.into();
    file.as_object_mut().unwrap().remove("physics");
    let bare = hymas_team::shooting::ShotModel::from_json(&file.to_string()).unwrap_err();
    assert!(bare.to_string().contains("physics"), "{bare}");
}
