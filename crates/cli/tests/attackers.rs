//! The master learning which robot types attack well (`[team.learning] attackers = true`):
//! a type claimed too poor with the ball is tried as attacker, the attacks are reported
//! per match, the learning goes on across a saved knowledge file and a store as one
//! series, and a team frozen with the knowledge assigns by its verdicts.

use crate::support;

use support::{fresh_dir, hymas, text};

/// Swapped claims (the handlers believed poor), learning attackers only, one minute of
/// trial.
const LEARNING: &str = "[team.claimed_ball_control]\nhandler = 0.4\nsprinter = 0.9\n\n\
                        [team.learning]\nshots = false\nattackers = true\ntrial_minutes = 1.0\n";

/// `hymas --config CONFIG match --minutes 2 ARGS --json`'s JSON, which must succeed.
fn played(config: &std::path::Path, args: &[&str]) -> serde_json::Value {
    support::match_json(config, "2", args)
}

fn slice(list: &serde_json::Value, range: std::ops::Range<usize>) -> serde_json::Value {
    list.as_array().expect("a list")[range].to_vec().into()
}

#[test]
fn the_master_tries_a_type_claimed_poor_and_its_knowledge_goes_on_and_freezes() {
    let dir = fresh_dir("attackers");
    let config = dir.join("learn.toml");
    std::fs::write(&config, LEARNING).unwrap();
    let knowledge = dir.join("knowledge.json");
    let path = knowledge.to_str().unwrap();

    let figure = dir.join("learning.svg");
    let figure = figure.to_str().unwrap();
    let whole = played(
        &config,
        &[
            "--series",
            "6",
            "--learn",
            "--learning-figure",
            figure,
            "--compare-window",
            "2",
        ],
    );
    // The same team frozen at its start plays beside it, compared over 2 matches an end.
    let arm = &whole["comparison"][0];
    assert_eq!(arm["arm"], "frozen geometric");
    assert_eq!(
        (
            arm["first"]["matches"].as_u64(),
            arm["last"]["matches"].as_u64()
        ),
        (Some(2), Some(2))
    );
    assert_eq!(arm["last"]["paired_goal_difference"]["n"], 2);
    let learning = &whole["learning"]["by_match"];
    // On trial from the first match, the handlers are qualified for the attack.
    assert_eq!(learning[0]["attacker_ball_control"]["handler"], 0.5);
    assert!(
        learning[0]["attack_minutes"].as_f64().unwrap() > 1.0,
        "{learning}"
    );
    // Two minutes a match, one of trial: by the end every type that attacked is judged,
    // and some verdict changed a belief after the first match.
    let revisions: u64 = (1..6)
        .map(|k| learning[k]["ability_revisions"].as_u64().unwrap_or(0))
        .sum();
    assert!(revisions > 0, "{learning}");

    // Saved after four matches, the knowledge goes on as the whole series.
    let first = played(
        &config,
        &["--series", "4", "--learn", "--save-knowledge", path],
    );
    assert_eq!(first["by_match"], slice(&whole["by_match"], 0..4));
    let saved: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&knowledge).unwrap()).unwrap();
    assert!(saved.get("model").is_none(), "no shots learned, no model");
    assert!(!saved["attacks"].as_array().unwrap().is_empty());
    let verdicts = &saved["attackers"];
    assert_eq!(
        verdicts.as_object().unwrap().keys().collect::<Vec<_>>(),
        ["handler", "sprinter", "standard"]
    );
    let rest = played(
        &config,
        &[
            "--series",
            "2",
            "--seed",
            "5",
            "--learn",
            "--knowledge",
            path,
        ],
    );
    assert_eq!(rest["by_match"], slice(&whole["by_match"], 4..6));
    assert_eq!(
        rest["learning"]["by_match"][1]["attacker_ball_control"],
        learning[5]["attacker_ball_control"]
    );

    frozen_and_stored(&dir, (&config, path), &whole);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Blue frozen with the knowledge at `path`, learned with `config`, plays by its verdicts
/// and a hymas yellow by the config's; a stored series resumes to the end of `whole`.
fn frozen_and_stored(
    dir: &std::path::Path,
    (config, path): (&std::path::Path, &str),
    whole: &serde_json::Value,
) {
    let saved: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let frozen = played(
        config,
        &["--series", "2", "--seed", "7", "--knowledge", path],
    );
    let mut told = String::from("[team.claimed_ball_control]\nhandler = 0.4\nsprinter = 0.9\n");
    told.push_str("\n[team.attacker_ball_control]\n");
    for (name, estimate) in saved["attackers"].as_object().unwrap() {
        told.push_str(&format!("{name} = {}\n", estimate["attacker_ball_control"]));
    }
    let beliefs = dir.join("beliefs.toml");
    std::fs::write(&beliefs, told).unwrap();
    let as_told = played(&beliefs, &["--series", "2", "--seed", "7"]);
    assert_eq!(frozen["by_match"], as_told["by_match"]);
    assert!(frozen.get("learning").is_none());
    // The knowledge changes the team: frozen at its start, the handlers never attack.
    let start = played(config, &["--series", "2", "--seed", "7"]);
    assert_ne!(frozen["by_match"], start["by_match"]);
    // Against hymas only blue plays by the knowledge: the same beliefs given to both sides
    // play otherwise.
    let against_hymas = ["--series", "2", "--seed", "7", "--yellow", "hymas"];
    let mut with_knowledge = against_hymas.to_vec();
    with_knowledge.extend(["--knowledge", path]);
    assert_ne!(
        played(config, &with_knowledge)["by_match"],
        played(&beliefs, &against_hymas)["by_match"]
    );

    // A stored series resumes with the attacks of the matches already stored.
    let db = dir.join("store.db");
    let db = db.to_str().unwrap();
    played(config, &["--series", "3", "--learn", "--db", db]);
    let resumed = played(config, &["--series", "6", "--learn", "--db", db]);
    assert_eq!(resumed["resumed"], 3);
    assert_eq!(resumed["by_match"], whole["by_match"]);
    assert_eq!(
        resumed["learning"]["by_match"],
        whole["learning"]["by_match"]
    );
}

#[test]
fn a_team_that_learns_nothing_or_a_belief_for_an_unknown_type_is_refused_by_key() {
    let dir = std::env::temp_dir().join(format!("hymas-attackers-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (toml, key) in [
        (
            "[team.learning]\nshots = false\n",
            "team.learning.shots: the team must learn something",
        ),
        (
            "[team.attacker_ball_control]\nstriker = 0.5\n",
            "team.attacker_ball_control.striker: no founding robot is a striker",
        ),
        (
            "[team.attacker_ball_control]\nhandler = 2.0\n",
            "team.attacker_ball_control.handler: must be a ball control from 0 to 1",
        ),
        (
            "[team.learning]\nattackers = true\ntrial_minutes = 0\n",
            "team.learning.trial_minutes: must be 0.1 to 1000 minutes",
        ),
    ] {
        let config = dir.join("bad.toml");
        std::fs::write(&config, toml).unwrap();
        let out = hymas(&["--config", config.to_str().unwrap(), "match"]);
        let stderr = text(&out.stderr);
        assert!(
            !out.status.success() && stderr.contains(key),
            "{toml}: {stderr}"
        );
    }
    let out = hymas(&["match", "--series", "4", "--learn", "--compare-window", "2"]);
    let stderr = text(&out.stderr);
    assert!(
        !out.status.success() && stderr.contains("--compare-window sizes the comparison"),
        "{stderr}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
