//! Mutual TLS and the team's access control over real TLS on loopback: a peer without a
//! certificate of the team's authority opens no session, and a peer holding robot 2's
//! certificate cannot speak as the master or as robot 3, hold robot 3's token, answer as
//! robot 3 or ask its echo, or listen on the master's inbox; what it forges on its own keys
//! is dropped and counted. zenoh's refusals are tested by their effect: nothing arrives.

use crate::support;

use std::net::IpAddr;
use std::path::{Path, PathBuf};
use std::time::Duration;

use hymas_agents::message::{MasterToReasoning, Wire};
use hymas_agents::{AgentId, AgentKind, Message, Presence, Recipient, RobotId, Transport};
use hymas_net::certs::{self, Holder, IssueRequest};
use hymas_net::process::guard;
use hymas_net::{NetConfig, ZenohTransport, keys};
use support::{envelope, eventually, free_port, message_for, with_message};
use zenoh::Wait;

const MASTER: AgentId = AgentId::Master;
const R2: AgentId = AgentId::Reasoning(RobotId(2));
const R3: AgentId = AgentId::Reasoning(RobotId(3));

/// A team's authority in `dir/ca` and the certificates of `holders` in `dir/<name>`.
fn team_certificates(dir: &Path, team: &str, holders: &[(Holder, &str)]) -> Vec<PathBuf> {
    certs::init(&dir.join("ca"), team, 1, false).unwrap();
    holders
        .iter()
        .map(|&(holder, name)| issue(dir, team, holder, Vec::new(), name))
        .collect()
}

/// The certificate of `holder`, for `addresses` besides loopback's, issued by the
/// authority in `dir/ca` into `dir/<name>`.
fn issue(dir: &Path, team: &str, holder: Holder, addresses: Vec<IpAddr>, name: &str) -> PathBuf {
    let out = dir.join(name);
    certs::issue(&IssueRequest {
        ca: dir.join("ca"),
        team: team.into(),
        holder,
        addresses,
        names: Vec::new(),
        days: 1,
        out: out.clone(),
        force: false,
    })
    .unwrap();
    out
}

fn tls_session(tls: &Path, listen: Vec<String>, connect: Vec<String>) -> zenoh::Session {
    NetConfig {
        listen,
        connect,
        tls: Some(tls.to_path_buf()),
        ..NetConfig::default()
    }
    .open()
    .unwrap()
}

/// Sessions that have had time to connect (and be refused) see this many peers.
fn peers_after_a_while(session: &zenoh::Session) -> usize {
    std::thread::sleep(Duration::from_millis(1500));
    session.info().peers_zid().wait().count()
}

#[test]
fn without_a_certificate_of_the_team_no_session_opens() {
    let dir = tempfile::tempdir().unwrap();
    let paths = team_certificates(dir.path(), "blue", &[(Holder::Master, "master")]);
    // Robot 2's name, but signed by an authority of its own.
    let other = team_certificates(
        &dir.path().join("other"),
        "blue",
        &[(Holder::Robot(2), "r2")],
    );
    let address = format!("127.0.0.1:{}", free_port());
    let master = tls_session(&paths[0], vec![format!("tls/{address}")], Vec::new());
    let mut inbox = ZenohTransport::new(&master, "blue", &[MASTER]).unwrap();

    // Plain TCP to the TLS port, TLS with a foreign authority, TLS with no certificate.
    let plain = NetConfig {
        connect: vec![format!("tcp/{address}")],
        ..NetConfig::default()
    }
    .open()
    .unwrap();
    let foreign = tls_session(&other[0], Vec::new(), vec![format!("tls/{address}")]);
    let mut bare = zenoh::Config::default();
    for (key, value) in [
        ("mode", "\"peer\"".to_owned()),
        ("listen/endpoints", "[]".to_owned()),
        ("connect/endpoints", format!("[\"tls/{address}\"]")),
        ("scouting/multicast/enabled", "false".to_owned()),
        (
            "transport/link/tls/root_ca_certificate",
            format!("{:?}", paths[0].join(certs::CA_CERT).display().to_string()),
        ),
    ] {
        bare.insert_json5(key, &value).unwrap();
    }
    let bare = zenoh::open(bare).wait().unwrap();
    for rogue in [&plain, &foreign, &bare] {
        let key = keys::message_key("blue", Recipient::One(MASTER), R2);
        let _ = rogue
            .put(&key, envelope(R2, Recipient::One(MASTER), 0).encode())
            .wait();
    }
    for rogue in [&plain, &foreign, &bare] {
        assert_eq!(peers_after_a_while(rogue), 0, "a rogue opened a session");
    }
    assert_eq!(master.info().peers_zid().wait().count(), 0);
    let mut got = Vec::new();
    inbox.collect(MASTER, 0, &mut got);
    assert!(got.is_empty(), "{got:?}");
}

#[test]
fn a_master_whose_certificate_does_not_name_its_address_is_not_connected_to() {
    // 127.0.0.2 is loopback too, but only a certificate issued with `--san 127.0.0.2`
    // names it (every certificate names 127.0.0.1, ::1 and localhost).
    let dir = tempfile::tempdir().unwrap();
    let paths = team_certificates(
        dir.path(),
        "blue",
        &[(Holder::Master, "master"), (Holder::Robot(1), "r1")],
    );
    let second = vec!["127.0.0.2".parse().unwrap()];
    let named = issue(dir.path(), "blue", Holder::Master, second, "named");
    for (master, connects) in [(&paths[0], false), (&named, true)] {
        let address = format!("tls/127.0.0.2:{}", free_port());
        let _master = tls_session(master, vec![address.clone()], Vec::new());
        let robot = tls_session(&paths[1], Vec::new(), vec![address]);
        let peers = peers_after_a_while(&robot);
        assert_eq!(peers, usize::from(connects), "{}", master.display());
    }
}

#[test]
fn robot_2s_certificate_speaks_only_as_robot_2() {
    let dir = tempfile::tempdir().unwrap();
    let paths = team_certificates(
        dir.path(),
        "blue",
        &[
            (Holder::Master, "master"),
            (Holder::Robot(3), "r3"),
            (Holder::Robot(2), "r2"),
        ],
    );
    let address = format!("tls/127.0.0.1:{}", free_port());
    let master_session = tls_session(&paths[0], vec![address.clone()], Vec::new());
    let robot_session = tls_session(
        &paths[1],
        vec!["tls/127.0.0.1:0".into()],
        vec![address.clone()],
    );
    let rogue = tls_session(&paths[2], vec!["tls/127.0.0.1:0".into()], vec![address]);
    let mut master = ZenohTransport::new(&master_session, "blue", &[MASTER]).unwrap();
    let a3 = AgentId::Actuator(RobotId(3));
    let mut robot = ZenohTransport::new(&robot_session, "blue", &[R3, a3]).unwrap();
    let _names = guard::declare_names(&robot_session, "blue", &[R3], "blue/r3").unwrap();

    // What the rogue may not do: put as the master or as robot 3, hold robot 3's (or 4's)
    // token, answer as robot 3, listen on the master's inbox, delete.
    let r4 = AgentId::Reasoning(RobotId(4));
    let _tokens: Vec<_> = [r4, R3]
        .into_iter()
        .map(|agent| {
            rogue
                .liveliness()
                .declare_token(keys::token_key("blue", agent))
                .wait()
                .unwrap()
        })
        .collect();
    // Robot 3's echo, answered by robot 3 only (the master asks; robot 2 may not).
    let echo = keys::echo_key("blue", RobotId(3));
    let _echo = robot_session
        .declare_queryable(&echo)
        .callback(|q| {
            let _ = q.reply(q.key_expr().clone(), "robot 3").wait();
        })
        .wait()
        .unwrap();
    let _rogue_echo = rogue
        .declare_queryable(&echo)
        .callback(|q| {
            let _ = q.reply(q.key_expr().clone(), "the rogue").wait();
        })
        .wait()
        .unwrap();
    let _answer = rogue
        .declare_queryable(guard::who_key("blue", R3))
        .callback(|q| {
            let _ = q.reply(q.key_expr().clone(), "the rogue").wait();
        })
        .wait()
        .unwrap();
    let overheard = std::sync::Arc::new(std::sync::atomic::AtomicU64::new(0));
    let count = std::sync::Arc::clone(&overheard);
    let _ear = rogue
        .declare_subscriber("hymas/blue/to/master/**")
        // Not its own puts, which zenoh hands its own subscribers.
        .allowed_origin(zenoh::sample::Locality::Remote)
        .callback(move |_| {
            count.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        })
        .wait()
        .unwrap();
    let roles = Message::MasterToReasoning(MasterToReasoning::Roles {
        strategy: "forged".into(),
        roles: Vec::new(),
    });
    let broadcast = Recipient::Broadcast(AgentKind::Reasoning);
    let denied = [
        with_message(MASTER, broadcast, 0, roles.clone()),
        with_message(MASTER, Recipient::One(R3), 1, roles),
        envelope(R3, Recipient::One(MASTER), 2),
        envelope(R3, Recipient::One(AgentId::Actuator(RobotId(3))), 3),
    ];
    // What its own keys let through, but the payload belies: dropped as forged.
    let forged = [
        // Robot 2's key, robot 3 in the payload.
        (
            keys::message_key("blue", Recipient::One(MASTER), R2),
            envelope(R3, Recipient::One(MASTER), 4),
        ),
        // Robot 2's reasoning commanding robot 3's actuator.
        (
            keys::message_key("blue", Recipient::One(AgentId::Actuator(RobotId(3))), R2),
            envelope(R2, Recipient::One(AgentId::Actuator(RobotId(3))), 5),
        ),
        // Roles from robot 2, on its own broadcast key.
        (
            keys::message_key("blue", broadcast, R2),
            with_message(R2, broadcast, 6, message_for(MASTER, broadcast)),
        ),
    ];
    // Until the genuine message from robot 2 reaches the master and a forged one reaches
    // robot 3 (over the link gossip opens between the robots, which comes later), the
    // sessions are not all connected.
    let genuine = envelope(R2, Recipient::One(MASTER), 7);
    let genuine_key = keys::message_key("blue", Recipient::One(MASTER), R2);
    let (_, _) = eventually(|| {
        for e in &denied {
            let _ = rogue
                .put(keys::message_key("blue", e.to, e.from), e.encode())
                .wait();
        }
        for (key, e) in &forged {
            let _ = rogue.put(key, e.encode()).wait();
        }
        let _ = rogue.delete(&genuine_key).wait();
        let _ = rogue.put(&genuine_key, genuine.encode()).wait();
        std::thread::sleep(Duration::from_millis(50));
        let mut got = Vec::new();
        master.collect(MASTER, 0, &mut got);
        assert!(got.iter().all(|e| e.from == R2), "{got:?}");
        let robot_heard = robot.counts().forged >= 1;
        (got.iter().any(|e| e.sequence == 7) && robot_heard).then_some(())
    });
    // Robot 3 sends the master something the rogue would overhear.
    assert!(robot.submit_envelope(envelope(R3, Recipient::One(MASTER), 0)));
    let (_, _) = eventually(|| {
        let mut got = Vec::new();
        master.collect(MASTER, 0, &mut got);
        got.iter().any(|e| e.from == R3).then_some(())
    });
    std::thread::sleep(Duration::from_millis(200));
    for agent in [R3, a3] {
        let mut got = Vec::new();
        robot.collect(agent, 0, &mut got);
        assert!(got.is_empty(), "robot 3 took {got:?}");
    }
    assert_eq!(overheard.load(std::sync::atomic::Ordering::Relaxed), 0);
    let mut changes = Vec::new();
    master.presence(MASTER, &mut changes);
    let r4_alive = Presence {
        agent: r4,
        alive: true,
    };
    assert!(!changes.contains(&r4_alive), "{changes:?}");
    assert!(changes.contains(&Presence {
        agent: R3,
        alive: true
    }));
    let answers: Vec<String> = master_session
        .get(guard::who_key("blue", R3))
        .timeout(Duration::from_millis(500))
        .wait()
        .unwrap()
        .iter()
        .filter_map(|r| {
            r.result()
                .ok()
                .map(|s| s.payload().try_to_string().unwrap().into_owned())
        })
        .collect();
    assert!(
        answers.len() == 1 && answers[0].starts_with("blue/r3 (pid"),
        "{answers:?}"
    );
    let counts = master.counts();
    assert!(counts.forged >= 1 && counts.undecodable == 0, "{counts:?}");
    let r3_counts = robot.counts();
    assert!(r3_counts.forged >= 1, "{r3_counts:?}");
    let answers = |session: &zenoh::Session| -> Vec<String> {
        session
            .get(&echo)
            // Not the rogue's own queryable.
            .allowed_destination(zenoh::sample::Locality::Remote)
            .timeout(Duration::from_millis(500))
            .wait()
            .unwrap()
            .iter()
            .filter_map(|r| {
                r.result()
                    .ok()
                    .map(|s| s.payload().try_to_string().unwrap().into_owned())
            })
            .collect()
    };
    assert_eq!(answers(&master_session), ["robot 3"]);
    assert_eq!(
        answers(&rogue),
        Vec::<String>::new(),
        "robot 2 asked robot 3's echo"
    );
    // Robot 3 goes: the master sees it go, as the rogue's token of robot 3 was never let in.
    drop(robot);
    drop(_echo);
    robot_session.close().wait().unwrap();
    let (_, _) = eventually(|| {
        let mut changes = Vec::new();
        master.presence(MASTER, &mut changes);
        changes
            .contains(&Presence {
                agent: R3,
                alive: false,
            })
            .then_some(())
    });
}
