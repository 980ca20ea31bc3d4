//! The zenoh transport over real TCP on loopback: two sessions (as two processes would
//! have), messages to one agent and broadcasts, presence as tokens come and go, and bad
//! endpoints refused with the endpoint named.

use crate::support;

use std::time::Duration;

use hymas_agents::{AgentId, AgentKind, Presence, Recipient, RobotId, Transport};
use hymas_net::{NetConfig, ZenohTransport};
use support::{envelope, eventually, free_port};

/// A master's session listening on a port of its own, and a robot's connecting to it.
fn two_sessions() -> (zenoh::Session, zenoh::Session) {
    let endpoint = format!("tcp/127.0.0.1:{}", free_port());
    let master = NetConfig {
        listen: vec![endpoint.clone()],
        ..NetConfig::default()
    }
    .open()
    .unwrap();
    let robot = NetConfig {
        connect: vec![endpoint],
        ..NetConfig::default()
    }
    .open()
    .unwrap();
    (master, robot)
}

#[test]
fn messages_reach_their_agents_and_broadcasts_skip_their_sender() {
    let (a, b) = two_sessions();
    let r1 = AgentId::Reasoning(RobotId(1));
    let r2 = AgentId::Reasoning(RobotId(2));
    let mut master = ZenohTransport::new(&a, "t1", &[AgentId::Master]).unwrap();
    let mut robots = ZenohTransport::new(&b, "t1", &[r1, r2]).unwrap();
    // The robots' subscriptions must have reached the master's session: retry until then.
    let (inbox, _) = eventually(|| {
        assert!(master.submit_envelope(envelope(AgentId::Master, Recipient::One(r1), 0)));
        let mut inbox = Vec::new();
        std::thread::sleep(Duration::from_millis(20));
        robots.collect(r1, 0, &mut inbox);
        (!inbox.is_empty()).then_some(inbox)
    });
    assert_eq!(inbox[0].from, AgentId::Master);
    let mut other = Vec::new();
    robots.collect(r2, 0, &mut other);
    assert!(other.is_empty(), "r2 got r1's message: {other:?}");

    let broadcast = Recipient::Broadcast(AgentKind::Reasoning);
    assert!(robots.submit_envelope(envelope(r1, broadcast, 7)));
    let (got, _) = eventually(|| {
        let mut inbox = Vec::new();
        robots.collect(r2, 0, &mut inbox);
        inbox.pop()
    });
    assert_eq!((got.from, got.sequence), (r1, 7));
    std::thread::sleep(Duration::from_millis(50));
    let mut own = Vec::new();
    robots.collect(r1, 0, &mut own);
    assert!(
        own.iter().all(|e| e.sequence != 7),
        "the sender got its broadcast"
    );
    let mut masters = Vec::new();
    master.collect(AgentId::Master, 0, &mut masters);
    assert!(
        masters.is_empty(),
        "a reasoning broadcast reached the master"
    );
    assert!(robots.counts().sent >= 1 && robots.counts().undecodable == 0);
}

#[test]
fn tokens_appear_and_vanish_as_presence() {
    let (a, b) = two_sessions();
    let r1 = AgentId::Reasoning(RobotId(1));
    let mut master = ZenohTransport::new(&a, "t2", &[AgentId::Master]).unwrap();
    let robots = ZenohTransport::new(&b, "t2", &[r1]).unwrap();
    let alive = Presence {
        agent: r1,
        alive: true,
    };
    let (seen, _) = eventually(|| {
        let mut out = Vec::new();
        master.presence(AgentId::Master, &mut out);
        out.into_iter().find(|p| *p == alive)
    });
    assert_eq!(seen, alive);
    // The robot's session ends (as its process would): its token vanishes.
    drop(robots);
    drop(b);
    let gone = Presence {
        agent: r1,
        alive: false,
    };
    let (_, after) = eventually(|| {
        let mut out = Vec::new();
        master.presence(AgentId::Master, &mut out);
        out.into_iter().find(|p| *p == gone)
    });
    assert!(after < Duration::from_millis(500), "{after:?}");
}

#[test]
fn bad_endpoints_and_team_names_are_refused_with_their_names() {
    let bad = NetConfig {
        connect: vec!["udp/127.0.0.1:7447".into()],
        ..NetConfig::default()
    };
    let e = bad.open().unwrap_err().to_string();
    assert!(
        e.contains("udp/127.0.0.1:7447") && e.contains("tcp/HOST:PORT"),
        "{e}"
    );
    let no_port = NetConfig {
        listen: vec!["tcp/127.0.0.1".into()],
        ..NetConfig::default()
    };
    assert!(
        no_port
            .open()
            .unwrap_err()
            .to_string()
            .contains("tcp/127.0.0.1")
    );
    let session = NetConfig::default().open().unwrap();
    let e = ZenohTransport::new(&session, "blue/x", &[AgentId::Master])
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("blue/x"), "{e}");
}
