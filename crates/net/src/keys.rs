//! Key expressions: one space per team, `hymas/<team>/...`, with a message's key naming its
//! recipient and its sender (so the direction), and each agent's liveliness token its own.
//!
//! | what | key |
//! |---|---|
//! | a message to one agent | `hymas/blue/to/reasoning/r2/from/master` |
//! | a broadcast to a kind | `hymas/blue/to/reasoning/all/from/reasoning/r1` |
//! | an agent's subscription | `hymas/blue/to/reasoning/r2/**` and `hymas/blue/to/reasoning/all/**` |
//! | an agent's liveliness token | `hymas/blue/alive/reasoning/r2` |
//! | a robot process's echo (round trips) | `hymas/blue/echo/r2` |

use hymas_agents::{AgentId, AgentKind, Recipient, RobotId};

/// The path segment(s) of an agent: `master`, `reasoning/r2`, `actuator/r2`.
pub fn agent_path(agent: AgentId) -> String {
    match agent {
        AgentId::Master => "master".to_owned(),
        AgentId::Reasoning(r) => format!("reasoning/{r}"),
        AgentId::Actuator(r) => format!("actuator/{r}"),
    }
}

fn kind_path(kind: AgentKind) -> &'static str {
    match kind {
        AgentKind::Master => "master",
        AgentKind::Reasoning => "reasoning",
        AgentKind::Actuator => "actuator",
    }
}

/// The key a message from `from` to `to` is put on.
pub fn message_key(team: &str, to: Recipient, from: AgentId) -> String {
    let to = match to {
        Recipient::One(agent) => agent_path(agent),
        Recipient::Broadcast(kind) => format!("{}/all", kind_path(kind)),
    };
    format!("hymas/{team}/to/{to}/from/{}", agent_path(from))
}

/// The subscriptions of agent `to`: its own messages and its kind's broadcasts.
pub fn inbox_keys(team: &str, to: AgentId) -> Vec<String> {
    let own = format!("hymas/{team}/to/{}/**", agent_path(to));
    match to {
        AgentId::Master => vec![own],
        _ => vec![
            own,
            format!("hymas/{team}/to/{}/all/**", kind_path(to.kind())),
        ],
    }
}

/// The liveliness token of `agent`.
pub fn token_key(team: &str, agent: AgentId) -> String {
    format!("hymas/{team}/alive/{}", agent_path(agent))
}

/// Every liveliness token of `team`.
pub fn tokens_of(team: &str) -> String {
    format!("hymas/{team}/alive/**")
}

/// The agent a liveliness key names, if any.
pub fn agent_of_token(team: &str, key: &str) -> Option<AgentId> {
    let rest = key.strip_prefix(&format!("hymas/{team}/alive/"))?;
    let robot = |s: &str| -> Option<RobotId> { s.strip_prefix('r')?.parse().ok().map(RobotId) };
    match rest.split('/').collect::<Vec<_>>().as_slice() {
        ["master"] => Some(AgentId::Master),
        ["reasoning", r] => robot(r).map(AgentId::Reasoning),
        ["actuator", r] => robot(r).map(AgentId::Actuator),
        _ => None,
    }
}

/// The key a robot process answers round-trip queries on.
pub fn echo_key(team: &str, robot: RobotId) -> String {
    format!("hymas/{team}/echo/{robot}")
}

/// Whether `team` can be a key segment: letters, digits, `-` and `_`, 1 to 32 of them.
pub fn valid_team(team: &str) -> bool {
    (1..=32).contains(&team.len())
        && team
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tokens_name_their_agents_and_nothing_else() {
        for agent in [
            AgentId::Master,
            AgentId::Reasoning(RobotId(2)),
            AgentId::Actuator(RobotId(11)),
        ] {
            assert_eq!(
                agent_of_token("blue", &token_key("blue", agent)),
                Some(agent)
            );
        }
        assert_eq!(agent_of_token("blue", "hymas/yellow/alive/master"), None);
        assert_eq!(
            agent_of_token("blue", "hymas/blue/alive/reasoning/x2"),
            None
        );
        assert_eq!(
            agent_of_token("blue", "hymas/blue/alive/reasoning/r2/x"),
            None
        );
    }

    #[test]
    fn a_message_key_names_recipient_then_sender() {
        let to = Recipient::Broadcast(AgentKind::Reasoning);
        let from = AgentId::Reasoning(RobotId(1));
        assert_eq!(
            message_key("blue", to, from),
            "hymas/blue/to/reasoning/all/from/reasoning/r1"
        );
        assert!(!valid_team("blue/x") && !valid_team("") && valid_team("team-7"));
    }
}
