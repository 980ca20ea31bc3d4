//! Opening a zenoh session for a hymas process: peer mode, explicit endpoints, multicast
//! scouting off unless asked for (slow or broken in containers), and quick reconnection so
//! that a restarted master is found again within a fraction of a second. With a team's
//! certificates ([`crate::certs`]), every link is mutual TLS and the team's access control
//! ([`crate::access`]) filters what each peer may do.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};
use zenoh::Wait;

use crate::certs::AgentFiles;
use crate::error::{NetError, Result};

/// Where a process listens and whom it connects to.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NetConfig {
    /// Endpoints to listen on, such as `tcp/127.0.0.1:7447` (port 0: any free port).
    pub listen: Vec<String>,
    /// Endpoints to connect to, retried until they answer.
    pub connect: Vec<String>,
    /// zenoh's multicast scouting (off: peers are found through `connect` and gossip).
    pub multicast_scouting: bool,
    /// The longest wait between two attempts to reach a `connect` endpoint, ms.
    pub reconnect_max_ms: u64,
    /// The agent's folder of certificates (`hymas certs issue`): mutual TLS on every link
    /// (`tls/HOST:PORT` endpoints) and the team's access control. None: plain TCP, open to
    /// any process that reaches an endpoint.
    pub tls: Option<PathBuf>,
}

impl Default for NetConfig {
    fn default() -> Self {
        Self {
            listen: vec!["tcp/127.0.0.1:0".to_owned()],
            connect: Vec::new(),
            multicast_scouting: false,
            reconnect_max_ms: 200,
            tls: None,
        }
    }
}

/// Why `host` is neither an IP address (`10.0.0.2`, `[::1]`) nor a host name, if it is not.
fn bad_host(host: &str) -> Option<&'static str> {
    if let Some(v6) = host.strip_prefix('[').and_then(|h| h.strip_suffix(']')) {
        return v6
            .parse::<std::net::Ipv6Addr>()
            .is_err()
            .then_some("the host in brackets is not an IPv6 address");
    }
    if host.parse::<std::net::Ipv4Addr>().is_ok() {
        return None;
    }
    if host.bytes().all(|b| b.is_ascii_digit() || b == b'.') {
        return Some("the host is not an IPv4 address (four numbers 0 to 255)");
    }
    let label_ok = |label: &str| {
        (1..=63).contains(&label.len())
            && label
                .bytes()
                .all(|b| b.is_ascii_alphanumeric() || b == b'-')
            && !label.starts_with('-')
            && !label.ends_with('-')
    };
    (host.len() > 253 || !host.split('.').all(label_ok))
        .then_some("the host is not an IP address nor a host name (letters, digits, '-' and '.')")
}

/// The default address a master listens on, as `tcp/` or `tls/` endpoints.
pub const DEFAULT_MASTER_ADDRESS: &str = "127.0.0.1:7447";

impl NetConfig {
    /// The scheme of every endpoint: `tls` with certificates, `tcp` without.
    pub fn scheme(&self) -> &'static str {
        if self.tls.is_some() { "tls" } else { "tcp" }
    }

    /// The endpoint of `address` (`HOST:PORT`) in this configuration's scheme.
    pub fn endpoint(&self, address: &str) -> String {
        format!("{}/{address}", self.scheme())
    }

    /// Checks every endpoint's form: `tcp/HOST:PORT` without certificates, `tls/HOST:PORT`
    /// with them (so that no plain link is left open beside the TLS ones).
    pub fn check(&self) -> Result<()> {
        let scheme = self.scheme();
        for endpoint in self.listen.iter().chain(&self.connect) {
            let Some(address) = endpoint
                .strip_prefix(scheme)
                .and_then(|rest| rest.strip_prefix('/'))
            else {
                let reason = match (scheme, endpoint.starts_with("tcp/")) {
                    ("tls", true) => "with --tls every endpoint is tls/HOST:PORT".into(),
                    ("tcp", _) if endpoint.starts_with("tls/") => {
                        "a tls/ endpoint needs the certificates of --tls DIR".into()
                    }
                    _ => format!("expected {scheme}/HOST:PORT"),
                };
                return Err(NetError::Endpoint {
                    endpoint: endpoint.clone(),
                    reason,
                });
            };
            let Some((host, _port)) = address
                .rsplit_once(':')
                .filter(|(host, port)| !host.is_empty() && port.parse::<u16>().is_ok())
            else {
                return Err(NetError::Endpoint {
                    endpoint: endpoint.clone(),
                    reason: format!("expected {scheme}/HOST:PORT"),
                });
            };
            if let Some(reason) = bad_host(host) {
                return Err(NetError::Endpoint {
                    endpoint: endpoint.clone(),
                    reason: reason.into(),
                });
            }
        }
        if !(10..=60_000).contains(&self.reconnect_max_ms) {
            return Err(NetError::Config(format!(
                "reconnect_max_ms is {}: expected 10 to 60000",
                self.reconnect_max_ms
            )));
        }
        Ok(())
    }

    /// The agent's certificates, read and checked, if any.
    ///
    /// # Errors
    ///
    /// A folder without its files, a certificate that names no agent or is out of date.
    pub fn agent_files(&self) -> Result<Option<AgentFiles>> {
        self.tls.as_deref().map(AgentFiles::load).transpose()
    }

    /// The zenoh configuration, with `files`' certificates.
    fn zenoh_config(&self, files: Option<&AgentFiles>) -> Result<zenoh::Config> {
        let mut config = zenoh::Config::default();
        let json = |v: &Vec<String>| serde_json::to_string(v).unwrap_or_default();
        let path = |p: PathBuf| serde_json::to_string(&p.display().to_string()).unwrap_or_default();
        let mut secure = Vec::new();
        if let Some(files) = files {
            let tls = "transport/link/tls";
            secure = vec![
                (format!("{tls}/root_ca_certificate"), path(files.ca())),
                (format!("{tls}/listen_certificate"), path(files.cert())),
                (format!("{tls}/listen_private_key"), path(files.key())),
                (format!("{tls}/connect_certificate"), path(files.cert())),
                (format!("{tls}/connect_private_key"), path(files.key())),
                (format!("{tls}/enable_mtls"), "true".to_owned()),
                // The peer's address must be in its certificate, as on the web.
                (format!("{tls}/verify_name_on_connect"), "true".to_owned()),
                (
                    "access_control".to_owned(),
                    crate::access::access_control(&files.identity.team).to_string(),
                ),
            ];
        }
        let retry_max = self.reconnect_max_ms;
        let retry_init = retry_max.min(100);
        let settings = [
            ("mode", "\"peer\"".to_owned()),
            ("listen/endpoints", json(&self.listen)),
            ("connect/endpoints", json(&self.connect)),
            // No overall timeout, no exit on failure: `open` returns at once and endpoints
            // not answering are retried in the background (a zero timeout would try once).
            ("connect/timeout_ms", "-1".to_owned()),
            ("connect/exit_on_failure", "false".to_owned()),
            (
                "connect/retry",
                format!(
                    "{{period_init_ms: {retry_init}, period_max_ms: {retry_max}, \
                     period_increase_factor: 2}}"
                ),
            ),
            (
                "scouting/multicast/enabled",
                self.multicast_scouting.to_string(),
            ),
            ("scouting/gossip/enabled", "true".to_owned()),
        ];
        let settings = settings.map(|(k, v)| (k.to_owned(), v));
        for (key, value) in settings.into_iter().chain(secure) {
            config
                .insert_json5(&key, &value)
                .map_err(|e| NetError::Config(format!("{key} = {value}: {e}")))?;
        }
        Ok(config)
    }

    /// Opens a session.
    ///
    /// # Errors
    ///
    /// An endpoint of the wrong form, or one zenoh cannot listen on (the port taken).
    pub fn open(&self) -> Result<zenoh::Session> {
        self.open_with(self.agent_files()?.as_ref())
    }

    /// [`NetConfig::open`] with the agent's certificates already read ([`NetConfig::agent_files`]).
    ///
    /// # Errors
    ///
    /// As [`NetConfig::open`].
    pub fn open_with(&self, files: Option<&AgentFiles>) -> Result<zenoh::Session> {
        self.check()?;
        let config = self.zenoh_config(files)?;
        zenoh::open(config)
            .wait()
            .map_err(|e| NetError::Open(e.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zenoh_takes_every_setting() {
        let config = NetConfig {
            connect: vec!["tcp/127.0.0.1:7447".into()],
            reconnect_max_ms: 500,
            ..NetConfig::default()
        };
        let zenoh = config.zenoh_config(None).expect("zenoh refused a setting");
        let retry = zenoh.get_json("connect/retry").expect("no connect/retry");
        assert!(retry.contains("500"), "{retry}");
    }

    #[test]
    fn endpoints_of_the_wrong_form_are_refused() {
        for endpoint in [
            "udp/127.0.0.1:7447",
            "tcp/127.0.0.1",
            "tcp/:7447",
            "tcp/h:99999",
            "tcp/256.1.1.1:7447",
            "tcp/a b:7447",
            "tcp/[::g]:7447",
            "tcp/-host:7447",
        ] {
            let config = NetConfig {
                connect: vec![endpoint.into()],
                ..NetConfig::default()
            };
            let error = config.check().expect_err(endpoint).to_string();
            assert!(error.contains(endpoint), "{error}");
        }
    }

    #[test]
    fn addresses_and_host_names_are_taken() {
        for endpoint in [
            "tcp/127.0.0.1:7447",
            "tcp/0.0.0.0:0",
            "tcp/[::1]:7447",
            "tcp/robot-2.lab.example:7447",
            "tcp/localhost:7447",
        ] {
            let config = NetConfig {
                listen: vec![endpoint.into()],
                ..NetConfig::default()
            };
            assert!(config.check().is_ok(), "{endpoint}");
        }
    }
}
