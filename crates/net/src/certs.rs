//! A team's certificates: its authority (`hymas certs init`) and one key and certificate per
//! agent process (`hymas certs issue`), whose common name says whom it names:
//! `hymas.blue.master` for the master of blue, `hymas.blue.r2` for the processes of its
//! robot 2. The access control of every process is built on these names ([`crate::access`]).
//!
//! | folder | file | what |
//! |---|---|---|
//! | authority (`init`) | `ca.pem` | the authority's certificate (common name `hymas.blue.ca`) |
//! | | `ca.key` | its private key (mode 0600): keep it off the robots |
//! | agent (`issue`) | `ca.pem` | a copy of the authority's certificate: whom to trust |
//! | | `agent.pem` | the agent's certificate, signed by the authority |
//! | | `agent.key` | its private key (mode 0600) |

use std::fmt;
use std::io::Write;
use std::net::IpAddr;
use std::os::unix::fs::OpenOptionsExt;
use std::path::{Path, PathBuf};

use rcgen::{
    BasicConstraints, CertificateParams, DnType, ExtendedKeyUsagePurpose, IsCa, Issuer, KeyPair,
    KeyUsagePurpose, SanType,
};

use crate::error::{NetError, Result};
use crate::keys;

/// The authority's certificate, in both folders.
pub const CA_CERT: &str = "ca.pem";
/// The authority's private key.
pub const CA_KEY: &str = "ca.key";
/// An agent's certificate.
pub const AGENT_CERT: &str = "agent.pem";
/// An agent's private key.
pub const AGENT_KEY: &str = "agent.key";

/// The highest robot number a certificate can name (teams of up to 7).
pub const MAX_ROBOT: u8 = 6;

/// Whom a certificate names in its team.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Holder {
    /// The team's authority.
    Authority,
    /// The team's master.
    Master,
    /// The processes of one robot (both agents, or either alone).
    Robot(u8),
}

impl Holder {
    /// The holder's part of a common name, and of `hymas launch`'s certificate folders:
    /// `ca`, `master`, `r2`.
    pub fn name(self) -> String {
        match self {
            Holder::Authority => "ca".to_owned(),
            Holder::Master => "master".to_owned(),
            Holder::Robot(n) => format!("r{n}"),
        }
    }
}

/// A certificate's common name, read: a team and whom in it.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Identity {
    /// The team's key segment (`blue`).
    pub team: String,
    /// Whom.
    pub holder: Holder,
}

impl Identity {
    /// The common name: `hymas.blue.ca`, `hymas.blue.master`, `hymas.blue.r2`.
    pub fn common_name(&self) -> String {
        format!("hymas.{}.{}", self.team, self.holder.name())
    }

    /// The identity a common name gives, if it has the form of one.
    pub fn from_common_name(name: &str) -> Option<Self> {
        let (team, holder) = name.strip_prefix("hymas.")?.split_once('.')?;
        if !keys::valid_team(team) {
            return None;
        }
        let holder = match holder {
            "ca" => Holder::Authority,
            "master" => Holder::Master,
            robot => {
                let n: u8 = robot.strip_prefix('r')?.parse().ok()?;
                (n <= MAX_ROBOT && robot == format!("r{n}")).then_some(Holder::Robot(n))?
            }
        };
        Some(Self {
            team: team.to_owned(),
            holder,
        })
    }
}

impl fmt::Display for Identity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.holder {
            Holder::Authority => write!(f, "{}'s certificate authority", self.team),
            Holder::Master => write!(f, "{}'s master", self.team),
            Holder::Robot(n) => write!(f, "{}'s robot {n}", self.team),
        }
    }
}

fn cert_error(what: impl fmt::Display) -> impl FnOnce(rcgen::Error) -> NetError {
    let what = what.to_string();
    move |e| NetError::Certificate(format!("{what}: {e}"))
}

fn validity(params: &mut CertificateParams, days: u32) -> Result<()> {
    if !(1..=36_500).contains(&days) {
        return Err(NetError::Certificate(format!(
            "--days {days}: expected 1 to 36500"
        )));
    }
    let now = time::OffsetDateTime::now_utc();
    // An hour back, for clocks a little behind the one that issued it.
    params.not_before = now - time::Duration::hours(1);
    params.not_after = now + time::Duration::days(i64::from(days));
    Ok(())
}

/// Writes `contents` to `path`, a new file unless `force`, with `mode`.
fn write_new(path: &Path, contents: &str, mode: u32, force: bool) -> Result<()> {
    let mut options = std::fs::OpenOptions::new();
    options.write(true).mode(mode);
    if force {
        options.create(true).truncate(true);
    } else {
        options.create_new(true);
    }
    let mut file = options.open(path).map_err(|e| {
        let hint = if e.kind() == std::io::ErrorKind::AlreadyExists {
            " (give --force to replace it)"
        } else {
            ""
        };
        NetError::Certificate(format!("{}: {e}{hint}", path.display()))
    })?;
    // A replaced key keeps the mode asked for, whatever the old file had.
    std::fs::set_permissions(path, std::os::unix::fs::PermissionsExt::from_mode(mode))?;
    file.write_all(contents.as_bytes())?;
    Ok(file.sync_all()?)
}

/// Refuses, before anything is written, files that exist (unless `force`).
fn check_free(dir: &Path, names: &[&str], force: bool) -> Result<()> {
    std::fs::create_dir_all(dir)
        .map_err(|e| NetError::Certificate(format!("{}: {e}", dir.display())))?;
    if force {
        return Ok(());
    }
    for name in names {
        let path = dir.join(name);
        if path.exists() {
            return Err(NetError::Certificate(format!(
                "{} exists: give --force to replace it",
                path.display()
            )));
        }
    }
    Ok(())
}

fn read(path: &Path) -> Result<String> {
    std::fs::read_to_string(path)
        .map_err(|e| NetError::Certificate(format!("{}: {e}", path.display())))
}

/// Makes team `team`'s authority in `dir`: `ca.pem` and `ca.key`, valid `days` days.
///
/// # Errors
///
/// A team name that cannot be a key, files already there (without `force`), a folder
/// that cannot be written.
pub fn init(dir: &Path, team: &str, days: u32, force: bool) -> Result<Identity> {
    if !keys::valid_team(team) {
        return Err(NetError::TeamName(team.to_owned()));
    }
    let identity = Identity {
        team: team.to_owned(),
        holder: Holder::Authority,
    };
    let mut params = CertificateParams::default();
    params
        .distinguished_name
        .push(DnType::CommonName, identity.common_name());
    // An authority that signs agents' certificates and no other authority.
    params.is_ca = IsCa::Ca(BasicConstraints::Constrained(0));
    params.key_usages = vec![
        KeyUsagePurpose::KeyCertSign,
        KeyUsagePurpose::CrlSign,
        KeyUsagePurpose::DigitalSignature,
    ];
    validity(&mut params, days)?;
    check_free(dir, &[CA_CERT, CA_KEY], force)?;
    let key = KeyPair::generate().map_err(cert_error("a key"))?;
    let cert = params
        .self_signed(&key)
        .map_err(cert_error("the authority's certificate"))?;
    write_new(&dir.join(CA_KEY), &key.serialize_pem(), 0o600, force)?;
    write_new(&dir.join(CA_CERT), &cert.pem(), 0o644, force)?;
    Ok(identity)
}

/// What `issue` is asked for.
#[derive(Debug, Clone)]
pub struct IssueRequest {
    /// The authority's folder (`ca.pem`, `ca.key`).
    pub ca: PathBuf,
    /// The team, which must be the authority's.
    pub team: String,
    /// The master, or a robot.
    pub holder: Holder,
    /// Addresses the agent is reached at, beyond loopback (`127.0.0.1`, `::1`,
    /// `localhost`, always in).
    pub addresses: Vec<IpAddr>,
    /// Host names it is reached at.
    pub names: Vec<String>,
    /// Days it is valid.
    pub days: u32,
    /// Where `ca.pem`, `agent.pem` and `agent.key` go.
    pub out: PathBuf,
    /// Replace files already there.
    pub force: bool,
}

/// Issues an agent's key and certificate, signed by the team's authority.
///
/// # Errors
///
/// An authority folder without its files or of another team, a robot number out of
/// range, files already there (without `force`).
pub fn issue(request: &IssueRequest) -> Result<Identity> {
    let identity = Identity {
        team: request.team.clone(),
        holder: request.holder,
    };
    match request.holder {
        Holder::Authority => {
            return Err(NetError::Certificate(
                "an authority is made by `hymas certs init`, not issued".into(),
            ));
        }
        Holder::Robot(n) if n > MAX_ROBOT => {
            return Err(NetError::Certificate(format!(
                "--robot {n}: robots are numbered 0 to {MAX_ROBOT}"
            )));
        }
        _ => {}
    }
    let ca_pem = read(&request.ca.join(CA_CERT))?;
    let authority = read_identity(&ca_pem, &request.ca.join(CA_CERT))?;
    if authority.holder != Holder::Authority || authority.team != request.team {
        return Err(NetError::Certificate(format!(
            "{}: this is {authority}, not {}'s certificate authority",
            request.ca.join(CA_CERT).display(),
            request.team
        )));
    }
    let ca_key = KeyPair::from_pem(&read(&request.ca.join(CA_KEY))?)
        .map_err(cert_error(request.ca.join(CA_KEY).display()))?;
    let issuer = Issuer::from_ca_cert_pem(&ca_pem, ca_key)
        .map_err(cert_error(request.ca.join(CA_CERT).display()))?;
    let mut params = CertificateParams::default();
    params
        .distinguished_name
        .push(DnType::CommonName, identity.common_name());
    let loopback: [IpAddr; 2] = [[127, 0, 0, 1].into(), std::net::Ipv6Addr::LOCALHOST.into()];
    let mut addresses = loopback.to_vec();
    addresses.extend(request.addresses.iter().filter(|a| !loopback.contains(a)));
    params.subject_alt_names = addresses.into_iter().map(SanType::IpAddress).collect();
    for name in std::iter::once("localhost").chain(request.names.iter().map(String::as_str)) {
        let dns = name
            .try_into()
            .map_err(|e| NetError::Certificate(format!("--san {name}: {e}")))?;
        params.subject_alt_names.push(SanType::DnsName(dns));
    }
    params.key_usages = vec![
        KeyUsagePurpose::DigitalSignature,
        KeyUsagePurpose::KeyEncipherment,
    ];
    // Every agent both listens and connects: a server and a client.
    params.extended_key_usages = vec![
        ExtendedKeyUsagePurpose::ServerAuth,
        ExtendedKeyUsagePurpose::ClientAuth,
    ];
    params.use_authority_key_identifier_extension = true;
    validity(&mut params, request.days)?;
    check_free(
        &request.out,
        &[CA_CERT, AGENT_CERT, AGENT_KEY],
        request.force,
    )?;
    let key = KeyPair::generate().map_err(cert_error("a key"))?;
    let cert = params
        .signed_by(&key, &issuer)
        .map_err(cert_error("the agent's certificate"))?;
    write_new(
        &request.out.join(AGENT_KEY),
        &key.serialize_pem(),
        0o600,
        request.force,
    )?;
    write_new(
        &request.out.join(AGENT_CERT),
        &cert.pem(),
        0o644,
        request.force,
    )?;
    write_new(&request.out.join(CA_CERT), &ca_pem, 0o644, request.force)?;
    Ok(identity)
}

/// The identity of the first certificate in `pem` (read from `path`, for errors).
fn read_identity(pem: &str, path: &Path) -> Result<Identity> {
    let bad = |why: String| NetError::Certificate(format!("{}: {why}", path.display()));
    let (_, pem) =
        x509_parser::pem::parse_x509_pem(pem.as_bytes()).map_err(|e| bad(e.to_string()))?;
    let cert = pem.parse_x509().map_err(|e| bad(e.to_string()))?;
    let name = cert
        .subject()
        .iter_common_name()
        .next()
        .and_then(|cn| cn.as_str().ok())
        .ok_or_else(|| bad("no common name".into()))?;
    Identity::from_common_name(name).ok_or_else(|| {
        bad(format!(
            "common name {name:?} is not a hymas agent's (hymas.TEAM.master or hymas.TEAM.rN)"
        ))
    })
}

/// An agent's folder, checked: its three files there and its certificate's identity.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct AgentFiles {
    /// The folder.
    pub dir: PathBuf,
    /// Whom its certificate names.
    pub identity: Identity,
}

impl AgentFiles {
    /// Reads the folder `dir` made by `hymas certs issue`.
    ///
    /// # Errors
    ///
    /// A file missing or unreadable, a certificate that names no hymas agent or names the
    /// authority, a certificate out of its validity.
    pub fn load(dir: &Path) -> Result<Self> {
        for name in [CA_CERT, AGENT_CERT, AGENT_KEY] {
            let path = dir.join(name);
            if !path.is_file() {
                return Err(NetError::Certificate(format!(
                    "--tls {}: no {name} (a folder made by `hymas certs issue`)",
                    dir.display()
                )));
            }
        }
        let path = dir.join(AGENT_CERT);
        let pem = read(&path)?;
        let identity = read_identity(&pem, &path)?;
        if identity.holder == Holder::Authority {
            return Err(NetError::Certificate(format!(
                "{}: this is {identity}, not an agent's certificate",
                path.display()
            )));
        }
        let (_, parsed) = x509_parser::pem::parse_x509_pem(pem.as_bytes())
            .map_err(|e| NetError::Certificate(format!("{}: {e}", path.display())))?;
        let cert = parsed
            .parse_x509()
            .map_err(|e| NetError::Certificate(format!("{}: {e}", path.display())))?;
        if !cert.validity().is_valid() {
            return Err(NetError::Certificate(format!(
                "{}: valid from {} to {}, not now",
                path.display(),
                cert.validity().not_before,
                cert.validity().not_after
            )));
        }
        read(&dir.join(AGENT_KEY))?;
        Ok(Self {
            dir: dir.to_path_buf(),
            identity,
        })
    }

    /// The authority's certificate.
    pub fn ca(&self) -> PathBuf {
        self.dir.join(CA_CERT)
    }

    /// The agent's certificate.
    pub fn cert(&self) -> PathBuf {
        self.dir.join(AGENT_CERT)
    }

    /// The agent's key.
    pub fn key(&self) -> PathBuf {
        self.dir.join(AGENT_KEY)
    }
}

#[cfg(test)]
mod tests {
    use std::os::unix::fs::PermissionsExt;

    use super::*;

    #[test]
    fn names_read_back_and_nothing_else_reads() {
        for holder in [Holder::Authority, Holder::Master, Holder::Robot(6)] {
            let id = Identity {
                team: "blue".into(),
                holder,
            };
            assert_eq!(Identity::from_common_name(&id.common_name()), Some(id));
        }
        for name in [
            "hymas.blue.r7",
            "hymas.blue.r02",
            "hymas.blue.x",
            "hymas.bl/ue.master",
            "blue.master",
            "hymas.blue",
        ] {
            assert_eq!(Identity::from_common_name(name), None, "{name}");
        }
    }

    #[test]
    fn an_issued_certificate_names_its_agent_and_keys_are_private() {
        let dir = tempfile::tempdir().unwrap();
        let ca = dir.path().join("ca");
        init(&ca, "blue", 30, false).unwrap();
        let request = IssueRequest {
            ca: ca.clone(),
            team: "blue".into(),
            holder: Holder::Robot(2),
            addresses: vec!["10.0.0.2".parse().unwrap()],
            names: vec!["robot-2.lab".into()],
            days: 7,
            out: dir.path().join("r2"),
            force: false,
        };
        issue(&request).unwrap();
        let files = AgentFiles::load(&request.out).unwrap();
        assert_eq!(files.identity.common_name(), "hymas.blue.r2");
        // Valid for the days asked, for the addresses and names given and loopback's.
        let pem = std::fs::read(files.cert()).unwrap();
        let (_, pem) = x509_parser::pem::parse_x509_pem(&pem).unwrap();
        let cert = pem.parse_x509().unwrap();
        let validity = cert.validity();
        let days = (validity.not_after.timestamp() - validity.not_before.timestamp()) / 86_400;
        assert_eq!(days, 7);
        let sans = cert.subject_alternative_name().unwrap().unwrap();
        let sans = format!("{:?}", sans.value.general_names);
        for name in [
            "robot-2.lab",
            "localhost",
            "[10, 0, 0, 2]",
            "[127, 0, 0, 1]",
        ] {
            assert!(sans.contains(name), "{name} not in {sans}");
        }
        for key in [ca.join(CA_KEY), files.key()] {
            let mode = std::fs::metadata(&key).unwrap().permissions().mode();
            assert_eq!(mode & 0o777, 0o600, "{}", key.display());
        }
        // Never overwritten without --force.
        let before = std::fs::read(files.key()).unwrap();
        let error = issue(&request).unwrap_err().to_string();
        assert!(error.contains("--force"), "{error}");
        assert_eq!(std::fs::read(files.key()).unwrap(), before);
        assert!(init(&ca, "blue", 30, false).is_err());
        issue(&IssueRequest {
            force: true,
            ..request.clone()
        })
        .unwrap();
        assert_ne!(std::fs::read(files.key()).unwrap(), before);
        // Another team's authority does not issue blue's certificates.
        let error = issue(&IssueRequest {
            team: "yellow".into(),
            out: dir.path().join("y"),
            ..request
        })
        .unwrap_err()
        .to_string();
        assert!(error.contains("blue's certificate authority"), "{error}");
    }

    #[test]
    fn an_authority_folder_is_not_an_agent_folder() {
        let dir = tempfile::tempdir().unwrap();
        init(dir.path(), "blue", 30, false).unwrap();
        let error = AgentFiles::load(dir.path()).unwrap_err().to_string();
        assert!(error.contains("no agent.pem"), "{error}");
        std::fs::copy(dir.path().join(CA_CERT), dir.path().join(AGENT_CERT)).unwrap();
        std::fs::copy(dir.path().join(CA_KEY), dir.path().join(AGENT_KEY)).unwrap();
        let error = AgentFiles::load(dir.path()).unwrap_err().to_string();
        assert!(error.contains("not an agent's certificate"), "{error}");
        assert!(init(dir.path(), "blue", 0, true).is_err());
    }
}
