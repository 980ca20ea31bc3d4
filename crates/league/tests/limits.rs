//! The limits by example: which field a non-finite number is named by, the size limit at
//! its edge, and what the errors say.

use hymas_league::fira::{
    Ball, Command, Commands, Environment, Field, Frame, Packet, Replacement, Robot,
    RobotReplacement,
};
use hymas_league::referee::{self, VssRefCommand, VssRefPlacement};
use hymas_league::{
    Datagram, MAX_DATAGRAM, WireError, decode, decode_command, decode_packet, encode,
};
use prost::Message;

/// The path `decode` names in `msg`'s encoding.
fn path_of<M: Datagram>(msg: &M) -> String {
    match decode::<M>(&msg.encode_to_vec()) {
        Err(WireError::NonFinite { path, .. }) => path,
        other => panic!("not refused as non-finite: {other:?}"),
    }
}

fn robots(n: usize) -> Vec<Robot> {
    (0..n)
        .map(|i| Robot {
            robot_id: i as u32,
            x: 0.1,
            y: -0.1,
            orientation: 1.0,
            vx: 0.2,
            vy: 0.3,
            vorientation: 0.4,
        })
        .collect()
}

#[test]
fn non_finite_doubles_are_named_by_their_path() {
    let mut env = Environment {
        frame: Some(Frame {
            ball: Some(Ball::default()),
            robots_yellow: robots(3),
            robots_blue: robots(3),
        }),
        field: Some(Field::default()),
        ..Environment::default()
    };
    env.frame.as_mut().unwrap().robots_blue[1].vorientation = f64::NAN;
    assert_eq!(path_of(&env), "frame.robots_blue[1].vorientation");
    env.frame.as_mut().unwrap().ball.as_mut().unwrap().vz = f64::INFINITY;
    assert_eq!(path_of(&env), "frame.ball.vz", "the first in field order");
    env.frame = None;
    env.field.as_mut().unwrap().penalty_point = f64::NEG_INFINITY;
    assert_eq!(path_of(&env), "field.penalty_point");

    let mut commands = vec![Command::default(); 3];
    commands[2].wheel_left = f64::NAN;
    let packet = Packet {
        cmd: Some(Commands {
            robot_commands: commands,
        }),
        replace: None,
    };
    assert_eq!(path_of(&packet), "cmd.robot_commands[2].wheel_left");

    let mut position = robots(1).remove(0);
    position.orientation = f64::NAN;
    let packet = Packet {
        cmd: None,
        replace: Some(Replacement {
            ball: None,
            robots: vec![
                RobotReplacement::default(),
                RobotReplacement {
                    position: Some(position),
                    ..RobotReplacement::default()
                },
            ],
        }),
    };
    assert_eq!(path_of(&packet), "replace.robots[1].position.orientation");

    let cmd = VssRefCommand {
        timestamp: f64::INFINITY,
        ..VssRefCommand::default()
    };
    assert_eq!(path_of(&cmd), "timestamp");
    let placement = VssRefPlacement {
        world: Some(referee::Frame {
            team_color: 0,
            robots: vec![
                referee::Robot::default(),
                referee::Robot {
                    x: f64::NAN,
                    ..referee::Robot::default()
                },
            ],
        }),
    };
    assert_eq!(path_of(&placement), "world.robots[1].x");
}

#[test]
fn the_size_limit_at_its_edge() {
    // A GAME_ON command (2 bytes) padded with an unknown length-delimited field 15 (tag
    // byte, two-byte length, content) to exactly MAX_DATAGRAM bytes: accepted, the
    // unknown field skipped. One byte more is refused before parsing.
    let mut bytes = VssRefCommand {
        foul: 6,
        ..VssRefCommand::default()
    }
    .encode_to_vec();
    let content = MAX_DATAGRAM - bytes.len() - 3;
    assert_eq!(content, 1019);
    bytes.extend([0x7a, 0xfb, 0x07]); // field 15, wire type 2; length 1019 as a varint
    bytes.resize(MAX_DATAGRAM, 0xaa);
    assert_eq!(decode_command(&bytes).unwrap().foul, 6);
    bytes.push(0xaa);
    assert_eq!(
        decode_command(&bytes).unwrap_err(),
        WireError::Oversized {
            kind: "VSSRef.ref_to_team.VSSRef_Command",
            len: MAX_DATAGRAM + 1
        }
    );

    // Five robots a side, every field set, fit easily; eleven a side do not.
    let frame = |n| Environment {
        frame: Some(Frame {
            ball: Some(Ball::default()),
            robots_yellow: robots(n),
            robots_blue: robots(n),
        }),
        ..Environment::default()
    };
    assert!(encode(&frame(5)).unwrap().len() < MAX_DATAGRAM);
    let big = frame(11);
    assert_eq!(
        encode(&big).unwrap_err(),
        WireError::Oversized {
            kind: "fira_message.sim_to_ref.Environment",
            len: big.encoded_len()
        }
    );
}

#[test]
fn errors_say_what_and_where_but_not_the_bytes() {
    let e = decode_packet(&[0x0a, 0x05, 0x01]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "fira_message.sim_to_ref.Packet: cut short inside a field"
    );
    let e = decode_packet(&[0x0f, 0x05, 0x01]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "fira_message.sim_to_ref.Packet: not a valid encoding"
    );
    let e = decode_packet(&[0; 2000]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "fira_message.sim_to_ref.Packet: 2000 bytes, over the 1024-byte limit"
    );
    let e = WireError::NonFinite {
        kind: "fira_message.sim_to_ref.Packet",
        path: "cmd.robot_commands[2].wheel_left".into(),
    };
    assert_eq!(
        e.to_string(),
        "fira_message.sim_to_ref.Packet: cmd.robot_commands[2].wheel_left is not a finite number"
    );
}
