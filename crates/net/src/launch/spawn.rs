//! Starting, faulting and stopping the processes of a launched match.

use std::io::Write;
use std::net::{Ipv4Addr, TcpListener, UdpSocket};
use std::os::unix::process::CommandExt;
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant, SystemTime};

use hymas_sim::{League, Team};
use hymas_team::matches::TeamKind;
use nix::sys::signal::{Signal, kill, killpg};
use nix::unistd::Pid;

use crate::certs::{self, Holder, IssueRequest, MAX_ROBOT};
use crate::error::{NetError, Result};
use crate::launch::faults::{Fault, FaultKind, check_faults, check_workdir};
use crate::launch::report::{Ending, LaunchReport, ProcessUsage, Timeline, build_report};
use crate::process::unix_ms;

/// What `hymas launch` runs.
#[derive(Debug, Clone)]
pub struct LaunchOptions {
    /// The `hymas` program to start the processes with.
    pub program: PathBuf,
    /// `--config FILE` for every process, if any.
    pub config: Option<PathBuf>,
    /// The field.
    pub league: League,
    /// Robots a side.
    pub team_size: usize,
    /// Wall seconds to play.
    pub seconds: f64,
    /// The world's seed.
    pub seed: u64,
    /// Who plays blue and yellow.
    pub blue: TeamKind,
    /// Who plays yellow.
    pub yellow: TeamKind,
    /// One process per agent rather than per robot.
    pub split: bool,
    /// The faults, in any order.
    pub faults: Vec<Fault>,
    /// Where the events files go (kept for a look afterwards).
    pub workdir: PathBuf,
    /// Where the processes run (all on this host unless told).
    pub hosts: Hosts,
    /// The ports to use (free ones when not given).
    pub ports: Option<LaunchPorts>,
    /// Plain TCP between the agents, open to any process that reaches them; otherwise
    /// (the default) each team gets a fresh authority and certificates for this launch,
    /// and every link is mutual TLS under the team's access control.
    pub insecure: bool,
}

/// Where the processes of a launch run: by default all on this host. A test of a real
/// network puts the robots on a host of their own (a network namespace) by a command
/// prefix, and gives the address at which they reach the world's host.
#[derive(Debug, Clone, Default)]
pub struct Hosts {
    /// A command prefix for the world, the masters and the simple teams, like
    /// `["ip", "netns", "exec", "field"]` (empty: run as is).
    pub world: Vec<String>,
    /// A command prefix for the robots' processes.
    pub robots: Vec<String>,
    /// The world's host as the robots reach it, on the same port numbers as on its
    /// loopback: their master's endpoint and the command port (none: loopback). Vision
    /// reaches them on their own loopback, at the same group and port.
    pub world_for_robots: Option<Ipv4Addr>,
}

/// The ports of one launch: UDP vision, commands, referee and placements; TCP the
/// masters' (blue, yellow).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LaunchPorts {
    /// Vision multicast (group 224.0.0.1).
    pub vision: u16,
    /// The world's command port.
    pub commands: u16,
    /// Referee multicast (group 224.5.23.2).
    pub referee: u16,
    /// The referee's placements.
    pub placements: u16,
    /// The masters' zenoh ports, blue then yellow.
    pub masters: [u16; 2],
}

fn free_udp_port() -> Result<u16> {
    Ok(UdpSocket::bind("127.0.0.1:0")?.local_addr()?.port())
}

fn free_tcp_port() -> Result<u16> {
    Ok(TcpListener::bind("127.0.0.1:0")?.local_addr()?.port())
}

impl LaunchPorts {
    /// Ports free on this host now.
    ///
    /// # Errors
    ///
    /// No socket could be bound.
    pub fn pick() -> Result<Self> {
        Ok(Self {
            vision: free_udp_port()?,
            commands: free_udp_port()?,
            referee: free_udp_port()?,
            placements: free_udp_port()?,
            masters: [free_tcp_port()?, free_tcp_port()?],
        })
    }

    /// Team `team`'s master's endpoint at `host`, in `scheme` (`tcp` or `tls`).
    pub fn master(&self, team: Team, host: Ipv4Addr, scheme: &str) -> String {
        let port = self.masters[usize::from(team == Team::Yellow)];
        format!("{scheme}/{host}:{port}")
    }
}

/// A process the launcher started.
pub(crate) struct Started {
    /// Like `world`, `blue/master`, `blue/r2`, `blue/r2/reasoning`.
    pub name: String,
    pub child: Child,
    pub stopped: bool,
    /// Whether the launcher signalled it (a death by its signal is the fault asked for).
    pub faulted: bool,
    /// When it was started.
    pub started: Instant,
    /// Which robot it plays, if any.
    pub robot: Option<(Team, u8)>,
}

/// The launcher's processes, all in one process group.
pub(crate) struct Launcher<'a> {
    options: &'a LaunchOptions,
    ports: LaunchPorts,
    group: Option<Pid>,
    pub processes: Vec<Started>,
    epoch_ms: u64,
    restarts: u32,
}

impl<'a> Launcher<'a> {
    /// The command of a process named `name`, its output in the work folder.
    fn command(&self, name: &str, args: &[String], on_robots_host: bool) -> Result<Command> {
        let hosts = &self.options.hosts;
        let prefix = if on_robots_host {
            &hosts.robots
        } else {
            &hosts.world
        };
        let mut command = match prefix.split_first() {
            Some((first, rest)) => {
                let mut command = Command::new(first);
                command.args(rest).arg(&self.options.program);
                command
            }
            None => Command::new(&self.options.program),
        };
        if let Some(config) = &self.options.config {
            command.arg("--config").arg(config);
        }
        let file = |ext: &str| {
            let path = self.output_file(name, ext);
            std::fs::File::create(&path)
                .map_err(|e| std::io::Error::new(e.kind(), format!("{}: {e}", path.display())))
        };
        command
            .args(args)
            .stdin(Stdio::null())
            .stdout(file("out")?)
            .stderr(file("err")?)
            // zenoh's runtimes: one thread each, so a dozen processes share two cores.
            .env(
                "ZENOH_RUNTIME",
                "(app: (worker_threads: 1), acc: (worker_threads: 1), tx: (worker_threads: 1), \
                 rx: (worker_threads: 1), net: (worker_threads: 1))",
            );
        command.process_group(self.group.map_or(0, Pid::as_raw));
        Ok(command)
    }

    /// Where process `name`'s `ext` file goes (`jsonl` events, `out`, `err`).
    fn output_file(&self, name: &str, ext: &str) -> PathBuf {
        self.options
            .workdir
            .join(format!("{}.{ext}", name.replace('/', "-")))
    }

    fn spawn(&mut self, name: String, args: Vec<String>, robot: Option<(Team, u8)>) -> Result<()> {
        let child = self
            .command(&name, &args, robot.is_some())?
            .spawn()
            .map_err(|e| {
                NetError::Io(std::io::Error::new(
                    e.kind(),
                    format!("cannot start {}: {e}", self.options.program.display()),
                ))
            })?;
        if self.group.is_none() {
            self.group = Some(Pid::from_raw(child.id() as i32));
        }
        // `processes.txt`: every process started, as `pid name`, for a look from outside.
        let mut list = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(self.options.workdir.join("processes.txt"))?;
        writeln!(list, "{} {name}", child.id())?;
        self.processes.push(Started {
            name,
            child,
            stopped: false,
            faulted: false,
            started: Instant::now(),
            robot,
        });
        Ok(())
    }

    /// The world's host as a process reaches it.
    fn world_host(&self, on_robots_host: bool) -> Ipv4Addr {
        match self.options.hosts.world_for_robots {
            Some(address) if on_robots_host => address,
            _ => Ipv4Addr::LOCALHOST,
        }
    }

    fn camera_args(&self, on_robots_host: bool) -> Vec<String> {
        let p = &self.ports;
        vec![
            "--vision".into(),
            format!("224.0.0.1:{}", p.vision),
            "--commands".into(),
            format!("{}:{}", self.world_host(on_robots_host), p.commands),
            "--league".into(),
            self.options.league.to_string(),
            "--team-size".into(),
            self.options.team_size.to_string(),
            "--parent-pid".into(),
            std::process::id().to_string(),
        ]
    }

    fn referee_args(&self) -> Vec<String> {
        vec![
            "--referee-addr".into(),
            format!("224.5.23.2:{}", self.ports.referee),
            "--placements-addr".into(),
            format!("224.5.23.2:{}", self.ports.placements),
        ]
    }

    fn minutes(&self) -> String {
        // The match outlasts the launch a little, so the world is stopped, not finished.
        format!("{}", self.options.seconds / 60.0 + 0.5)
    }

    fn start_world(&mut self) -> Result<()> {
        let mut args: Vec<String> = ["sim", "serve", "--mode", "realtime", "--json"]
            .map(String::from)
            .into();
        args.extend(["--seed".into(), self.options.seed.to_string()]);
        args.extend(["--minutes".into(), self.minutes()]);
        args.extend(self.camera_args(false));
        args.extend(self.referee_args());
        self.spawn("world".into(), args, None)
    }

    fn start_simple(&mut self, team: Team) -> Result<()> {
        let mut args: Vec<String> = ["play", "--team", "simple", "--json"]
            .map(String::from)
            .into();
        args.extend(["--color".into(), team.to_string()]);
        args.extend(["--minutes".into(), self.minutes()]);
        args.extend(self.camera_args(false));
        args.extend(self.referee_args());
        self.spawn(format!("{team}/simple"), args, None)
    }

    fn agent_args(&self, team: Team, name: &str, on_robots_host: bool) -> Vec<String> {
        let mut args = self.camera_args(on_robots_host);
        args.extend([
            "--color".into(),
            team.to_string(),
            "--minutes".into(),
            self.minutes(),
            "--epoch-ms".into(),
            self.epoch_ms.to_string(),
            "--events".into(),
            self.output_file(name, "jsonl").display().to_string(),
            "--json".into(),
        ]);
        args
    }

    /// Robot `number` of `team`: one process, or two when split; `candidate` asks to join.
    fn start_robot(&mut self, team: Team, number: u8, candidate: bool) -> Result<()> {
        let parts: &[Option<&str>] = if self.options.split {
            &[Some("reasoning"), Some("actuator")]
        } else {
            &[None]
        };
        for only in parts {
            let mut name = format!("{team}/r{number}");
            if let Some(only) = only {
                name = format!("{name}/{only}");
            }
            if candidate {
                self.restarts += 1;
                name = format!("{name}#{}", self.restarts);
            }
            let mut args: Vec<String> = vec!["agent".into(), "robot".into()];
            args.extend(["--id".into(), number.to_string()]);
            args.extend([
                "--connect".into(),
                self.ports
                    .master(team, self.world_host(true), self.scheme()),
            ]);
            if let Some(only) = only {
                args.extend(["--only".into(), (*only).to_owned()]);
            }
            if candidate {
                args.push("--candidate".into());
            }
            args.extend(self.security_args(team, Holder::Robot(number)));
            args.extend(self.agent_args(team, &name, true));
            self.spawn(name, args, Some((team, number)))?;
        }
        Ok(())
    }

    fn start_master(&mut self, team: Team) -> Result<()> {
        let mut name = format!("{team}/master");
        if self.processes.iter().any(|p| p.name.starts_with(&name)) {
            self.restarts += 1;
            name = format!("{name}#{}", self.restarts);
        }
        let mut args: Vec<String> = vec!["agent".into(), "master".into()];
        args.extend([
            "--listen".into(),
            self.ports.master(team, Ipv4Addr::LOCALHOST, self.scheme()),
        ]);
        args.extend(self.security_args(team, Holder::Master));
        args.extend(self.agent_args(team, &name, false));
        self.spawn(name, args, None)
    }

    fn scheme(&self) -> &'static str {
        if self.options.insecure { "tcp" } else { "tls" }
    }

    /// Where the certificates of `holder` of `team` are, for this launch.
    fn certs_dir(&self, team: Team, holder: Holder) -> PathBuf {
        self.options
            .workdir
            .join("certs")
            .join(team.to_string())
            .join(holder.name())
    }

    fn security_args(&self, team: Team, holder: Holder) -> Vec<String> {
        if self.options.insecure {
            return vec!["--insecure".into()];
        }
        let dir = self.certs_dir(team, holder);
        vec!["--tls".into(), dir.display().to_string()]
    }

    /// A fresh authority for `team` and a certificate for its master and each robot that
    /// can play (a restart or a join reuses its robot's): the master's names the address
    /// the robots reach it at too.
    fn make_certificates(&self, team: Team) -> Result<()> {
        let name = team.to_string();
        let ca = self.certs_dir(team, Holder::Authority);
        certs::init(&ca, &name, 2, false)?;
        let holders = std::iter::once(Holder::Master).chain((0..=MAX_ROBOT).map(Holder::Robot));
        for holder in holders {
            let addresses = match (holder, self.options.hosts.world_for_robots) {
                (Holder::Master, Some(address)) => vec![address.into()],
                _ => Vec::new(),
            };
            certs::issue(&IssueRequest {
                ca: ca.clone(),
                team: name.clone(),
                holder,
                addresses,
                names: Vec::new(),
                days: 2,
                out: self.certs_dir(team, holder),
                force: false,
            })?;
        }
        Ok(())
    }

    /// Sends `signal` to every live process of robot `number` of `team` (or of its master).
    fn signal(&mut self, team: Team, robot: Option<u8>, signal: Signal) {
        let prefix = format!("{team}/master");
        for p in &mut self.processes {
            let ours = match robot {
                Some(n) => p.robot == Some((team, n)),
                None => p.name.starts_with(&prefix),
            };
            if ours && p.child.try_wait().ok().flatten().is_none() {
                let _ = kill(Pid::from_raw(p.child.id() as i32), signal);
                p.stopped = signal == Signal::SIGSTOP;
                p.faulted = true;
            }
        }
    }

    fn inject(&mut self, fault: &Fault) -> Result<()> {
        match fault.kind {
            FaultKind::Kill => self.signal(fault.team, fault.robot, Signal::SIGKILL),
            FaultKind::Stop => self.signal(fault.team, fault.robot, Signal::SIGSTOP),
            FaultKind::KillMaster => self.signal(fault.team, None, Signal::SIGKILL),
            FaultKind::Restart => {
                let number = fault.robot.unwrap_or_default();
                self.signal(fault.team, Some(number), Signal::SIGKILL);
                self.start_robot(fault.team, number, true)?;
            }
            FaultKind::RestartMaster => {
                self.signal(fault.team, None, Signal::SIGKILL);
                self.start_master(fault.team)?;
            }
        }
        Ok(())
    }

    /// The first process that failed or died by a signal the launcher did not send, with
    /// the last line of its standard error.
    fn failed(&mut self) -> Option<NetError> {
        for k in 0..self.processes.len() {
            let p = &mut self.processes[k];
            let Ok(Some(status)) = p.child.try_wait() else {
                continue;
            };
            let signal = std::os::unix::process::ExitStatusExt::signal(&status);
            if status.success() || (signal.is_some() && p.faulted) {
                continue;
            }
            let status = match signal.map(Signal::try_from) {
                Some(Ok(signal)) => format!("killed by {signal}, which the launch did not send"),
                _ => status.to_string(),
            };
            let name = p.name.clone();
            let stderr =
                std::fs::read_to_string(self.output_file(&name, "err")).unwrap_or_default();
            return Some(NetError::ProcessFailed {
                name,
                status,
                stderr: stderr
                    .lines()
                    .last()
                    .unwrap_or("nothing on stderr")
                    .to_owned(),
            });
        }
        None
    }

    /// Memory and CPU of every process still running, from /proc.
    fn usage(&mut self) -> Vec<ProcessUsage> {
        let ticks = nix::unistd::sysconf(nix::unistd::SysconfVar::CLK_TCK)
            .ok()
            .flatten()
            .map_or(100.0, |t| t as f64);
        let mut out = Vec::new();
        for p in &mut self.processes {
            if p.child.try_wait().ok().flatten().is_some() {
                continue;
            }
            let pid = p.child.id();
            let status = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap_or_default();
            let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).unwrap_or_default();
            let Some(usage) = proc_usage(&status, &stat, ticks, p.started.elapsed()) else {
                continue;
            };
            out.push(ProcessUsage {
                process: p.name.clone(),
                peak_rss_mib: usage.0,
                cpu_percent: usage.1,
            });
        }
        out
    }

    /// SIGINT to every process (stopped ones continued first), then SIGKILL to what is
    /// left after `grace`; the number of processes of the group still there after that.
    fn stop_all(&mut self, grace: Duration) -> usize {
        for p in &mut self.processes {
            let pid = Pid::from_raw(p.child.id() as i32);
            if p.stopped {
                let _ = kill(pid, Signal::SIGCONT);
            }
            let _ = kill(pid, Signal::SIGINT);
        }
        let end = Instant::now() + grace;
        while Instant::now() < end
            && self
                .processes
                .iter_mut()
                .any(|p| p.child.try_wait().ok().flatten().is_none())
        {
            std::thread::sleep(Duration::from_millis(20));
        }
        if let Some(group) = self.group {
            let _ = killpg(group, Signal::SIGKILL);
        }
        for p in &mut self.processes {
            let _ = p.child.wait();
        }
        // Anything of the group still there (a grandchild, say) answers signal 0.
        self.group
            .map_or(0, |g| usize::from(killpg(g, None).is_ok()))
    }
}

impl Drop for Launcher<'_> {
    fn drop(&mut self) {
        if let Some(group) = self.group {
            let _ = killpg(group, Signal::SIGKILL);
        }
    }
}

/// Plays the launch to its end (or to `stop`), then stops every process.
///
/// # Errors
///
/// A process that cannot be started, a world that does not report.
pub fn launch(options: &LaunchOptions, stop: &AtomicBool) -> Result<LaunchReport> {
    check_workdir(&options.workdir)?;
    let teams = [options.blue, options.yellow];
    check_faults(&options.faults, teams, options.team_size, options.seconds)?;
    let epoch_ms = SystemTime::now()
        .duration_since(SystemTime::UNIX_EPOCH)
        .map_or(0, |d| d.as_millis() as u64);
    let mut launcher = Launcher {
        options,
        ports: match options.ports {
            Some(ports) => ports,
            None => LaunchPorts::pick()?,
        },
        group: None,
        processes: Vec::new(),
        epoch_ms,
        restarts: 0,
    };
    launcher.start_world()?;
    for (team, kind) in [(Team::Blue, options.blue), (Team::Yellow, options.yellow)] {
        match kind {
            TeamKind::Simple => launcher.start_simple(team)?,
            TeamKind::External => {
                return Err(NetError::Team(hymas_team::matches::external_refused(team)));
            }
            TeamKind::Hymas => {
                if !options.insecure {
                    launcher.make_certificates(team)?;
                }
                // Robots first: the master's first cycle then hears them all.
                for number in 0..options.team_size as u8 {
                    launcher.start_robot(team, number, false)?;
                }
                launcher.start_master(team)?;
            }
        }
    }
    let started = Instant::now();
    let mut timeline = Timeline {
        started_ms: unix_ms(SystemTime::now()),
        faults: Vec::new(),
    };
    let mut faults = options.faults.clone();
    faults.sort_by(|a, b| a.at_s.total_cmp(&b.at_s));
    let mut next = 0;
    let mut interrupted = false;
    while started.elapsed().as_secs_f64() < options.seconds {
        if stop.load(Ordering::SeqCst) {
            interrupted = true;
            break;
        }
        while next < faults.len() && started.elapsed().as_secs_f64() >= faults[next].at_s {
            let at_ms = unix_ms(SystemTime::now());
            launcher.inject(&faults[next])?;
            timeline.faults.push((faults[next], at_ms));
            next += 1;
        }
        if let Some(error) = launcher.failed() {
            launcher.stop_all(Duration::from_secs(2));
            return Err(error);
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    let usage = launcher.usage();
    let processes_left = launcher.stop_all(Duration::from_secs(5));
    let world_output = std::fs::read_to_string(launcher.output_file("world", "out"))?;
    let ending = Ending {
        workdir: options.workdir.clone(),
        team_size: options.team_size,
        processes_left,
        usage,
        interrupted,
    };
    build_report(&timeline, &world_output, ending)
}

/// Peak resident MiB (VmHWM of /proc/PID/status) and CPU percent of one core (utime and
/// stime of /proc/PID/stat, in `ticks` a second, over `alive`).
fn proc_usage(status: &str, stat: &str, ticks: f64, alive: Duration) -> Option<(f64, f64)> {
    let kib: f64 = status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))?
        .trim()
        .trim_end_matches("kB")
        .trim()
        .parse()
        .ok()?;
    // The fields after the command's closing parenthesis; utime and stime are 14th and 15th.
    let rest = &stat[stat.rfind(')')? + 2..];
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let utime: f64 = fields.get(11)?.parse().ok()?;
    let stime: f64 = fields.get(12)?.parse().ok()?;
    let cpu = (utime + stime) / ticks / alive.as_secs_f64().max(1e-3) * 100.0;
    Some((kib / 1024.0, cpu))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn usage_is_read_from_proc_of_this_process() {
        let pid = std::process::id();
        let status = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap();
        let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).unwrap();
        let (mib, cpu) = proc_usage(&status, &stat, 100.0, Duration::from_secs(3600)).unwrap();
        assert!(mib > 1.0 && mib < 10_000.0, "{mib}");
        assert!((0.0..100.0).contains(&cpu), "{cpu}");
        assert_eq!(proc_usage("", &stat, 100.0, Duration::from_secs(1)), None);
    }
}
