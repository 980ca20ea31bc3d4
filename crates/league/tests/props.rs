//! Property tests: every message survives encoding and decoding; no bytes make a decoder
//! panic; the size limit and the finiteness check hold both ways.

use hymas_league::fira::{
    Ball, BallReplacement, Command, Commands, Environment, Field, Frame, Packet, Replacement,
    Robot, RobotReplacement,
};
use hymas_league::referee::{self, VssRefCommand, VssRefPlacement};
use hymas_league::{
    Datagram, MAX_DATAGRAM, WireError, decode, decode_command, decode_environment, decode_packet,
    decode_placement, encode,
};
use proptest::collection::vec;
use proptest::prelude::*;
use prost::Message;

fn finite() -> impl Strategy<Value = f64> {
    any::<f64>().prop_filter("finite", |v| v.is_finite())
}

prop_compose! {
    fn ball()(x in finite(), y in finite(), z in finite(), vx in finite(), vy in finite(),
              vz in finite()) -> Ball {
        Ball { x, y, z, vx, vy, vz }
    }
}

prop_compose! {
    fn robot()(robot_id in any::<u32>(), x in finite(), y in finite(), orientation in finite(),
               vx in finite(), vy in finite(), vorientation in finite()) -> Robot {
        Robot { robot_id, x, y, orientation, vx, vy, vorientation }
    }
}

prop_compose! {
    fn field()(d in proptest::array::uniform8(finite())) -> Field {
        let [width, length, goal_width, goal_depth, center_radius, penalty_width,
             penalty_depth, penalty_point] = d;
        Field { width, length, goal_width, goal_depth, center_radius, penalty_width,
                penalty_depth, penalty_point }
    }
}

prop_compose! {
    fn frame()(ball in proptest::option::of(ball()), robots_yellow in vec(robot(), 0..6),
               robots_blue in vec(robot(), 0..6)) -> Frame {
        Frame { ball, robots_yellow, robots_blue }
    }
}

prop_compose! {
    fn environment()(step in any::<u32>(), frame in proptest::option::of(frame()),
                     field in proptest::option::of(field()), goals_blue in any::<u32>(),
                     goals_yellow in any::<u32>()) -> Environment {
        Environment { step, frame, field, goals_blue, goals_yellow }
    }
}

prop_compose! {
    fn command()(id in any::<u32>(), yellowteam in any::<bool>(), wheel_left in finite(),
                 wheel_right in finite()) -> Command {
        Command { id, yellowteam, wheel_left, wheel_right }
    }
}

prop_compose! {
    fn robot_replacement()(position in proptest::option::of(robot()),
                           yellowteam in any::<bool>(), turnon in any::<bool>())
                           -> RobotReplacement {
        RobotReplacement { position, yellowteam, turnon }
    }
}

prop_compose! {
    fn ball_replacement()(x in finite(), y in finite(), vx in finite(), vy in finite())
                          -> BallReplacement {
        BallReplacement { x, y, vx, vy }
    }
}

prop_compose! {
    fn packet()(cmd in proptest::option::of(vec(command(), 0..12)),
                replace in proptest::option::of((proptest::option::of(ball_replacement()),
                                                 vec(robot_replacement(), 0..10))))
                -> Packet {
        Packet {
            cmd: cmd.map(|robot_commands| Commands { robot_commands }),
            replace: replace.map(|(ball, robots)| Replacement { ball, robots }),
        }
    }
}

prop_compose! {
    fn vssref_command()(foul in any::<i32>(), teamcolor in any::<i32>(),
                        foul_quadrant in any::<i32>(), timestamp in finite(),
                        game_half in any::<i32>()) -> VssRefCommand {
        VssRefCommand { foul, teamcolor, foul_quadrant, timestamp, game_half }
    }
}

prop_compose! {
    fn vssref_robot()(robot_id in any::<u32>(), x in finite(), y in finite(),
                      orientation in finite()) -> referee::Robot {
        referee::Robot { robot_id, x, y, orientation }
    }
}

prop_compose! {
    fn placement()(world in proptest::option::of((any::<i32>(), vec(vssref_robot(), 0..12))))
                   -> VssRefPlacement {
        VssRefPlacement {
            world: world.map(|(team_color, robots)| referee::Frame { team_color, robots }),
        }
    }
}

/// `msg` encodes when it fits and decodes back equal; it is refused as oversized when not.
fn round_trip<M: Datagram>(msg: &M) -> Result<(), TestCaseError> {
    match encode(msg) {
        Ok(bytes) => {
            prop_assert!(bytes.len() <= MAX_DATAGRAM);
            prop_assert_eq!(bytes.len(), msg.encoded_len());
            prop_assert_eq!(&decode::<M>(&bytes).unwrap(), msg);
        }
        Err(WireError::Oversized { len, .. }) => {
            prop_assert!(len > MAX_DATAGRAM);
            prop_assert_eq!(len, msg.encoded_len());
            // Whoever sends it anyway is refused at the other end.
            let raw = msg.encode_to_vec();
            let refused = matches!(decode::<M>(&raw), Err(WireError::Oversized { .. }));
            prop_assert!(refused);
        }
        Err(e) => prop_assert!(false, "a finite message refused: {}", e),
    }
    Ok(())
}

/// A message below the datagrams, through prost alone.
fn nested<M: Message + Default + PartialEq + std::fmt::Debug>(
    msg: &M,
) -> Result<(), TestCaseError> {
    prop_assert_eq!(&M::decode(msg.encode_to_vec().as_slice()).unwrap(), msg);
    Ok(())
}

proptest! {
    #[test]
    fn environments_round_trip(msg in environment()) {
        round_trip(&msg)?;
    }

    #[test]
    fn packets_round_trip(msg in packet()) {
        round_trip(&msg)?;
    }

    #[test]
    fn referee_commands_round_trip(msg in vssref_command()) {
        round_trip(&msg)?;
    }

    #[test]
    fn placements_round_trip(msg in placement()) {
        round_trip(&msg)?;
    }

    #[test]
    fn every_nested_message_round_trips(b in ball(), r in robot(), f in field(), fr in frame(),
                                        c in command(), rr in robot_replacement(),
                                        br in ball_replacement(), vr in vssref_robot()) {
        nested(&b)?;
        nested(&r)?;
        nested(&f)?;
        nested(&fr)?;
        nested(&c)?;
        nested(&Commands { robot_commands: vec![c.clone(), c] })?;
        nested(&rr)?;
        nested(&br)?;
        nested(&Replacement { ball: Some(br), robots: vec![rr] })?;
        nested(&vr)?;
        nested(&referee::Frame { team_color: 1, robots: vec![vr] })?;
    }

    #[test]
    fn arbitrary_bytes_never_panic(bytes in vec(any::<u8>(), 0..=MAX_DATAGRAM + 64)) {
        let oversized = bytes.len() > MAX_DATAGRAM;
        if let Ok(m) = decode_packet(&bytes) { round_trip(&m)?; }
        if let Ok(m) = decode_environment(&bytes) { round_trip(&m)?; }
        if let Ok(m) = decode_command(&bytes) { round_trip(&m)?; }
        if let Ok(m) = decode_placement(&bytes) { round_trip(&m)?; }
        if oversized {
            let refused = matches!(decode_packet(&bytes), Err(WireError::Oversized { .. }));
            prop_assert!(refused);
        }
    }

    #[test]
    fn datagrams_over_the_limit_are_refused_unread(len in MAX_DATAGRAM + 1..4 * MAX_DATAGRAM,
                                                   byte in any::<u8>()) {
        let bytes = vec![byte; len];
        for e in [
            decode_packet(&bytes).unwrap_err(),
            decode_environment(&bytes).unwrap_err(),
            decode_command(&bytes).unwrap_err(),
            decode_placement(&bytes).unwrap_err(),
        ] {
            let refused = matches!(e, WireError::Oversized { len: l, .. } if l == len);
            prop_assert!(refused, "{}", e);
        }
    }

    #[test]
    fn a_non_finite_wheel_speed_is_named(mut cmds in vec(command(), 1..8), pick in any::<usize>(),
                                         right in any::<bool>(),
                                         bad in prop_oneof![Just(f64::NAN),
                                                            Just(f64::INFINITY),
                                                            Just(f64::NEG_INFINITY)]) {
        let k = pick % cmds.len();
        let wheel = if right { &mut cmds[k].wheel_right } else { &mut cmds[k].wheel_left };
        *wheel = bad;
        let packet = Packet { cmd: Some(Commands { robot_commands: cmds }), replace: None };
        let side = if right { "right" } else { "left" };
        let path = format!("cmd.robot_commands[{k}].wheel_{side}");
        let raw = packet.encode_to_vec();
        prop_assert_eq!(
            decode_packet(&raw).unwrap_err(),
            WireError::NonFinite { kind: "fira_message.sim_to_ref.Packet", path: path.clone() }
        );
        let refused = matches!(encode(&packet), Err(WireError::NonFinite { path: p, .. }) if p == path);
        prop_assert!(refused);
    }
}
