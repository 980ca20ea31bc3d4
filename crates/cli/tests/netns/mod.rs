//! The team across a real network: the world and the master on one host, the robots on
//! another (network namespaces joined by a veth pair), with 20 ms of delay each way (a
//! relay), 10% packet loss (iptables' `statistic` match) and a link cut for 2 s; the
//! team's links are mutual TLS, as by default, and one scenario plays a TLS team and then
//! an insecure one on the same hosts. These need root; under `CI=true` they fail rather
//! than skip without namespaces.

#![cfg(feature = "net")]

mod hosts;
mod relay;

use std::path::Path;
use std::time::{Duration, SystemTime};

use hosts::{FIELD_ADDR, TwoHosts, two_hosts_or_skip};
use hymas_net::launch::{
    Fault, FaultKind, Hosts, LaunchOptions, LaunchPorts, LaunchReport, launch,
};
use hymas_sim::Team;
use hymas_team::matches::TeamKind;
use relay::Relay;

const DELAY: Duration = Duration::from_millis(20);

fn unix_ms() -> f64 {
    SystemTime::now()
        .duration_since(SystemTime::UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64() * 1000.0)
}

fn fault(kind: FaultKind, robot: u8, at_s: f64) -> Fault {
    Fault {
        kind,
        team: Team::Blue,
        robot: Some(robot),
        at_s,
    }
}

/// A 3-a-side launch, hymas blue across the link over TLS, the simple team on the field's
/// host.
fn options(
    hosts: &TwoHosts,
    dir: &Path,
    seconds: f64,
    faults: Vec<Fault>,
    ports: LaunchPorts,
) -> LaunchOptions {
    LaunchOptions {
        program: env!("CARGO_BIN_EXE_hymas").into(),
        config: None,
        league: hymas_sim::League::Small,
        team_size: 3,
        seconds,
        seed: 1,
        blue: TeamKind::Hymas,
        yellow: TeamKind::Simple,
        split: false,
        faults,
        workdir: dir.to_path_buf(),
        hosts: Hosts {
            world: TwoHosts::exec_in(&hosts.field),
            robots: TwoHosts::exec_in(&hosts.robots),
            world_for_robots: Some(FIELD_ADDR),
        },
        ports: Some(ports),
        insecure: false,
    }
}

/// Every process that was not faulted ran to the end and wrote its report.
fn assert_alive_to_the_end(dir: &Path, names: &[&str]) {
    for name in names {
        let out = std::fs::read_to_string(dir.join(format!("{name}.out"))).unwrap_or_default();
        let err = std::fs::read_to_string(dir.join(format!("{name}.err"))).unwrap_or_default();
        let report: serde_json::Value = serde_json::from_str(&out)
            .unwrap_or_else(|e| panic!("{name} left no report ({e}): {out}{err}"));
        assert!(report.is_object(), "{name}: {out}");
    }
}

fn print(what: &str, report: &LaunchReport) {
    let json = serde_json::to_string_pretty(report).unwrap_or_default();
    eprintln!("{what}: {json}");
}

/// The scenarios one after another, in one test: each is a dozen processes on two cores,
/// and a test waiting for another's launch to end would hold a test thread idle meanwhile.
/// Every scenario runs, and the test names those that failed.
#[test]
fn across_two_hosts_each_scenario_holds() {
    let scenarios: [(&str, fn()); 3] = [
        (
            "with delay and loss, every process lives and faults are still seen",
            with_delay_and_loss_every_process_lives_and_faults_are_still_seen,
        ),
        (
            "after a link cut of 2 s, the robots rejoin within 5 s",
            after_a_link_cut_of_2_s_the_robots_rejoin_within_5_s,
        ),
        (
            "a TLS team plays across the link as an insecure one does",
            a_tls_team_plays_across_the_link_as_an_insecure_one_does,
        ),
    ];
    let failed: Vec<&str> = scenarios
        .into_iter()
        .filter(|(_, scenario)| std::panic::catch_unwind(scenario).is_err())
        .map(|(name, _)| name)
        .collect();
    assert!(
        failed.is_empty(),
        "failed (each one's panic is above): {failed:?}"
    );
}

fn with_delay_and_loss_every_process_lives_and_faults_are_still_seen() {
    let Some(hosts) = two_hosts_or_skip("loss") else {
        return;
    };
    let ports = LaunchPorts::pick().unwrap();
    let _relay = Relay::start(&hosts, &ports, DELAY).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let faults = vec![
        fault(FaultKind::Kill, 1, 10.0),
        fault(FaultKind::Stop, 2, 18.0),
    ];
    let seconds = 30.0;
    let stop = std::sync::atomic::AtomicBool::new(false);
    let options = options(&hosts, dir.path(), seconds, faults, ports);
    let report = std::thread::scope(|s| {
        let playing = s.spawn(|| launch(&options, &stop));
        // The loss from 3 s on, once every robot is connected: a connection attempt lost
        // again and again could keep a robot out for longer than the test.
        std::thread::sleep(Duration::from_secs(3));
        hosts.lose(0.10).unwrap();
        playing.join().unwrap().unwrap()
    });
    print("20 ms delay, 10% loss", &report);
    let trips = report.round_trip_ms;
    // Each way through the relay: at least twice its delay.
    assert!(trips.samples > 50, "{trips:?}");
    assert!(trips.p50.unwrap() >= 2.0 * 20.0, "{trips:?}");
    let kill = &report.kills[0];
    let detect = kill.detect_ms.unwrap_or_else(|| panic!("{kill:?}"));
    assert!(detect < 500.0, "{kill:?}");
    let hung = report.stops[0]
        .detect_ms
        .unwrap_or_else(|| panic!("{:?}", report.stops));
    // Not before the timeout; later by the retransmission of heartbeats sent before the
    // hang, which the master hears late.
    assert!((450.0..=1500.0).contains(&hung), "{:?}", report.stops);
    assert_eq!(report.processes_left, 0);
    assert_alive_to_the_end(
        dir.path(),
        &["world", "blue-master", "blue-r0", "yellow-simple"],
    );
    // A robot lost for a late heartbeat, alive all along, is taken back.
    for loss in report
        .losses
        .iter()
        .filter(|l| l.reason.starts_with("no heartbeat"))
    {
        if loss.robot.to_string() != "blue:2" {
            assert!(loss.back_after_ms.is_some(), "{loss:?}");
        }
    }
    let per_minute = report.false_losses as f64 * 60.0 / report.seconds;
    eprintln!("false losses per minute: {per_minute:.1}");
}

fn after_a_link_cut_of_2_s_the_robots_rejoin_within_5_s() {
    let Some(hosts) = two_hosts_or_skip("cut") else {
        return;
    };
    let ports = LaunchPorts::pick().unwrap();
    let _relay = Relay::start(&hosts, &ports, DELAY).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let options = options(&hosts, dir.path(), 16.0, Vec::new(), ports);
    let stop = std::sync::atomic::AtomicBool::new(false);
    let (report, cut_ms, restored_ms) = std::thread::scope(|s| {
        let playing = s.spawn(|| launch(&options, &stop));
        std::thread::sleep(Duration::from_secs(6));
        hosts.cut(true).unwrap();
        let cut_ms = unix_ms();
        std::thread::sleep(Duration::from_secs(2));
        hosts.cut(false).unwrap();
        let restored_ms = unix_ms();
        (playing.join().unwrap().unwrap(), cut_ms, restored_ms)
    });
    print("link cut for 2 s", &report);
    for robot in 0..3 {
        let name = format!("blue:{robot}");
        let loss = report
            .losses
            .iter()
            .find(|l| l.robot.to_string() == name)
            .unwrap_or_else(|| panic!("{name} was never lost: {:?}", report.losses));
        let lost_ms = report.started_unix_ms + loss.at_s * 1000.0;
        assert!(lost_ms >= cut_ms, "{loss:?} before the cut");
        let back_ms = lost_ms + loss.back_after_ms.unwrap_or_else(|| panic!("{loss:?}"));
        assert!(
            back_ms >= restored_ms - 20.0,
            "{loss:?} back before the link was"
        );
        let rejoin = back_ms - restored_ms;
        eprintln!(
            "{name}: lost {:.0} ms into the cut, back {rejoin:.0} ms after the link",
            lost_ms - cut_ms
        );
        assert!(rejoin < 5000.0, "{loss:?}");
    }
    assert_eq!(report.processes_left, 0);
    assert_alive_to_the_end(
        dir.path(),
        &["world", "blue-master", "blue-r0", "blue-r1", "blue-r2"],
    );
}

fn a_tls_team_plays_across_the_link_as_an_insecure_one_does() {
    let Some(hosts) = two_hosts_or_skip("tls") else {
        return;
    };
    let mut runs = Vec::new();
    // One after the other on the same hosts, the relay passing bytes on at once.
    for insecure in [false, true] {
        let ports = LaunchPorts::pick().unwrap();
        let _relay = Relay::start(&hosts, &ports, Duration::ZERO).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let faults = vec![fault(FaultKind::Kill, 1, 8.0)];
        let options = LaunchOptions {
            insecure,
            ..options(&hosts, dir.path(), 14.0, faults, ports)
        };
        let report = launch(&options, &std::sync::atomic::AtomicBool::new(false)).unwrap();
        let links = if insecure { "insecure" } else { "tls" };
        print(links, &report);
        assert!(
            std::fs::read_to_string(dir.path().join("blue-r0.err"))
                .unwrap_or_default()
                .contains("--insecure")
                == insecure
        );
        runs.push((links, report));
    }
    for (links, report) in &runs {
        let trips = report.round_trip_ms;
        let detect = report.kills[0].detect_ms;
        eprintln!(
            "{links}: round trip p50 {:?} ms, p99 {:?} ms ({} samples); killed robot lost after \
             {detect:?} ms; {} false losses",
            trips.p50, trips.p99, trips.samples, report.false_losses
        );
        assert!(trips.samples > 50, "{links}: {trips:?}");
        assert!(
            detect.is_some_and(|ms| ms < 100.0),
            "{links}: {:?}",
            report.kills
        );
        assert_eq!(report.processes_left, 0);
    }
}
