//! The master's strategies and rational rules (condition -> action, with priorities),
//! loaded from TOML and evaluated over named facts.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::check::in_range;
use crate::error::{Error, Result};

/// Named numeric facts the rules are evaluated over (booleans are 0 or 1). The master sets
/// `robots_alive`, `robots_lost`, `tasks_unassigned`, `time` and `cycle`; a
/// [`FactSource`] adds the team's own (say, `ball_in_own_half`).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Facts(BTreeMap<String, f64>);

impl Facts {
    /// No facts.
    pub fn new() -> Self {
        Self::default()
    }

    /// Sets fact `name` to `value`.
    pub fn set(&mut self, name: &str, value: f64) {
        match self.0.get_mut(name) {
            Some(v) => *v = value,
            None => {
                self.0.insert(name.to_owned(), value);
            }
        }
    }

    /// The value of fact `name`, if known.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.0.get(name).copied()
    }
}

/// Supplies the team's own facts to the rules, each cycle.
pub trait FactSource: Send {
    /// Updates `facts` at time `time` (seconds).
    fn update(&mut self, time: f64, facts: &mut Facts);
}

/// A comparison in a condition.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Op {
    /// `<`
    #[serde(rename = "<")]
    Less,
    /// `<=`
    #[serde(rename = "<=")]
    LessOrEqual,
    /// `>`
    #[serde(rename = ">")]
    Greater,
    /// `>=`
    #[serde(rename = ">=")]
    GreaterOrEqual,
    /// `==`
    #[serde(rename = "==")]
    Equal,
    /// `!=`
    #[serde(rename = "!=")]
    NotEqual,
}

/// `fact op value`; false when the fact is unknown.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Condition {
    /// The fact's name.
    pub fact: String,
    /// The comparison.
    pub op: Op,
    /// The value compared with, finite.
    pub value: f64,
}

impl Condition {
    /// Whether the condition holds over `facts`.
    pub fn holds(&self, facts: &Facts) -> bool {
        let Some(x) = facts.get(&self.fact) else {
            return false;
        };
        match self.op {
            Op::Less => x < self.value,
            Op::LessOrEqual => x <= self.value,
            Op::Greater => x > self.value,
            Op::GreaterOrEqual => x >= self.value,
            Op::Equal => x == self.value,
            Op::NotEqual => x != self.value,
        }
    }
}

/// What a rule does when it fires.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Action {
    /// Switch to the named strategy (subject to the minimum interval between changes).
    Strategy(String),
    /// Reassign roles now.
    Reassign,
}

/// A rational rule: when every condition holds, the action. Among the rules that hold, the
/// highest priority fires; at equal priority, the first in the file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rule {
    /// The rule's name, for traces.
    pub name: String,
    /// Higher fires first.
    #[serde(default)]
    pub priority: i32,
    /// Conditions, all of which must hold (none: always).
    #[serde(default)]
    pub when: Vec<Condition>,
    /// The action.
    pub action: Action,
}

/// A strategy: a name and the tasks (roles) it fills.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Strategy {
    /// The strategy's name.
    pub name: String,
    /// The tasks it fills, by name.
    pub tasks: Vec<String>,
}

/// Strategies and rules, checked: the `rules.toml` format of `docs/formats.md`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RuleBook {
    /// Seconds that must pass between two strategy changes (`>= 0`).
    pub min_strategy_interval: f64,
    /// The strategy in force at the start.
    pub initial_strategy: String,
    /// The strategies, at least one.
    #[serde(rename = "strategy")]
    pub strategies: Vec<Strategy>,
    /// The rules.
    #[serde(rename = "rule", default)]
    pub rules: Vec<Rule>,
}

impl RuleBook {
    /// One strategy filling every task in `tasks`, and no rules.
    pub fn single(tasks: &[&str]) -> Self {
        Self {
            min_strategy_interval: 0.0,
            initial_strategy: "default".into(),
            strategies: vec![Strategy {
                name: "default".into(),
                tasks: tasks.iter().map(|t| (*t).to_owned()).collect(),
            }],
            rules: Vec::new(),
        }
    }

    /// Parses and checks a rules file against the team's task names.
    pub fn from_toml(text: &str, task_names: &[&str]) -> Result<Self> {
        let book: RuleBook = toml::from_str(text).map_err(|e| Error::RulesSyntax(e.to_string()))?;
        book.check(task_names)?;
        Ok(book)
    }

    /// Checks names and numbers against the team's task names.
    pub fn check(&self, task_names: &[&str]) -> Result<()> {
        let meaning = |place: String, reason: String| Error::RulesMeaning { place, reason };
        if !in_range(self.min_strategy_interval, 0.0, f64::MAX) {
            return Err(meaning(
                "min_strategy_interval".into(),
                format!(
                    "{} is not a number of seconds >= 0",
                    self.min_strategy_interval
                ),
            ));
        }
        if let Some((k, name)) =
            (task_names.iter().enumerate()).find(|(k, name)| task_names[..*k].contains(name))
        {
            return Err(meaning(
                format!("tasks[{k}]"),
                format!("the task name \"{name}\" is used twice; names must be unique"),
            ));
        }
        if self.strategies.is_empty() {
            return Err(meaning(
                "strategy".into(),
                "give at least one strategy".into(),
            ));
        }
        for (k, s) in self.strategies.iter().enumerate() {
            let place = format!("strategy[{k}] (\"{}\")", s.name);
            if self.strategies[..k].iter().any(|o| o.name == s.name) {
                return Err(meaning(place, "the name is used twice".into()));
            }
            for (j, task) in s.tasks.iter().enumerate() {
                if s.tasks[..j].contains(task) {
                    return Err(meaning(
                        format!("{place}.tasks"),
                        format!("task \"{task}\" is listed twice"),
                    ));
                }
                if !task_names.contains(&task.as_str()) {
                    return Err(meaning(
                        format!("{place}.tasks"),
                        format!("unknown task \"{task}\" (known: {})", task_names.join(", ")),
                    ));
                }
            }
        }
        if self.strategy_index(&self.initial_strategy).is_none() {
            return Err(meaning(
                "initial_strategy".into(),
                format!("unknown strategy \"{}\"", self.initial_strategy),
            ));
        }
        for (k, rule) in self.rules.iter().enumerate() {
            let place = format!("rule[{k}] (\"{}\")", rule.name);
            for (j, c) in rule.when.iter().enumerate() {
                if !c.value.is_finite() {
                    return Err(meaning(
                        format!("{place}.when[{j}].value"),
                        format!("{} is not a finite number", c.value),
                    ));
                }
            }
            if let Action::Strategy(name) = &rule.action
                && self.strategy_index(name).is_none()
            {
                return Err(meaning(
                    format!("{place}.action"),
                    format!("unknown strategy \"{name}\""),
                ));
            }
        }
        Ok(())
    }

    /// The index of the strategy called `name`.
    pub fn strategy_index(&self, name: &str) -> Option<usize> {
        self.strategies.iter().position(|s| s.name == name)
    }

    /// The rule that fires over `facts`: the highest priority among those whose conditions
    /// all hold, the first in the file at equal priority.
    pub fn evaluate(&self, facts: &Facts) -> Option<(usize, &Rule)> {
        let mut best: Option<(usize, &Rule)> = None;
        for (k, rule) in self.rules.iter().enumerate() {
            if rule.when.iter().all(|c| c.holds(facts))
                && best.is_none_or(|(_, b)| rule.priority > b.priority)
            {
                best = Some((k, rule));
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TASKS: &[&str] = &["keeper", "striker", "support"];

    const TEXT: &str = r#"
min_strategy_interval = 2.0
initial_strategy = "balanced"

[[strategy]]
name = "balanced"
tasks = ["keeper", "striker", "support"]

[[strategy]]
name = "defensive"
tasks = ["keeper", "support"]

[[rule]]
name = "few robots"
priority = 10
when = [{ fact = "robots_alive", op = "<", value = 3 }]
action = { strategy = "defensive" }

[[rule]]
name = "otherwise"
priority = 0
action = { strategy = "balanced" }
"#;

    #[test]
    fn highest_priority_rule_that_holds_fires() {
        let book = RuleBook::from_toml(TEXT, TASKS).unwrap();
        let mut facts = Facts::new();
        facts.set("robots_alive", 5.0);
        assert_eq!(book.evaluate(&facts).unwrap().1.name, "otherwise");
        facts.set("robots_alive", 2.0);
        assert_eq!(book.evaluate(&facts).unwrap().1.name, "few robots");
    }

    #[test]
    fn unknown_fact_makes_a_condition_false() {
        let c = Condition {
            fact: "nope".into(),
            op: Op::NotEqual,
            value: 1.0,
        };
        assert!(!c.holds(&Facts::new()));
    }

    #[test]
    fn malformed_toml_is_one_syntax_error() {
        let err = RuleBook::from_toml("min_strategy_interval = [", TASKS).unwrap_err();
        assert!(matches!(err, Error::RulesSyntax(_)), "{err}");
    }

    #[test]
    fn unknown_strategy_in_an_action_is_named() {
        let text = TEXT.replace("strategy = \"defensive\" }", "strategy = \"attack\" }");
        let err = RuleBook::from_toml(&text, TASKS).unwrap_err().to_string();
        assert!(err.contains("rule[0] (\"few robots\").action"), "{err}");
        assert!(err.contains("attack"), "{err}");
    }

    #[test]
    fn unknown_task_and_nan_value_are_errors() {
        let text = TEXT.replace("tasks = [\"keeper\", \"support\"]", "tasks = [\"libero\"]");
        assert!(RuleBook::from_toml(&text, TASKS).is_err());
        let text = TEXT.replace("value = 3", "value = nan");
        let err = RuleBook::from_toml(&text, TASKS).unwrap_err().to_string();
        assert!(err.contains("when[0].value"), "{err}");
    }

    #[test]
    fn a_task_twice_in_a_strategy_or_in_the_team_is_refused() {
        let text = TEXT.replace(
            "tasks = [\"keeper\", \"support\"]",
            "tasks = [\"keeper\", \"keeper\"]",
        );
        let err = RuleBook::from_toml(&text, TASKS).unwrap_err().to_string();
        assert!(err.contains("task \"keeper\" is listed twice"), "{err}");
        let err = RuleBook::from_toml(TEXT, &["keeper", "support", "keeper"])
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("tasks[2]: the task name \"keeper\" is used twice"),
            "{err}"
        );
    }

    #[test]
    fn example_rules_file_parses() {
        let text = include_str!("../../../examples/agents/rules.toml");
        let book = RuleBook::from_toml(text, &["keeper", "striker", "support", "scout"]).unwrap();
        assert!(book.strategies.len() >= 2);
    }
}
