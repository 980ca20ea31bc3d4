//! zenoh's access control for a team, built from its certificates' common names
//! ([`crate::certs`]). zenoh filters what a process *receives* from each peer (the ingress
//! flow), by the name in the peer's certificate, so every process carries the whole team's
//! rules: whatever a peer sends that its rules do not allow is dropped inside zenoh, before
//! hymas sees it. Everything not allowed is denied (`default_permission: deny`), `delete`
//! included, which no agent uses. With that default zenoh filters what a process sends as
//! well: it may send anything of the team's to a peer of the team (the receiver judges),
//! nothing to a peer whose name is none of the team's.
//!
//! | who | may |
//! |---|---|
//! | the master (`hymas.T.master`) | put as the master; subscribe to its inbox; hold its token; answer its name and the team's roster; ask every robot's echo, every agent's name and the roster |
//! | robot N (`hymas.T.rN`) | put as robot N's agents; subscribe to their inboxes and their kinds' broadcasts; hold their tokens; answer its own echo and names; ask every agent's name and the master's roster |
//! | both | watch and ask the team's tokens (`liveliness_query`, `declare_liveliness_subscriber`) |

use serde_json::{Value, json};

use crate::certs::{Holder, Identity, MAX_ROBOT};

/// Every message kind zenoh filters.
const ALL_MESSAGES: [&str; 9] = [
    "put",
    "delete",
    "declare_subscriber",
    "declare_queryable",
    "query",
    "reply",
    "liveliness_token",
    "liveliness_query",
    "declare_liveliness_subscriber",
];

/// One rule: what messages on which keys, received from the subject.
fn rule(id: &str, messages: &[&str], key_exprs: &[String]) -> Value {
    json!({
        "id": id,
        "messages": messages,
        "flows": ["ingress"],
        "permission": "allow",
        "key_exprs": key_exprs,
    })
}

/// The keys and rules of one holder of `team`, with the id prefix `who`.
fn rules_of(team: &str, holder: Holder, who: &str) -> Vec<Value> {
    let t = format!("hymas/{team}");
    let mut rules = vec![
        json!({
            "id": format!("{who}-send"),
            "messages": ALL_MESSAGES,
            "flows": ["egress"],
            "permission": "allow",
            "key_exprs": [format!("{t}/**")],
        }),
        rule(
            &format!("{who}-watch"),
            &["declare_liveliness_subscriber", "liveliness_query"],
            &[format!("{t}/alive/**")],
        ),
    ];
    match holder {
        Holder::Master => {
            rules.push(rule(
                &format!("{who}-put"),
                &["put"],
                &[format!("{t}/to/*/*/from/master")],
            ));
            rules.push(rule(
                &format!("{who}-sub"),
                &["declare_subscriber"],
                &[format!("{t}/to/master/**")],
            ));
            rules.push(rule(
                &format!("{who}-token"),
                &["liveliness_token"],
                &[format!("{t}/alive/master")],
            ));
            rules.push(rule(
                &format!("{who}-ask"),
                &["query"],
                &[
                    format!("{t}/echo/*"),
                    format!("{t}/who/**"),
                    format!("{t}/roster"),
                ],
            ));
            rules.push(rule(
                &format!("{who}-answer"),
                &["declare_queryable", "reply"],
                &[format!("{t}/who/master"), format!("{t}/roster")],
            ));
        }
        Holder::Robot(n) => {
            let agents = [format!("reasoning/r{n}"), format!("actuator/r{n}")];
            let mut put = Vec::new();
            for agent in &agents {
                put.push(format!("{t}/to/master/from/{agent}"));
                put.push(format!("{t}/to/*/*/from/{agent}"));
            }
            rules.push(rule(&format!("{who}-put"), &["put"], &put));
            let mut inboxes: Vec<String> =
                agents.iter().map(|a| format!("{t}/to/{a}/**")).collect();
            inboxes.extend([
                format!("{t}/to/reasoning/all/**"),
                format!("{t}/to/actuator/all/**"),
            ]);
            rules.push(rule(
                &format!("{who}-sub"),
                &["declare_subscriber"],
                &inboxes,
            ));
            let tokens: Vec<String> = agents.iter().map(|a| format!("{t}/alive/{a}")).collect();
            rules.push(rule(
                &format!("{who}-token"),
                &["liveliness_token"],
                &tokens,
            ));
            rules.push(rule(
                &format!("{who}-ask"),
                &["query"],
                &[format!("{t}/who/**"), format!("{t}/roster")],
            ));
            let mut answers = vec![format!("{t}/echo/r{n}")];
            answers.extend(agents.iter().map(|a| format!("{t}/who/{a}")));
            rules.push(rule(
                &format!("{who}-answer"),
                &["declare_queryable", "reply"],
                &answers,
            ));
        }
        Holder::Authority => {}
    }
    rules
}

/// The `access_control` section of every process of `team`.
pub fn access_control(team: &str) -> Value {
    let holders = std::iter::once(Holder::Master).chain((0..=MAX_ROBOT).map(Holder::Robot));
    let mut rules = Vec::new();
    let mut subjects = Vec::new();
    let mut policies = Vec::new();
    for holder in holders {
        let identity = Identity {
            team: team.to_owned(),
            holder,
        };
        let who = match holder {
            Holder::Robot(n) => format!("r{n}"),
            _ => "master".to_owned(),
        };
        let ours = rules_of(team, holder, &who);
        policies.push(json!({
            "id": format!("{who}-policy"),
            "subjects": [who],
            "rules": ours.iter().map(|r| r["id"].clone()).collect::<Vec<_>>(),
        }));
        rules.extend(ours);
        subjects.push(json!({
            "id": who,
            "cert_common_names": [identity.common_name()],
        }));
    }
    json!({
        "enabled": true,
        "default_permission": "deny",
        "rules": rules,
        "subjects": subjects,
        "policies": policies,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zenoh_takes_the_rules_of_a_team() {
        let mut config = zenoh::Config::default();
        let acl = access_control("blue").to_string();
        config
            .insert_json5("access_control", &acl)
            .unwrap_or_else(|e| panic!("{e}: {acl}"));
        let back = config.get_json("access_control/subjects").unwrap();
        assert!(back.contains("hymas.blue.r6") && back.contains("hymas.blue.master"));
        assert!(!back.contains("hymas.blue.r7"), "{back}");
    }
}
