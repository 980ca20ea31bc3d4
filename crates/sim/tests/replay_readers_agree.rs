//! `Replay::read` and the viewer's `ReplayIndex` accept the same files and find the same
//! frames and events. Each case was a file one accepted and the other refused or read
//! differently (found by checking the fuzz target `replay_jsonl`'s invariant by hand).

use std::io::Cursor;

use hymas_sim::{
    Annotations, IndexLimits, League, Lineup, REPLAY_FORMAT_VERSION, RefereeEvent, Replay,
    ReplayFrame, ReplayHeader, ReplayIndex, ReplayWriter, Side, SimConfig, World,
};

/// A header line and one frame line with an event, as the writer writes them.
fn replay() -> (String, String) {
    let mut world =
        World::new(&SimConfig::default(), League::Small, &Lineup::uniform(1), 1).unwrap();
    let header = ReplayHeader {
        format_version: REPLAY_FORMAT_VERSION,
        program: "test".into(),
        title: "one a side".into(),
        league: League::Small,
        field: world.field().clone(),
        lineup: Lineup::uniform(1),
        blue_defends: Side::Left,
        control_hz: 60.0,
        seed: 1,
    };
    let output = world.step(&[]).unwrap();
    let frame = ReplayFrame {
        state: output.state,
        vision: output.vision,
        events: vec![RefereeEvent::Timeout { time: 0.5 }],
        annotations: Annotations::default(),
    };
    let mut writer = ReplayWriter::new(Vec::new(), &header).unwrap();
    writer.frame(&frame).unwrap();
    let text = String::from_utf8(writer.finish().unwrap()).unwrap();
    let mut lines = text.lines().map(str::to_owned);
    (lines.next().unwrap(), lines.next().unwrap())
}

/// Both readers on `text`: whether `Replay::read` accepted it, and if so that the index
/// agrees on frames and events.
fn agree(text: &str) -> bool {
    let whole = Replay::read(text.as_bytes());
    let index = ReplayIndex::build(text.as_bytes(), &IndexLimits::default());
    let Ok(replay) = whole else {
        return false;
    };
    let index = index.expect("Replay::read accepts it, so must the index");
    assert_eq!(index.frame_count(), replay.frames.len());
    let events: usize = replay.frames.iter().map(|f| f.events.len()).sum();
    assert_eq!(index.events().len(), events);
    if !replay.frames.is_empty() {
        let frames = index
            .read_frames(
                &mut Cursor::new(text.as_bytes()),
                0,
                replay.frames.len(),
                u64::MAX,
            )
            .unwrap();
        assert_eq!(frames, replay.frames);
    }
    true
}

#[test]
fn only_ascii_whitespace_makes_a_blank_line() {
    let (header, frame) = replay();
    assert!(agree(&format!("{header}\n{frame}\n \t\r\n")));
    // U+00A0 and a vertical tab are whitespace to `str::trim`, not to the index.
    assert!(!agree(&format!("{header}\n\u{a0}\n{frame}\n")));
    assert!(!agree(&format!("{header}\n\u{b}\n{frame}\n")));
}

#[test]
fn a_frame_written_as_an_array_is_refused_by_both() {
    let (header, frame) = replay();
    let value: serde_json::Value = serde_json::from_str(&frame).unwrap();
    let array = serde_json::json!([
        value["state"],
        value["vision"],
        value["events"],
        value["annotations"]
    ]);
    let error = Replay::read(format!("{header}\n{array}\n").as_bytes()).unwrap_err();
    assert!(error.to_string().starts_with("replay line 2:"), "{error}");
    assert!(!agree(&format!("{header}\n{array}\n")));
}

#[test]
fn events_under_an_escaped_key_are_indexed() {
    let (header, frame) = replay();
    let escaped = frame.replace("\"events\"", "\"\\u0065vents\"");
    assert_ne!(escaped, frame);
    assert!(agree(&format!("{header}\n{escaped}\n")));
}
