//! The world model predicts a rolling ball 100 ms ahead within 2 cm at the simulator's
//! default camera noise and frame loss.

use hymas_sim::{League, Lineup, SimConfig, World};
use hymas_team::perception::{FilterConfig, WorldModel};

#[test]
fn rolling_ball_is_predicted_100_ms_ahead_within_2_cm() {
    let config = SimConfig::default();
    let lineup = Lineup {
        blue: vec![],
        yellow: vec![],
    };
    for (seed, velocity) in [(1, [0.9, 0.25]), (2, [-0.7, -0.3]), (3, [1.2, 0.0])] {
        let mut world = World::new(&config, League::Middle, &lineup, seed).unwrap();
        let start = if velocity[0] > 0.0 { -0.8 } else { 0.8 };
        world.place_ball([start, 0.0], velocity).unwrap();
        let mut model = WorldModel::new(FilterConfig {
            rolling_deceleration: config.ball.rolling_deceleration,
            ..FilterConfig::default()
        });
        let mut predictions = Vec::new();
        let mut truth = Vec::new();
        for _ in 0..90 {
            let output = world.step(&[]).unwrap();
            model.update(output.state.time, output.vision.as_ref());
            predictions.push(model.predict_ball(0.1).unwrap_or([f64::NAN; 2]));
            truth.push(output.state.ball.position);
        }
        // After a settling third of a second; 6 steps of 1/60 s are 100 ms.
        let mut worst: f64 = 0.0;
        for k in 20..truth.len() - 6 {
            let (p, t) = (predictions[k], truth[k + 6]);
            worst = worst.max((p[0] - t[0]).hypot(p[1] - t[1]));
        }
        assert!(worst < 0.02, "seed {seed}: worst error {worst} m");
    }
}
