//! The text formats: the `--config` TOML, the master's rules TOML and the viewer's live
//! commands.

use hymas_agents::{Facts, RuleBook};
use hymas_lab::config::Config;
use hymas_sim::{League, Lineup, World};
use hymas_team::matches::{Failure, Join, TeamKind, parse_duration};
use hymas_viewer::{ChaseFactory, Command, Session, parse_command};

/// `hymas --config FILE`: [`Config::parse`], with every crate's validation. An accepted
/// config prints as TOML that parses back to the same config, and a world built from its
/// `[sim]` section steps without panicking.
pub fn config_toml(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(config) = Config::parse(text, "fuzz.toml") else {
        return;
    };
    let printed = toml::to_string(&config).expect("an accepted config prints as TOML");
    let again = Config::parse(&printed, "printed.toml")
        .unwrap_or_else(|e| panic!("the printed config is refused: {e:#}\n{printed}"));
    let reprinted = toml::to_string(&again).expect("prints again");
    assert_eq!(printed, reprinted, "the config changed on the way back");
    let _ = config.experiment().arena();
    for league in [League::Small, League::Middle] {
        // A validated [sim] section must give a world or an error, never a panic.
        if let Ok(mut world) = World::new(&config.sim, league, &Lineup::uniform(2), 1) {
            let _ = world.step(&[]);
        }
    }
}

/// The soccer team's task names, which a rules file's strategies fill.
fn soccer_tasks() -> Vec<&'static str> {
    hymas_team::master::ROLES
        .iter()
        .map(|r| r.role.name())
        .collect()
}

/// A rules file (`hymas_agents::RuleBook::from_toml`) against the soccer team's tasks. An
/// accepted book prints as TOML that reads back equal, and evaluates over facts.
pub fn rules_toml(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let tasks = soccer_tasks();
    let Ok(book) = RuleBook::from_toml(text, &tasks) else {
        return;
    };
    let printed = toml::to_string(&book).expect("an accepted rule book prints as TOML");
    let again = RuleBook::from_toml(&printed, &tasks)
        .unwrap_or_else(|e| panic!("the printed rules are refused: {e}\n{printed}"));
    assert_eq!(book, again, "the rules changed on the way back:\n{printed}");
    let mut facts = Facts::new();
    for (k, rule) in book.rules.iter().enumerate() {
        for c in &rule.when {
            facts.set(&c.fact, c.value + k as f64);
        }
    }
    if let Some((k, rule)) = book.evaluate(&facts) {
        assert_eq!(&book.rules[k], rule);
    }
}

/// The token the fuzzed commands must carry.
const TOKEN: &str = "fuzz-token";

/// A live command from the viewer's page (`hymas_viewer::parse_command`), with its token.
/// An accepted command written back as JSON with the token reads back equal, and a session
/// (on the chase, the simulator without a team) carries it out without panicking.
pub fn viewer_command(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(command) = parse_command(text, TOKEN) else {
        return;
    };
    let mut value = serde_json::to_value(&command).expect("a command is JSON");
    value
        .as_object_mut()
        .expect("a command is a JSON object")
        .insert("token".into(), TOKEN.into());
    let again = parse_command(&value.to_string(), TOKEN)
        .unwrap_or_else(|e| panic!("the written command is refused: {e}\n{value}"));
    assert_eq!(command, again, "the command changed on the way back");
    if let Command::Start { settings } = &command {
        // What the soccer teams' factory reads of the settings, as `hymas match` flags.
        if let Some((blue, yellow)) = settings.teams.split_once('-') {
            let _ = blue.parse::<TeamKind>();
            let _ = yellow.parse::<TeamKind>();
        }
        for part in settings.failures.split(',').map(str::trim) {
            let _ = part.parse::<Failure>();
            let _ = part.parse::<Join>();
            let _ = parse_duration(part);
        }
    }
    let factory = ChaseFactory::default();
    let mut session = Session::default();
    let starts = matches!(command, Command::Start { .. });
    session.command(&factory, command);
    if starts {
        session.command(&factory, Command::Step);
        session.command(&factory, Command::Reset);
    }
}
