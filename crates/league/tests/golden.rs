//! The golden datagrams of `tests/golden/`, made by the reference implementations
//! (rSoccer's generated Python modules, protoc; see `tests/golden/README.md`): each decodes
//! to the values its maker wrote, and encodes back to the same bytes.
//!
//! prost, protoc and Python's protobuf all write fields in tag order, packed nothing (no
//! repeated scalars here), leave proto3 defaults out and write doubles as 8 little-endian
//! bytes, so re-encoding is byte for byte for every golden file. (It would not be for a
//! datagram with fields out of order, repeated or unknown fields, or default values
//! written out: those decode, but prost writes them back canonically.)

use hymas_league::fira::{
    Ball, BallReplacement, Command, Commands, Environment, Field, Frame, Packet, Replacement,
    Robot, RobotReplacement,
};
use hymas_league::referee::{self, Color, Foul, Half, Quadrant, VssRefCommand, VssRefPlacement};
use hymas_league::{
    Datagram, decode, decode_command, decode_environment, decode_packet, decode_placement, encode,
};
use std::path::PathBuf;

use crate::support;

fn golden(name: &str) -> Vec<u8> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(name);
    std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Decodes `name` with `decoder`, checks it equals `expected`, and that it encodes back
/// to the same bytes.
fn check<M: Datagram>(
    name: &str,
    decoder: fn(&[u8]) -> Result<M, hymas_league::WireError>,
    expected: &M,
) {
    let bytes = golden(name);
    let got = decoder(&bytes).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert_eq!(&got, expected, "{name}");
    assert_eq!(encode(expected).unwrap(), bytes, "{name}: re-encoded");
    assert_eq!(decode::<M>(&bytes).unwrap(), got);
}

/// Three robots of one team as `make_fira.py`'s `environment` writes them.
fn team(sign: f64) -> Vec<Robot> {
    (0..3u32)
        .map(|i| {
            let k = f64::from(i);
            Robot {
                robot_id: i,
                x: sign * (0.1 + 0.2 * k),
                y: 0.3 - 0.25 * k,
                orientation: sign * 0.5 * (k + 1.0),
                vx: 0.05 * (k + 1.0),
                vy: -0.04 * (k + 1.0),
                vorientation: sign * 1.5 * (k + 1.0),
            }
        })
        .collect()
}

#[test]
fn rsoccer_environment() {
    let expected = Environment {
        step: 1234,
        frame: Some(Frame {
            ball: Some(Ball {
                x: 0.125,
                y: -0.2,
                z: 0.0213,
                vx: 0.5,
                vy: -0.25,
                vz: 0.75,
            }),
            robots_yellow: team(1.0),
            robots_blue: team(-1.0),
        }),
        field: Some(Field {
            width: 1.3,
            length: 1.5,
            goal_width: 0.4,
            goal_depth: 0.1,
            ..Field::default()
        }),
        goals_blue: 2,
        goals_yellow: 1,
    };
    check("fira_environment.bin", decode_environment, &expected);
}

#[test]
fn protoc_environment_with_the_whole_field() {
    let expected = Environment {
        step: 16,
        frame: Some(Frame {
            ball: Some(Ball {
                x: -0.375,
                y: 0.0625,
                z: 0.02,
                ..Ball::default()
            }),
            robots_yellow: vec![Robot {
                x: 0.7,
                orientation: 2.875,
                ..Robot::default()
            }],
            robots_blue: vec![Robot {
                x: -0.7,
                ..Robot::default()
            }],
        }),
        field: Some(Field {
            width: 1.3,
            length: 1.5,
            goal_width: 0.4,
            goal_depth: 0.1,
            center_radius: 0.2,
            penalty_width: 0.7,
            penalty_depth: 0.15,
            penalty_point: 0.35,
        }),
        goals_blue: 0,
        goals_yellow: 3,
    };
    check("fira_environment_field.bin", decode_environment, &expected);
}

#[test]
fn rsoccer_commands_for_both_teams() {
    let mut robot_commands = Vec::new();
    for yellow in [false, true] {
        for i in 0..3u32 {
            let k = f64::from(i);
            robot_commands.push(Command {
                id: i,
                yellowteam: yellow,
                wheel_left: 10.5 * (k + 1.0) * if yellow { -1.0 } else { 1.0 },
                wheel_right: -3.25 * (k + 1.0),
            });
        }
    }
    let expected = Packet {
        cmd: Some(Commands { robot_commands }),
        replace: None,
    };
    check("fira_packet_commands.bin", decode_packet, &expected);
}

#[test]
fn rsoccer_replacement() {
    let mut robots = Vec::new();
    for yellow in [false, true] {
        for i in 0..3u32 {
            let k = f64::from(i);
            robots.push(RobotReplacement {
                position: Some(Robot {
                    robot_id: i,
                    x: if yellow { 0.6 } else { -0.6 } + 0.01 * k,
                    y: 0.4 - 0.4 * k,
                    orientation: 90.0 * k - if yellow { 180.0 } else { 0.0 },
                    ..Robot::default()
                }),
                yellowteam: yellow,
                turnon: i != 2,
            });
        }
    }
    let expected = Packet {
        cmd: None,
        replace: Some(Replacement {
            ball: Some(BallReplacement {
                x: 0.1,
                y: -0.05,
                vx: 1.25,
                vy: -0.5,
            }),
            robots,
        }),
    };
    check("fira_packet_replacement.bin", decode_packet, &expected);
}

#[test]
fn rsoccer_yellow_command() {
    let expected = Packet {
        cmd: Some(Commands {
            robot_commands: vec![Command {
                id: 2,
                yellowteam: true,
                wheel_left: 20.0,
                wheel_right: -7.5,
            }],
        }),
        replace: None,
    };
    check("fira_packet_yellow.bin", decode_packet, &expected);
}

fn command(
    foul: Foul,
    color: Color,
    quadrant: Quadrant,
    timestamp: f64,
    half: Half,
) -> VssRefCommand {
    VssRefCommand {
        foul: foul as i32,
        teamcolor: color as i32,
        foul_quadrant: quadrant as i32,
        timestamp,
        game_half: half as i32,
    }
}

#[test]
fn protoc_referee_commands() {
    let halt = command(
        Foul::Halt,
        Color::None,
        Quadrant::NoQuadrant,
        151.75,
        Half::OvertimeSecondHalf,
    );
    check("vssref_command_halt.bin", decode_command, &halt);
    let free_ball = command(
        Foul::FreeBall,
        Color::Yellow,
        Quadrant::Quadrant3,
        42.25,
        Half::SecondHalf,
    );
    check("vssref_command_free_ball.bin", decode_command, &free_ball);
    let penalty = command(
        Foul::PenaltyKick,
        Color::Blue,
        Quadrant::NoQuadrant,
        0.5,
        Half::PenaltyShootouts,
    );
    check("vssref_command_penalty.bin", decode_command, &penalty);
    // The typed getters read the enums back.
    let got = decode_command(&golden("vssref_command_halt.bin")).unwrap();
    assert_eq!(
        (
            got.foul(),
            got.teamcolor(),
            got.foul_quadrant(),
            got.game_half()
        ),
        (
            Foul::Halt,
            Color::None,
            Quadrant::NoQuadrant,
            Half::OvertimeSecondHalf
        )
    );
}

#[test]
fn protoc_placement() {
    let robot = |robot_id, x, y, orientation| referee::Robot {
        robot_id,
        x,
        y,
        orientation,
    };
    let expected = VssRefPlacement {
        world: Some(referee::Frame {
            team_color: Color::Yellow as i32,
            robots: vec![
                robot(0, 0.7, 0.0, 180.0),
                robot(1, 0.35, -0.3, 90.0),
                robot(2, 0.2, 0.25, -45.5),
            ],
        }),
    };
    check("vssref_placement.bin", decode_placement, &expected);
}

#[test]
fn a_golden_datagram_cut_short() {
    // Cut inside a field: truncated. Cut between two fields: a valid shorter message.
    let bytes = golden("fira_packet_yellow.bin");
    let whole = decode_packet(&bytes).unwrap();
    for len in 0..bytes.len() {
        match decode_packet(&bytes[..len]) {
            Ok(prefix) => assert_ne!(prefix, whole, "{len} bytes"),
            Err(e) => assert!(
                matches!(e, hymas_league::WireError::Truncated { .. }),
                "{len}: {e}"
            ),
        }
    }
    // The outer length prefix covers everything, so only the empty prefix decodes.
    assert_eq!(decode_packet(&bytes[..0]).unwrap(), Packet::default());
    assert!(decode_packet(&bytes[..bytes.len() - 1]).is_err());
}

#[test]
fn rsoccer_ball_at_rest_has_its_height_and_hymas_writes_the_same_ball() {
    let expected = Environment {
        step: 16,
        frame: Some(Frame {
            ball: Some(Ball {
                z: 0.02135,
                ..Ball::default()
            }),
            ..Frame::default()
        }),
        ..Environment::default()
    };
    check(
        "fira_environment_ball_at_rest.bin",
        decode_environment,
        &expected,
    );
    // hymas's own frame at kick-off: the ball at rest on the centre spot, as the reference
    // writes it.
    let arena = support::arena(
        hymas_league::RefereeMode::Off,
        hymas_league::Replacements::Referee,
    );
    let ball = arena.environment().frame.unwrap().ball.unwrap();
    assert_eq!(ball, expected.frame.unwrap().ball.unwrap());
}
