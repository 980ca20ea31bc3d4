//! A recorded match read back gives the same positions as the match that wrote it, and a
//! match is the same bit for bit from the same seed whatever the thread count.

use std::sync::Arc;

use hymas_sim::{League, Replay, ReplayWriter, SimConfig};
use hymas_team::matches::{Match, MatchSetup, TeamKind, ValidTeamConfig};
use hymas_team::shooting::GeometricShot;

fn game(seed: u64, threads: usize) -> Match {
    let mut setup = MatchSetup::new(League::Small, 3, seed);
    setup.minutes = 0.1;
    setup.yellow = TeamKind::Hymas;
    setup.loss = 0.1;
    setup.threads = threads;
    Match::new(
        &SimConfig::default(),
        &ValidTeamConfig::default(),
        &setup,
        Arc::new(GeometricShot),
    )
    .unwrap()
}

#[test]
fn replay_played_back_gives_the_positions_of_the_match_that_wrote_it() {
    let mut recorded = game(4, 1);
    let header = recorded.replay_header("test");
    let mut writer = ReplayWriter::new(Vec::new(), &header).unwrap();
    let mut states = Vec::new();
    while !recorded.is_over() {
        let frame = recorded.step(true).unwrap().unwrap();
        states.push(frame.state.clone());
        writer.frame(&frame).unwrap();
    }
    let bytes = writer.finish().unwrap();
    let replay = Replay::read(bytes.as_slice()).unwrap();
    assert_eq!(replay.frames.len(), states.len());
    assert!(!states.is_empty());
    // Every field, positions included, reads back bit for bit (serde_json's float_roundtrip).
    for (frame, state) in replay.frames.iter().zip(&states) {
        assert_eq!(&frame.state, state);
    }
    // Recording changes nothing: a second match from the seed steps through the same states.
    let mut again = game(4, 1);
    for state in &states {
        let frame = again.step(true).unwrap().unwrap();
        assert_eq!(&frame.state, state);
    }
}

#[test]
fn the_same_seed_gives_the_same_match_whatever_the_thread_count() {
    let one = game(9, 1).play().unwrap();
    let two = game(9, 2).play().unwrap();
    assert_eq!(one, two);
    let other = game(10, 1).play().unwrap();
    assert_ne!(one, other);
}
