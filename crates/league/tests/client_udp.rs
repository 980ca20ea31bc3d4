//! The league client (`hymas play`) against datagrams sent by this test on loopback
//! multicast, on ports of its own.

use std::net::{Ipv4Addr, SocketAddr, SocketAddrV4};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

use hymas_league::fira::Environment;
use hymas_league::referee::{Foul, VssRefCommand};
use hymas_league::{ClientEndpoints, FIRASIM_WHEEL_RADIUS, PlayOptions, encode, play, sender};
use hymas_sim::{League, Side, SimConfig, Team};
use hymas_team::matches::{MatchSetup, RemoteTeam, TeamKind, ValidTeamConfig};
use hymas_team::shooting::GeometricShot;

#[test]
fn a_foul_the_client_does_not_know_is_dropped_and_not_counted_as_a_call() {
    let base = 29620;
    let endpoints = ClientEndpoints {
        vision: SocketAddrV4::new(Ipv4Addr::new(224, 0, 0, 1), base),
        commands: SocketAddr::from((Ipv4Addr::LOCALHOST, base + 1)),
        referee: SocketAddrV4::new(Ipv4Addr::new(224, 5, 23, 2), base + 2),
        placements: SocketAddrV4::new(Ipv4Addr::new(224, 5, 23, 2), base + 3),
        interface: Ipv4Addr::LOCALHOST,
    };
    let options = PlayOptions {
        colour: Team::Blue,
        endpoints: endpoints.clone(),
        seconds: None,
        wheel_radius: FIRASIM_WHEEL_RADIUS,
        silence: Duration::from_millis(700),
    };
    let client = std::thread::spawn(move || {
        let mut setup = MatchSetup::new(League::Small, 3, 1);
        setup.blue = TeamKind::Simple;
        let mut team = RemoteTeam::new(
            &SimConfig::default(),
            &ValidTeamConfig::default(),
            &setup,
            Team::Blue,
            Side::Left,
            Arc::new(GeometricShot),
        )
        .unwrap();
        play(&mut team, &options, &AtomicBool::new(false)).unwrap()
    });
    std::thread::sleep(Duration::from_millis(300));
    let out = sender(Ipv4Addr::LOCALHOST).unwrap();
    let call = |foul: i32| VssRefCommand {
        foul,
        ..VssRefCommand::default()
    };
    for foul in [99, Foul::GameOn as i32] {
        out.send_to(&encode(&call(foul)).unwrap(), endpoints.referee)
            .unwrap();
    }
    std::thread::sleep(Duration::from_millis(100));
    let frame = Environment {
        step: 1,
        ..Environment::default()
    };
    out.send_to(&encode(&frame).unwrap(), endpoints.vision)
        .unwrap();
    let report = client.join().unwrap();
    assert_eq!(report.frames, 1, "the frame came through");
    assert_eq!(
        (report.referee_calls, report.dropped),
        (1, 1),
        "GAME_ON is a call; foul 99 is dropped, and only dropped"
    );
}
