//! The models against hand-made shots and files.

use hymas_sim::{FieldGeometry, Pose};

use super::inputs::SuccessParts;
use super::training::{factor_data, factorable};
use super::*;

fn physics() -> ShotPhysics {
    crate::shooting::physics::tests::physics(true)
}

/// Shot `k` of a made-up protocol: the first defender within 8 cm of the shot line
/// intercepts it, a shot the defenders let through near a post misses, the rest score.
fn shot(k: usize) -> ShotSample {
    let field = FieldGeometry::middle_league();
    let y = 0.3 * ((k * 7 % 11) as f64 / 10.0 - 0.5);
    let defenders = [Pose::new(0.7, y - 0.1, 0.0), Pose::new(0.75, y + 0.12, 1.0)];
    let situation = ShotSituation::seen(&field, [0.3, y], defenders, 0.02);
    let (low, high) = situation.mouth;
    let theta_s = low + (high - low) * ((k * 13 % 17) as f64 / 16.0);
    let parts = SuccessParts::of(&physics(), &situation, theta_s);
    let end = match parts.defenders.iter().position(|d| d.off_line < 0.08) {
        Some(index) => ShotEnd::Intercepted(Some(index)),
        None if parts.post_margin < 0.02 => ShotEnd::Missed,
        None => ShotEnd::Goal,
    };
    ShotSample {
        situation,
        step3: None,
        theta_s,
        end,
    }
}

#[test]
fn each_factor_learns_from_the_shots_that_tell_of_it() {
    let physics = physics();
    let mut shots: Vec<ShotSample> = (0..4).map(shot).collect();
    shots[0].end = ShotEnd::Intercepted(Some(1));
    shots[1].end = ShotEnd::Missed;
    shots[2].end = ShotEnd::Failed;
    shots[3].end = ShotEnd::Goal;
    let parts: Vec<SuccessParts> = shots
        .iter()
        .map(|s| SuccessParts::of(&physics, &s.situation, s.theta_s))
        .collect();
    let (defender, miss) = factor_data(&shots, &parts, &[0, 1, 2, 3]).unwrap();
    // Shot 0 teaches only the defender that intercepted it; the others teach both.
    assert_eq!(defender.len(), 7);
    let intercepted: Vec<f64> = (0..defender.len()).map(|r| defender.target(r)[0]).collect();
    assert_eq!(intercepted, [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    assert_eq!(defender.input(0), parts[0].defenders[1].inputs());
    // Only a goal or a miss says whether a shot the defenders let through was on target.
    assert_eq!(miss.len(), 2);
    assert_eq!((miss.target(0)[0], miss.target(1)[0]), (1.0, 0.0));
    assert_eq!(miss.input(0), [parts[1].post_margin]);

    let made_up: Vec<ShotSample> = (0..120).map(shot).collect();
    assert!(factorable(&made_up));
    // A collection the defenders stopped every shot of cannot teach the miss network.
    let stopped: Vec<ShotSample> = made_up
        .iter()
        .map(|s| ShotSample {
            end: ShotEnd::Intercepted(Some(0)),
            ..*s
        })
        .collect();
    assert!(!factorable(&stopped));
}

#[test]
fn known_interceptors_give_the_factored_model_and_it_survives_its_file() {
    let physics = physics();
    let shots: Vec<ShotSample> = (0..120).map(shot).collect();
    let (model, training) = ShotModel::train_success(&shots, &physics, 1).unwrap();
    assert!(model.is_factored());
    assert!(training.cv_score.is_finite() && training.cv_score > 0.0);
    let json = model.to_json().unwrap();
    assert!(json.contains("\"miss_network\""), "{json}");
    let again = ShotModel::from_json(&json).unwrap();
    assert_eq!(again, model);
    // It has learned which shots the defenders stop.
    let mean = |goal: bool| {
        let (sum, n) = shots
            .iter()
            .filter(|s| s.success() == goal)
            .map(|s| model.success_probability(&s.situation, s.theta_s))
            .fold((0.0, 0), |(sum, n), p| (sum + p, n + 1));
        assert!(n >= 10, "{n} shots with goal = {goal}");
        sum / f64::from(n)
    };
    let (scored, stopped) = (mean(true), mean(false));
    assert!(scored > stopped + 0.3, "scored {scored}, stopped {stopped}");

    let mut wrong: serde_json::Value = serde_json::from_str(&json).unwrap();
    wrong["miss_network"] = wrong["network"].clone();
    let error = ShotModel::from_json(&wrong.to_string()).unwrap_err();
    assert!(
        error.to_string().contains("`miss_network` needs 1 inputs"),
        "{error}"
    );
}

#[test]
fn unknown_interceptors_give_the_joint_network_and_a_format_2_file_still_decides() {
    let mut physics = physics();
    physics.faces_ball = false;
    let mut shots: Vec<ShotSample> = (0..120).map(shot).collect();
    for s in &mut shots {
        if let ShotEnd::Intercepted(_) = s.end {
            s.end = ShotEnd::Intercepted(None);
        }
    }
    let (model, _) = ShotModel::train_success(&shots, &physics, 1).unwrap();
    assert!(!model.is_factored());
    let json = model.to_json().unwrap();
    assert!(!json.contains("miss_network"));
    let mut old: serde_json::Value = serde_json::from_str(&json).unwrap();
    old["format_version"] = 2.into();
    old["physics"].as_object_mut().unwrap().remove("faces_ball");
    let read = ShotModel::from_json(&old.to_string()).unwrap();
    let view = shots[3].situation;
    assert_eq!(read.angle_for(&view), model.angle_for(&view));
    assert_eq!(read, model);
}

#[test]
fn the_factored_model_walks_fewer_paths_to_the_angles_a_plain_scan_finds() {
    use rand::{RngExt, SeedableRng};
    let physics = physics();
    let shots: Vec<ShotSample> = (0..120).map(shot).collect();
    let (model, _) = ShotModel::train_success(&shots, &physics, 1).unwrap();
    let Networks::Factored { defender, miss } = &model.networks else {
        panic!("not factored");
    };
    let field = FieldGeometry::middle_league();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let (mut bounded, mut one_walk) = (0, 0);
    for view_index in 0..600 {
        let ball = [rng.random_range(-0.6..0.7), rng.random_range(-0.5..0.5)];
        // Defenders between the ball and the goal, within a few centimetres of the line
        // between them, stop many shots: the best chance is then low, and below some
        // candidates' on-target chance.
        let defenders = [(); 2].map(|()| {
            let along = rng.random_range(0.2..0.9);
            Pose::new(
                ball[0] + (0.75 - ball[0]) * along,
                ball[1] * (1.0 - along) + rng.random_range(-0.1..0.1),
                rng.random_range(-3.2..3.2),
            )
        });
        let view = ShotSituation::seen(&field, ball, defenders, 0.02);
        let candidates = ShotModel::candidates(&view);
        let (angle, p) = model.best_candidate(&view);
        let (plain_angle, plain_p) = model.scanned_best_candidate(&view, candidates);
        assert_eq!(
            (angle.to_bits(), p.to_bits()),
            (plain_angle.to_bits(), plain_p.to_bits()),
            "{view:?}"
        );
        // Lining up an angle, the attacker leaves it for the best candidate only when that
        // is likelier by the margin, as a plain scan decides.
        let (low, high) = view.mouth;
        let mut helds = vec![low + (high - low) * rng.random_range(0.0..1.0), high + 0.1];
        // Every fourth view, each candidate held: some a little less likely than the best,
        // by about the margin.
        if view_index % 4 == 0 {
            helds.extend(candidates);
        }
        for held in helds {
            let p_held = model.success_probability(&view, held.clamp(low, high));
            let plain_held = if plain_p - p_held > ShotModel::HOLD_MARGIN {
                plain_angle
            } else {
                held.clamp(low, high)
            };
            let got = model.held_angle_for(&view, held);
            assert_eq!(got.to_bits(), plain_held.to_bits(), "{view:?}, held {held}");
        }
        // Some candidate's on-target chance is below the best: one the search need not walk.
        let ceilings = candidates.map(|a| inputs::on_target(miss, inputs::post_margin(&view, a)));
        bounded += usize::from(ceilings.iter().any(|c| c.is_some_and(|c| c < p)));
        // Some candidate could beat the best by its on-target chance, but not once one
        // defender is walked: one the search walks for that defender only.
        one_walk += usize::from(candidates.iter().zip(ceilings).any(|(&angle, c)| {
            let parts = SuccessParts::of(&physics, &view, angle);
            let through = parts.defenders.map(|d| {
                let p_intercept = inputs::probability(defender, &d.inputs()).unwrap();
                1.0 - p_intercept
            });
            c.is_some_and(|c| c > p && through.iter().any(|t| t * c < p))
        }));
    }
    assert!(
        bounded > 100,
        "only {bounded} of 600 views let the search skip a walk"
    );
    assert!(
        one_walk > 100,
        "only {one_walk} of 600 views let the search skip a second defender's walk"
    );
}
