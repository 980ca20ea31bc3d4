//! `hymas certs init` and `hymas certs issue`: a team's certificate authority and its agents'
//! keys and certificates, for `hymas agent --tls DIR`. Parsing and printing only; the
//! certificates are made in `hymas_net::certs`.

use std::net::IpAddr;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Subcommand};
use hymas_net::certs::{self, Holder, IssueRequest, MAX_ROBOT};
use hymas_sim::Team;

use crate::support::choice::choice;
use crate::support::say::say;

/// A team's certificates.
#[derive(Debug, Subcommand)]
pub enum CertsCommand {
    /// Make a team's certificate authority: DIR/ca.pem and DIR/ca.key.
    Init(InitArgs),
    /// Issue an agent's key and certificate: DIR/ca.pem, DIR/agent.pem, DIR/agent.key.
    Issue(IssueArgs),
}

/// Flags of `hymas certs init`.
#[derive(Debug, Args)]
pub struct InitArgs {
    /// The team.
    #[arg(long, value_parser = choice::<Team>())]
    team: Team,
    /// Days the authority is valid.
    #[arg(long, default_value_t = 3650, value_parser = clap::value_parser!(u32).range(1..=36_500))]
    days: u32,
    /// The folder (made if missing).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Replace an authority already there (every certificate it issued is then orphaned).
    #[arg(long)]
    force: bool,
}

/// Flags of `hymas certs issue`.
#[derive(Debug, Args)]
#[command(group = clap::ArgGroup::new("holder").required(true).args(["master", "robot"]))]
pub struct IssueArgs {
    /// The authority's folder, from `hymas certs init`.
    #[arg(long, value_name = "DIR")]
    ca: PathBuf,
    /// The team (the authority's).
    #[arg(long, value_parser = choice::<Team>())]
    team: Team,
    /// For the team's master.
    #[arg(long)]
    master: bool,
    /// For robot N's processes (both agents, or either alone).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u8).range(0..=i64::from(MAX_ROBOT)))]
    robot: Option<u8>,
    /// An address or host name the agent is reached at, beyond 127.0.0.1, ::1 and localhost
    /// (repeatable): a peer connecting to it checks that its endpoint's host is one of them.
    #[arg(long, value_name = "IP|NAME")]
    san: Vec<String>,
    /// Days the certificate is valid.
    #[arg(long, default_value_t = 365, value_parser = clap::value_parser!(u32).range(1..=36_500))]
    days: u32,
    /// The folder (made if missing).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Replace a key and certificate already there.
    #[arg(long)]
    force: bool,
}

pub fn run(command: CertsCommand) -> anyhow::Result<ExitCode> {
    match command {
        CertsCommand::Init(args) => {
            let identity = certs::init(&args.out, &args.team.to_string(), args.days, args.force)?;
            say!(
                "{}: {}/{} and {}/{} (keep the key off the robots), valid {} days",
                identity.common_name(),
                args.out.display(),
                certs::CA_CERT,
                args.out.display(),
                certs::CA_KEY,
                args.days
            );
        }
        CertsCommand::Issue(args) => {
            let (mut addresses, mut names) = (Vec::new(), Vec::new());
            for san in &args.san {
                match san.parse::<IpAddr>() {
                    Ok(address) => addresses.push(address),
                    Err(_) => names.push(san.clone()),
                }
            }
            let holder = args.robot.map_or(Holder::Master, Holder::Robot);
            let identity = certs::issue(&IssueRequest {
                ca: args.ca,
                team: args.team.to_string(),
                holder,
                addresses,
                names,
                days: args.days,
                out: args.out.clone(),
                force: args.force,
            })?;
            say!(
                "{} ({identity}): {}, valid {} days; run it with --tls {}",
                identity.common_name(),
                args.out.display(),
                args.days,
                args.out.display()
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}
