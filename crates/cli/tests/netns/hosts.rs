//! Two hosts on this machine: network namespaces joined by a veth pair, the field's host
//! (world, masters, the simple team) and the robots' host, with the link's faults made by
//! iptables in the robots' namespace: loss by the `statistic` match, a cut by DROP.

use std::net::Ipv4Addr;
use std::process::Command;

/// The field's host's address on the link.
pub const FIELD_ADDR: Ipv4Addr = Ipv4Addr::new(10, 213, 0, 1);
/// The robots' host's address on the link.
pub const ROBOTS_ADDR: Ipv4Addr = Ipv4Addr::new(10, 213, 0, 2);

/// Runs a command; its stderr in the error.
fn run(args: &[&str]) -> Result<(), String> {
    let output = Command::new(args[0])
        .args(&args[1..])
        .output()
        .map_err(|e| format!("{}: {e}", args.join(" ")))?;
    if output.status.success() {
        Ok(())
    } else {
        Err(format!(
            "{}: {}",
            args.join(" "),
            String::from_utf8_lossy(&output.stderr).trim()
        ))
    }
}

/// The two namespaces, removed (with their link) when dropped.
pub struct TwoHosts {
    /// The field's namespace.
    pub field: String,
    /// The robots' namespace.
    pub robots: String,
    robots_link: String,
}

impl TwoHosts {
    /// Makes both namespaces, the veth pair between them with its addresses, and brings
    /// every interface up (loopback multicast included).
    pub fn make(tag: &str) -> Result<Self, String> {
        let id = std::process::id() % 100_000;
        let hosts = Self {
            field: format!("hymas-{id}-{tag}-field"),
            robots: format!("hymas-{id}-{tag}-robots"),
            robots_link: format!("hyr{id}{}", &tag[..1]),
        };
        let field_link = format!("hyf{id}{}", &tag[..1]);
        run(&["ip", "netns", "add", &hosts.field])?;
        run(&["ip", "netns", "add", &hosts.robots])?;
        let (f, r) = (hosts.field.as_str(), hosts.robots.as_str());
        let field_cidr = format!("{FIELD_ADDR}/24");
        let robots_cidr = format!("{ROBOTS_ADDR}/24");
        let steps: [&[&str]; 10] = [
            &[
                "ip",
                "link",
                "add",
                &field_link,
                "type",
                "veth",
                "peer",
                "name",
                &hosts.robots_link,
            ],
            &["ip", "link", "set", &field_link, "netns", f],
            &["ip", "link", "set", &hosts.robots_link, "netns", r],
            &[
                "ip",
                "-n",
                f,
                "addr",
                "add",
                &field_cidr,
                "dev",
                &field_link,
            ],
            &[
                "ip",
                "-n",
                r,
                "addr",
                "add",
                &robots_cidr,
                "dev",
                &hosts.robots_link,
            ],
            &["ip", "-n", f, "link", "set", &field_link, "up"],
            &["ip", "-n", r, "link", "set", &hosts.robots_link, "up"],
            &["ip", "-n", f, "link", "set", "lo", "up", "multicast", "on"],
            &["ip", "-n", r, "link", "set", "lo", "up", "multicast", "on"],
            &["ip", "netns", "exec", r, "iptables", "-L", "-n"],
        ];
        for step in steps {
            run(step)?;
        }
        Ok(hosts)
    }

    /// The prefix running a command in namespace `ns`.
    pub fn exec_in(ns: &str) -> Vec<String> {
        ["ip", "netns", "exec", ns].map(String::from).into()
    }

    fn iptables(&self, args: &[&str]) -> Result<(), String> {
        let mut command = vec!["ip", "netns", "exec", &self.robots, "iptables"];
        command.extend_from_slice(args);
        run(&command)
    }

    /// Drops each packet in and out of the robots' host with probability `p`.
    pub fn lose(&self, p: f64) -> Result<(), String> {
        let p = p.to_string();
        for (chain, dir) in [("INPUT", "-i"), ("OUTPUT", "-o")] {
            self.iptables(&[
                "-A",
                chain,
                dir,
                &self.robots_link,
                "-m",
                "statistic",
                "--mode",
                "random",
                "--probability",
                &p,
                "-j",
                "DROP",
            ])?;
        }
        Ok(())
    }

    /// Cuts the link (every packet dropped both ways), or restores it.
    pub fn cut(&self, cut: bool) -> Result<(), String> {
        let op = if cut { "-I" } else { "-D" };
        for (chain, dir) in [("INPUT", "-i"), ("OUTPUT", "-o")] {
            self.iptables(&[op, chain, dir, &self.robots_link, "-j", "DROP"])?;
        }
        Ok(())
    }
}

impl Drop for TwoHosts {
    fn drop(&mut self) {
        // The veth pair goes with its namespaces.
        let _ = run(&["ip", "netns", "del", &self.robots]);
        let _ = run(&["ip", "netns", "del", &self.field]);
    }
}

/// The hosts, or why not: under `CI=true` no hosts is a failure, elsewhere a skip.
pub fn two_hosts_or_skip(tag: &str) -> Option<TwoHosts> {
    match TwoHosts::make(tag) {
        Ok(hosts) => Some(hosts),
        Err(why) if std::env::var("CI").is_ok_and(|v| v == "true") => {
            panic!("the network tests need network namespaces (root, iproute2, iptables): {why}")
        }
        Err(why) => {
            eprintln!("skipped: no network namespaces here: {why}");
            None
        }
    }
}
