//! Replays: a recorded run, one JSON document per line, that the viewer plays back.
//!
//! Line 1 is a [`ReplayHeader`] (format version, field, lineup, rates); every further line
//! is a [`ReplayFrame`]: the true state after a control step, the camera frame when one was
//! captured, the referee's events, and what the team was thinking ([`Annotations`]: roles,
//! planned paths, notes). JSON Lines keeps a long match streamable and a damaged file
//! readable up to the damage; a bad line is reported with its number.

mod format;
mod index;
mod reader;
mod writer;

pub use format::{
    Annotations, PlannedPath, REPLAY_FORMAT_VERSION, ReplayError, ReplayFrame, ReplayHeader,
    RoleLabel,
};
pub use index::{
    DEFAULT_MAX_EVENTS, DEFAULT_MAX_LINE_BYTES, Expected, IndexError, IndexLimits, IndexWarning,
    IndexedEvent, ReplayIndex,
};
pub use reader::Replay;
pub use writer::ReplayWriter;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{League, Lineup, Side, SimConfig, World};

    pub(super) fn record(steps: usize) -> Vec<u8> {
        let config = SimConfig::default();
        let lineup = Lineup::uniform(2);
        let mut world = World::new(&config, League::Small, &lineup, 4).unwrap();
        let header = ReplayHeader {
            format_version: REPLAY_FORMAT_VERSION,
            program: "test".into(),
            title: "two a side".into(),
            league: League::Small,
            field: world.field().clone(),
            lineup,
            blue_defends: Side::Left,
            control_hz: 60.0,
            seed: 4,
        };
        let mut writer = ReplayWriter::new(Vec::new(), &header).unwrap();
        for _ in 0..steps {
            let output = world.step(&[]).unwrap();
            writer
                .frame(&ReplayFrame {
                    state: output.state,
                    vision: output.vision,
                    events: output.events,
                    annotations: Annotations::default(),
                })
                .unwrap();
        }
        writer.finish().unwrap()
    }

    #[test]
    fn a_replay_reads_back_as_written() {
        let bytes = record(30);
        let replay = Replay::read(bytes.as_slice()).unwrap();
        assert_eq!(replay.frames.len(), 30);
        assert_eq!(replay.frames[29].state.step, 30);
        assert_eq!(replay.header.seed, 4);
    }

    #[test]
    fn a_recording_cut_mid_line_reads_with_its_whole_frames_and_a_warning() {
        let bytes = record(5);
        let (replay, warning) = Replay::read_with_warning(&bytes[..bytes.len() - 20]).unwrap();
        assert_eq!(replay.frames.len(), 4);
        assert_eq!(warning, Some(IndexWarning::EndsMidLine { line: 6 }));
        let (whole, warning) = Replay::read_with_warning(bytes.as_slice()).unwrap();
        assert_eq!((whole.frames.len(), warning), (5, None));
    }

    #[test]
    fn a_damaged_line_is_reported_by_number() {
        let mut text = String::from_utf8(record(5)).unwrap();
        text = text.replacen("\"step\":3", "\"step\":\"three\"", 1);
        let error = Replay::read(text.as_bytes()).unwrap_err().to_string();
        assert!(error.starts_with("replay line 4:"), "{error}");
        let error = Replay::read(&b""[..]).unwrap_err().to_string();
        assert!(error.contains("empty"), "{error}");
        let newer = String::from_utf8(record(1)).unwrap().replacen(
            "\"format_version\":1",
            "\"format_version\":9",
            1,
        );
        assert!(matches!(
            Replay::read(newer.as_bytes()),
            Err(ReplayError::Version { found: 9 })
        ));
    }
}
