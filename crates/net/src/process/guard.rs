//! One process per agent: before a process declares its agents' liveliness tokens it looks
//! for the same agents alive elsewhere in the team, and a newcomer is refused, naming the
//! process already there, which plays on. It asks the tokens it sees itself and the master's
//! roster (the tokens the master sees), because peers do not pass on each other's tokens and
//! a hung process completes no handshake with a newcomer. A robot restarted with
//! `--candidate` after a hang or a power cut may find its old token still held until zenoh's
//! lease ends it (the old process sent no goodbye): it waits for that, saying so, and is
//! refused only if the token outlives the lease. A robot that reaches another team's master
//! and none of its own is refused too: without certificates by the master's token; with them
//! by the certificate the master shows to a handshake of the robot's own, since the other
//! team's authority refuses the link.

use std::collections::BTreeSet;
use std::sync::{Arc, Mutex, PoisonError};
use std::time::{Duration, Instant, SystemTime};

use hymas_agents::AgentId;
use zenoh::Wait;
use zenoh::pubsub::Subscriber;
use zenoh::query::Queryable;
use zenoh::sample::SampleKind;

use crate::certs::AgentFiles;
use crate::error::{NetError, Result};
use crate::keys;
use crate::process::events::agent_name;
use crate::process::probe;

/// zenoh's lease (its default): a peer silent this long is dropped with its tokens.
pub const LEASE: Duration = Duration::from_secs(10);

/// The longest wait for the first peer and for gossip to bring in the rest.
const SETTLE: Duration = Duration::from_secs(2);
/// Peers unchanged this long: gossip has brought in whom it will.
const STEADY: Duration = Duration::from_millis(300);
/// How long a liveliness or name query waits for answers.
const QUERY_WAIT: Duration = Duration::from_millis(300);

/// The peers of `session` now.
fn peers(session: &zenoh::Session) -> usize {
    session.info().peers_zid().wait().count()
}

/// Waits (at most [`SETTLE`]) until the session has peers and their number has not changed
/// for [`STEADY`]: the moment the team's tokens can be seen.
fn settle(session: &zenoh::Session) {
    let start = Instant::now();
    let (mut seen, mut since) = (0, Instant::now());
    while start.elapsed() < SETTLE {
        let now = peers(session);
        if now != seen {
            (seen, since) = (now, Instant::now());
        } else if now > 0 && since.elapsed() >= STEADY {
            return;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// The keys of liveliness tokens matching `key` held elsewhere.
fn tokens(session: &zenoh::Session, key: &str) -> Vec<String> {
    let Ok(replies) = session.liveliness().get(key).timeout(QUERY_WAIT).wait() else {
        return Vec::new();
    };
    let mut keys = Vec::new();
    while let Ok(reply) = replies.recv() {
        if let Ok(sample) = reply.result() {
            keys.push(sample.key_expr().as_str().to_owned());
        }
    }
    keys
}

/// The key on which a team's master answers with the team's tokens it sees, one per line.
pub fn roster_key(team: &str) -> String {
    format!("hymas/{team}/roster")
}

/// The tokens the master of `team` sees, if a master answers.
fn roster(session: &zenoh::Session, team: &str) -> BTreeSet<String> {
    let Ok(replies) = session.get(roster_key(team)).timeout(QUERY_WAIT).wait() else {
        return BTreeSet::new();
    };
    let mut keys = BTreeSet::new();
    while let Ok(reply) = replies.recv() {
        if let Ok(sample) = reply.result() {
            let text = sample.payload().to_bytes();
            keys.extend(String::from_utf8_lossy(&text).lines().map(str::to_owned));
        }
    }
    keys
}

/// The master's roster: a liveliness subscriber keeping the team's tokens, and the
/// queryable answering with them. Dropping it ends both.
pub struct Roster {
    _watch: Subscriber<()>,
    _answer: Queryable<()>,
}

/// Keeps and answers the roster of `team` (the master does).
///
/// # Errors
///
/// A declaration zenoh refuses.
pub fn declare_roster(session: &zenoh::Session, team: &str) -> Result<Roster> {
    let seen = Arc::new(Mutex::new(BTreeSet::new()));
    let keep = Arc::clone(&seen);
    let watch = session
        .liveliness()
        .declare_subscriber(format!("hymas/{team}/alive/**"))
        .history(true)
        .callback(move |sample| {
            let key = sample.key_expr().as_str().to_owned();
            let mut seen = keep.lock().unwrap_or_else(PoisonError::into_inner);
            match sample.kind() {
                SampleKind::Put => seen.insert(key),
                SampleKind::Delete => seen.remove(&key),
            };
        })
        .wait()
        .map_err(|e| NetError::Declare {
            what: "the roster's liveliness subscriber".into(),
            reason: e.to_string(),
        })?;
    let key = roster_key(team);
    let answer = session
        .declare_queryable(&key)
        .callback(move |query| {
            let text = {
                let seen = seen.lock().unwrap_or_else(PoisonError::into_inner);
                seen.iter().cloned().collect::<Vec<_>>().join("\n")
            };
            let _ = query.reply(query.key_expr().clone(), text).wait();
        })
        .wait()
        .map_err(|e| NetError::Declare {
            what: format!("the roster on {key}"),
            reason: e.to_string(),
        })?;
    Ok(Roster {
        _watch: watch,
        _answer: answer,
    })
}

/// How the process holding `agent` describes itself, if it answers.
fn holder_of(session: &zenoh::Session, team: &str, agent: AgentId) -> String {
    let key = who_key(team, agent);
    let answer = session
        .get(&key)
        .timeout(QUERY_WAIT)
        .wait()
        .ok()
        .and_then(|replies| replies.recv().ok())
        .and_then(|reply| {
            reply
                .result()
                .ok()
                .map(|s| s.payload().to_bytes().into_owned())
        });
    match answer {
        Some(bytes) => String::from_utf8_lossy(&bytes).into_owned(),
        None => "a process that does not answer (hung, cut off, or not a hymas process)".to_owned(),
    }
}

/// The key on which the process of `agent` says who it is.
pub fn who_key(team: &str, agent: AgentId) -> String {
    format!("hymas/{team}/who/{}", keys::agent_path(agent))
}

/// Refuses to start `local` when any of them is alive elsewhere in `team`, by its own view
/// of the tokens or by the master's roster (waiting up to the lease first when
/// `candidate`), or when a robot's session reaches only another team's master: without
/// certificates by the master's token, with them (`tls`: the process's certificates and
/// the endpoints it connects to) by the certificate an endpoint that opened no link shows.
/// `notice` is told why a start waits.
///
/// # Errors
///
/// [`NetError::Refused`], naming the process already there.
pub fn refuse_duplicates(
    session: &zenoh::Session,
    team: &str,
    local: &[AgentId],
    candidate: bool,
    tls: Option<(&AgentFiles, &[String])>,
    notice: fn(&str),
) -> Result<()> {
    settle(session);
    let is_robot = local.iter().any(|a| *a != AgentId::Master);
    if let Some((files, connect)) = tls
        && is_robot
        && peers(session) == 0
    {
        probe::refuse_foreign(files, connect)?;
    }
    if tls.is_none() && is_robot {
        let masters = tokens(session, "hymas/*/alive/master");
        let ours = keys::token_key(team, AgentId::Master);
        if !masters.is_empty() && !masters.contains(&ours) {
            return Err(NetError::Refused(format!(
                "this process is {team}'s, but the master it reached is not ({}): check --color \
                 and --connect",
                masters.join(", ")
            )));
        }
    }
    let deadline = Instant::now() + LEASE + Duration::from_secs(1);
    let mut told = false;
    loop {
        let master_sees = roster(session, team);
        let alive: Vec<AgentId> = local
            .iter()
            .copied()
            .filter(|&agent| {
                let token = keys::token_key(team, agent);
                master_sees.contains(&token) || !tokens(session, &token).is_empty()
            })
            .collect();
        let Some(&agent) = alive.first() else {
            return Ok(());
        };
        let holder = holder_of(session, team, agent);
        if !candidate || Instant::now() >= deadline {
            let waited = if told {
                " after waiting out zenoh's lease"
            } else {
                ""
            };
            return Err(NetError::Refused(format!(
                "{} is running already{waited}: {holder}; this process is refused and that one \
                 plays on",
                agent_name(team, agent)
            )));
        }
        if !told {
            notice(&format!(
                "{} is still held by {holder} (a hung or cut-off process): waiting up to {} s \
                 for zenoh's lease to end it",
                agent_name(team, agent),
                (LEASE + Duration::from_secs(1)).as_secs()
            ));
            told = true;
        }
        std::thread::sleep(Duration::from_millis(250));
    }
}

/// How this process describes itself: its name, pid, host and start.
fn description(process: &str) -> String {
    let host = std::fs::read_to_string("/proc/sys/kernel/hostname").unwrap_or_default();
    let since = crate::process::unix_ms(SystemTime::now()) / 1000.0;
    format!(
        "{process} (pid {} on {}, since Unix time {since:.0} s)",
        std::process::id(),
        host.trim()
    )
}

/// Answers, for each of `local`, who holds it.
///
/// # Errors
///
/// A declaration zenoh refuses.
pub fn declare_names(
    session: &zenoh::Session,
    team: &str,
    local: &[AgentId],
    process: &str,
) -> Result<Vec<Queryable<()>>> {
    let text = description(process);
    local
        .iter()
        .map(|&agent| {
            let key = who_key(team, agent);
            let text = text.clone();
            session
                .declare_queryable(&key)
                .callback(move |query| {
                    let _ = query
                        .reply(query.key_expr().clone(), text.as_bytes())
                        .wait();
                })
                .wait()
                .map_err(|e| NetError::Declare {
                    what: format!("the name on {key}"),
                    reason: e.to_string(),
                })
        })
        .collect()
}
