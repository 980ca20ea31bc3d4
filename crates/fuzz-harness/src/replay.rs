//! Replays (JSON Lines), read whole and through the viewer's index.

use std::io::Cursor;

use hymas_sim::{IndexLimits, Replay, ReplayIndex};

/// A replay (`hymas match --record`, the viewer's replays): [`Replay::read`], and
/// [`ReplayIndex::build`] with `read_frames` over every frame. When `Replay::read` accepts
/// the file, the index has the same header and the same frames; whenever the index opens,
/// reading its frames gives frames or an error, never a panic.
pub fn replay_jsonl(data: &[u8]) {
    let whole = Replay::read(data);
    let limits = IndexLimits::default();
    let index = ReplayIndex::build(data, &limits);
    let mut file = Cursor::new(data);
    if let Ok(replay) = &whole {
        let index = index
            .as_ref()
            .unwrap_or_else(|e| panic!("Replay::read accepts it, the index does not: {e}"));
        assert_eq!(index.header(), &replay.header, "headers differ");
        assert_eq!(
            index.frame_count(),
            replay.frames.len(),
            "frame counts differ"
        );
        if !replay.frames.is_empty() {
            let frames = index
                .read_frames(&mut file, 0, replay.frames.len(), u64::MAX)
                .unwrap_or_else(|e| panic!("Replay::read accepts it, read_frames does not: {e}"));
            assert_eq!(frames, replay.frames, "frames differ");
        }
        let events: usize = replay.frames.iter().map(|f| f.events.len()).sum();
        assert_eq!(index.events().len() + index.events_left_out(), events);
        return;
    }
    let Ok(index) = index else {
        return;
    };
    let count = index.frame_count();
    let mut from = 0;
    while from < count {
        // In pieces of a few frames or bytes, as the viewer pages through a replay.
        let Ok(frames) = index.read_frames(&mut file, from, 3, 4096) else {
            break;
        };
        assert!(!frames.is_empty() && frames.len() <= 3);
        from += frames.len();
    }
    let _ = index.read_frames(&mut file, count, 1, u64::MAX);
}
