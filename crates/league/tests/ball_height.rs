//! The ball of every frame the league server sends carries its height, as FIRASim's do, so
//! that no state (a ball at rest on the centre spot) makes the `Ball` message empty.

use hymas_league::fira::{BallReplacement, Packet, Replacement};
use hymas_league::{RefereeMode, Replacements, decode_environment, encode};
use hymas_sim::SimConfig;
use proptest::prelude::*;
use support::arena;

use crate::support;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn every_frame_on_the_wire_has_a_ball_with_its_height(
        x in -0.7..0.7f64,
        y in -0.6..0.6f64,
        vx in -3.0..3.0f64,
        vy in -3.0..3.0f64,
        steps in 0..40usize,
    ) {
        let mut arena = arena(RefereeMode::Off, Replacements::Any);
        let radius = SimConfig::default().ball.radius;
        arena.apply(&Packet {
            cmd: None,
            replace: Some(Replacement {
                ball: Some(BallReplacement { x, y, vx, vy }),
                robots: Vec::new(),
            }),
        });
        let mut env = arena.environment();
        for _ in 0..steps {
            env = arena.step().unwrap();
        }
        let bytes = encode(&env).unwrap();
        let ball = decode_environment(&bytes).unwrap().frame.unwrap().ball.unwrap();
        prop_assert_eq!(ball.z, radius);
    }
}
