//! Property tests: a replay header and frames of any values are written and read back
//! equal, floats bit for bit, both whole (`Replay::read`) and through the viewer's index
//! (`ReplayIndex::build` and `read_frames`).

use std::io::Cursor;

use hymas_sim::{
    Annotations, BallState, IndexLimits, League, Lineup, PlannedPath, PlayerId, Pose, RefereeEvent,
    Replay, ReplayFrame, ReplayHeader, ReplayIndex, ReplayWriter, RobotCondition, RobotObservation,
    RobotState, RoleLabel, Side, SimConfig, Team, VisionFrame, WheelCommand, WheelHealth, World,
};
use proptest::prelude::*;

fn finite() -> impl Strategy<Value = f64> {
    any::<f64>().prop_filter("finite", |v| v.is_finite())
}

fn text() -> impl Strategy<Value = String> {
    "\\PC{0,12}"
}

fn pair() -> impl Strategy<Value = [f64; 2]> {
    [finite(), finite()]
}

fn pose() -> impl Strategy<Value = Pose> {
    (finite(), finite(), finite()).prop_map(|(x, y, theta)| Pose::new(x, y, theta))
}

fn player() -> impl Strategy<Value = PlayerId> {
    (any::<bool>(), 0..11u8)
        .prop_map(|(blue, n)| PlayerId::new(if blue { Team::Blue } else { Team::Yellow }, n))
}

fn wheels() -> impl Strategy<Value = WheelCommand> {
    (finite(), finite()).prop_map(|(left, right)| WheelCommand { left, right })
}

fn health() -> impl Strategy<Value = WheelHealth> {
    prop_oneof![
        Just(WheelHealth::Ok),
        Just(WheelHealth::Stuck),
        finite().prop_map(WheelHealth::Weak),
    ]
}

fn robot() -> impl Strategy<Value = RobotState> {
    (
        player(),
        text(),
        pose(),
        pair(),
        finite(),
        wheels(),
        wheels(),
        (any::<bool>(), finite(), health(), health()),
    )
        .prop_map(
            |(id, robot_type, pose, velocity, angular_velocity, command, wheel_speeds, c)| {
                RobotState {
                    id,
                    robot_type,
                    pose,
                    velocity,
                    angular_velocity,
                    command,
                    wheel_speeds,
                    condition: RobotCondition {
                        powered: c.0,
                        battery: c.1,
                        left_wheel: c.2,
                        right_wheel: c.3,
                    },
                }
            },
        )
}

fn side() -> impl Strategy<Value = Side> {
    prop_oneof![Just(Side::Left), Just(Side::Right)]
}

fn event() -> impl Strategy<Value = RefereeEvent> {
    prop_oneof![
        (finite(), side(), any::<bool>()).prop_map(|(time, side, blue)| RefereeEvent::Goal {
            time,
            side,
            scored_by: if blue { Team::Blue } else { Team::Yellow },
        }),
        (finite(), player()).prop_map(|(time, robot)| RefereeEvent::BallTouched { time, robot }),
        (finite(), pair()).prop_map(|(time, position)| RefereeEvent::BallStuck { time, position }),
        finite().prop_map(|time| RefereeEvent::Timeout { time }),
    ]
}

fn vision() -> impl Strategy<Value = VisionFrame> {
    (
        any::<u64>(),
        finite(),
        pair(),
        prop::collection::vec(
            (player(), pose()).prop_map(|(id, pose)| RobotObservation { id, pose }),
            0..3,
        ),
    )
        .prop_map(|(frame_number, time, ball, robots)| VisionFrame {
            frame_number,
            time,
            ball,
            robots,
        })
}

fn annotations() -> impl Strategy<Value = Annotations> {
    (
        prop::collection::vec(
            (player(), text()).prop_map(|(robot, role)| RoleLabel { robot, role }),
            0..3,
        ),
        prop::collection::vec(
            (player(), prop::collection::vec(pair(), 0..3))
                .prop_map(|(robot, points)| PlannedPath { robot, points }),
            0..2,
        ),
        prop::collection::vec(text(), 0..3),
    )
        .prop_map(|(roles, paths, notes)| Annotations {
            roles,
            paths,
            notes,
        })
}

fn frame() -> impl Strategy<Value = ReplayFrame> {
    (
        any::<u64>(),
        finite(),
        (pair(), pair()),
        prop::collection::vec(robot(), 0..3),
        prop::option::of(vision()),
        prop::collection::vec(event(), 0..3),
        annotations(),
    )
        .prop_map(
            |(step, time, (position, velocity), robots, vision, events, annotations)| ReplayFrame {
                state: hymas_sim::WorldState {
                    step,
                    time,
                    ball: BallState { position, velocity },
                    robots,
                },
                vision,
                events,
                annotations,
            },
        )
}

fn header() -> impl Strategy<Value = ReplayHeader> {
    (
        text(),
        text(),
        any::<bool>(),
        prop::collection::vec(text(), 0..3),
        side(),
        finite(),
        any::<u64>(),
    )
        .prop_map(
            |(program, title, small, names, blue_defends, control_hz, seed)| {
                let league = if small { League::Small } else { League::Middle };
                let world =
                    World::new(&SimConfig::default(), league, &Lineup::uniform(1), 0).unwrap();
                ReplayHeader {
                    format_version: hymas_sim::REPLAY_FORMAT_VERSION,
                    program,
                    title,
                    league,
                    field: world.field().clone(),
                    lineup: Lineup {
                        blue: names.clone(),
                        yellow: names.into_iter().rev().collect(),
                    },
                    blue_defends,
                    control_hz,
                    seed,
                }
            },
        )
}

/// Bit-for-bit equality of the floats too: `==` would let -0.0 pass for 0.0.
fn same_bits<T: std::fmt::Debug>(a: &T, b: &T) -> bool {
    format!("{a:?}") == format!("{b:?}")
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn a_replay_reads_back_as_written(header in header(), frames in prop::collection::vec(frame(), 0..5)) {
        let mut writer = ReplayWriter::new(Vec::new(), &header).unwrap();
        for frame in &frames {
            writer.frame(frame).unwrap();
        }
        let bytes = writer.finish().unwrap();

        let replay = Replay::read(bytes.as_slice()).unwrap();
        prop_assert!(same_bits(&replay.header, &header));
        prop_assert!(same_bits(&replay.frames, &frames));

        let index = ReplayIndex::build(bytes.as_slice(), &IndexLimits::default()).unwrap();
        prop_assert!(same_bits(index.header(), &header));
        prop_assert_eq!(index.frame_count(), frames.len());
        let events: usize = frames.iter().map(|f| f.events.len()).sum();
        prop_assert_eq!(index.events().len(), events);
        if !frames.is_empty() {
            let read = index.read_frames(&mut Cursor::new(&bytes), 0, frames.len(), u64::MAX).unwrap();
            prop_assert!(same_bits(&read, &frames));
        }
    }

    #[test]
    fn a_frame_is_one_json_line_that_reads_back(frame in frame()) {
        let json = serde_json::to_string(&frame).unwrap();
        prop_assert!(!json.contains('\n'));
        let back: ReplayFrame = serde_json::from_str(&json).unwrap();
        prop_assert!(same_bits(&back, &frame));
    }
}
