//! The JSON problem format read by `hymas roles solve` (documented in `docs/formats.md`): every
//! mistake is reported as one sentence naming its place, before any work.

use std::collections::BTreeMap;

use serde::Deserialize;
use serde_json::Value;

use crate::ability::AbilitySet;
use crate::assigner::RoleAssigner;
use crate::error::{Error, Result};
use crate::matrix::Matrix;
use crate::problem::Problem;
use crate::qualification::Qualification;
use crate::range::{Range, check, check_all};
use crate::report::Report;
use crate::robot::Robot;
use crate::task::Task;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    #[serde(default)]
    qualification: Qualification,
    abilities: Vec<Value>,
    tasks: Vec<RawTask>,
    robots: Vec<RawRobot>,
    reward: Vec<Vec<f64>>,
    cost: Vec<Vec<f64>>,
    #[serde(default)]
    current: Vec<RawPair>,
    #[serde(default)]
    switching_bonus: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTask {
    name: String,
    #[serde(default)]
    tier: u32,
    stages: Vec<Value>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRobot {
    name: String,
    #[serde(default)]
    abilities: Option<Value>,
    #[serde(default)]
    tasks: BTreeMap<String, Vec<Value>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPair {
    robot: String,
    task: String,
}

/// A problem read from JSON, with its reward and cost tables (robots x tasks) and the
/// hysteresis settings.
#[derive(Debug, Clone, PartialEq)]
pub struct ProblemFile {
    /// Abilities, tasks and robots.
    pub problem: Problem,
    /// f(rewd) per (robot, task).
    pub reward: Matrix,
    /// f(cost) per (robot, task).
    pub cost: Matrix,
    /// The assignment in force, as (robot, task) names; empty when none.
    pub current: Vec<(String, String)>,
    /// The switching bonus for current pairs, `>= 0`.
    pub switching_bonus: f64,
}

impl ProblemFile {
    /// Parses and checks a problem in the JSON format.
    pub fn from_json(text: &str) -> Result<Self> {
        let mut deserializer = serde_json::Deserializer::from_str(text);
        let raw: RawFile =
            serde_path_to_error::deserialize(&mut deserializer).map_err(|error| {
                let path = error.path().to_string();
                let inner = error.into_inner();
                if path == "." || path.is_empty() {
                    Error::Json(inner.to_string())
                } else {
                    Error::Json(format!("`{path}`: {inner}"))
                }
            })?;
        raw.into_problem()
    }

    /// The assignment of greatest total benefit for the file's reward and cost, the
    /// current pairs favoured by the switching bonus, explained.
    pub fn solve(self) -> Result<Report> {
        let evaluation = self.problem.evaluate(&self.reward, &self.cost)?;
        let mut assigner = RoleAssigner::new(self.switching_bonus)?;
        assigner.set_current(self.current);
        let assignment = assigner.reassign(&self.problem, &evaluation)?;
        Ok(Report::new(&self.problem, &evaluation, &assignment))
    }
}

impl RawFile {
    fn into_problem(self) -> Result<ProblemFile> {
        let abilities = ability_set(&self.abilities)?;
        let tasks = (self.tasks.iter().enumerate())
            .map(|(k, raw)| raw.task(k, &abilities))
            .collect::<Result<Vec<_>>>()?;
        let robots = (self.robots.iter().enumerate())
            .map(|(k, raw)| raw.robot(k, &abilities, &tasks))
            .collect::<Result<Vec<_>>>()?;
        let problem =
            Problem::new(abilities, tasks, robots)?.with_qualification(self.qualification);
        let reward = table(&problem, &self.reward, "reward")?;
        let cost = table(&problem, &self.cost, "cost")?;
        let current = current_pairs(&problem, self.current)?;
        check(self.switching_bonus, Range::Weight, || {
            "switching_bonus".to_owned()
        })?;
        Ok(ProblemFile {
            problem,
            reward,
            cost,
            current,
            switching_bonus: self.switching_bonus,
        })
    }
}

/// The ability set from `abilities`: each entry a name or `{"name": ..., "value": number}`.
fn ability_set(entries: &[Value]) -> Result<AbilitySet> {
    let mut names = Vec::new();
    let mut values = Vec::new();
    for (k, entry) in entries.iter().enumerate() {
        let (name, value) = match entry {
            Value::String(name) => (Some(name.as_str()), Some(1.0)),
            Value::Object(fields) if fields.keys().all(|key| key == "name" || key == "value") => (
                fields.get("name").and_then(Value::as_str),
                fields.get("value").map_or(Some(1.0), Value::as_f64),
            ),
            _ => (None, None),
        };
        let (Some(name), Some(value)) = (name, value) else {
            return Err(expected(
                &format!("abilities[{k}]"),
                "a name or {\"name\": ..., \"value\": number}",
            ));
        };
        names.push(name.to_owned());
        values.push(value);
    }
    AbilitySet::new(names)?.with_values(&values)
}

impl RawTask {
    /// Task `k` of the file.
    fn task(&self, k: usize, abilities: &AbilitySet) -> Result<Task> {
        let place = format!("tasks[{k}] (\"{}\").stages", self.name);
        let requirements = stage_matrix(&self.stages, abilities, &place)?;
        Ok(Task::new(self.name.clone(), requirements).with_tier(self.tier))
    }
}

impl RawRobot {
    /// Robot `k` of the file, with one ability matrix per task: its own for the task, or
    /// its `abilities` row at every stage.
    fn robot(&self, k: usize, abilities: &AbilitySet, tasks: &[Task]) -> Result<Robot> {
        let place = format!("robots[{k}] (\"{}\")", self.name);
        let known = |name: &String| tasks.iter().any(|t| t.name() == name);
        if let Some(task) = self.tasks.keys().find(|name| !known(name)) {
            return Err(Error::UnknownName {
                place: format!("{place}.tasks"),
                kind: "task",
                name: task.clone(),
            });
        }
        let everywhere = match &self.abilities {
            Some(row) => Some(stage_row(row, abilities, &format!("{place}.abilities"))?),
            None => None,
        };
        let mut matrices = Vec::with_capacity(tasks.len());
        for task in tasks {
            let matrix = match (self.tasks.get(task.name()), &everywhere) {
                (Some(stages), _) => {
                    stage_matrix(stages, abilities, &format!("{place}.tasks.{}", task.name()))?
                }
                (None, Some(row)) => {
                    let rows = vec![row.clone(); task.stages()];
                    Matrix::from_rows(&rows, &format!("{place}.abilities"))?
                }
                (None, None) => {
                    return Err(Error::Json(format!(
                        "{place}: no abilities for task \"{}\"; give `abilities` or `tasks.{}`",
                        task.name(),
                        task.name()
                    )));
                }
            };
            matrices.push(matrix);
        }
        Ok(Robot::new(self.name.clone(), matrices))
    }
}

/// A reward or cost table of `problem`: robots x tasks, every entry one the solver takes.
fn table(problem: &Problem, rows: &[Vec<f64>], place: &str) -> Result<Matrix> {
    let matrix = Matrix::from_rows(rows, place)?;
    let (robots, tasks) = (problem.robots().len(), problem.tasks().len());
    // An empty table is 0 x 0 whatever the tasks; accept it when there are no robots.
    let empty_ok = robots == 0 && matrix.rows() == 0;
    if !empty_ok && (matrix.rows() != robots || matrix.cols() != tasks) {
        return Err(Error::Shape {
            place: format!("{place} (robots x tasks)"),
            rows: matrix.rows(),
            cols: matrix.cols(),
            expected_rows: robots,
            expected_cols: tasks,
        });
    }
    check_all(matrix.as_slice(), Range::Solvable, |k| {
        format!("{place}[{}][{}]", k / matrix.cols(), k % matrix.cols())
    })?;
    Ok(matrix)
}

/// The assignment in force, each pair naming a robot and a task of `problem`.
fn current_pairs(problem: &Problem, pairs: Vec<RawPair>) -> Result<Vec<(String, String)>> {
    let mut current = Vec::with_capacity(pairs.len());
    for (k, pair) in pairs.into_iter().enumerate() {
        let place = format!("current[{k}]");
        if problem.robot_index(&pair.robot).is_none() {
            return Err(Error::UnknownName {
                place,
                kind: "robot",
                name: pair.robot,
            });
        }
        if problem.task_index(&pair.task).is_none() {
            return Err(Error::UnknownName {
                place,
                kind: "task",
                name: pair.task,
            });
        }
        if let Some(j) = current.iter().position(|(robot, _)| *robot == pair.robot) {
            return Err(Error::Json(format!(
                "{place}: robot \"{}\" already has task \"{}\" in current[{j}]; a robot \
                 holds one task",
                pair.robot, current[j].1
            )));
        }
        current.push((pair.robot, pair.task));
    }
    Ok(current)
}

fn expected(place: &str, what: &str) -> Error {
    Error::Json(format!("{place}: expected {what}"))
}

/// A matrix from stage rows, each a list (one weight per ability, in order) or an object
/// (ability name -> weight, others 0).
fn stage_matrix(stages: &[Value], abilities: &AbilitySet, place: &str) -> Result<Matrix> {
    let rows = (stages.iter().enumerate())
        .map(|(i, row)| stage_row(row, abilities, &format!("{place}[{i}]")))
        .collect::<Result<Vec<_>>>()?;
    if rows.is_empty() {
        return Err(Error::Json(format!(
            "{place}: has no stages; give at least one"
        )));
    }
    Matrix::from_rows(&rows, place)
}

fn stage_row(row: &Value, abilities: &AbilitySet, place: &str) -> Result<Vec<f64>> {
    let weights = match row {
        Value::Array(items) => {
            if items.len() != abilities.len() {
                return Err(Error::Json(format!(
                    "{place}: has {} weights, expected {} (one per ability)",
                    items.len(),
                    abilities.len()
                )));
            }
            (items.iter().enumerate())
                .map(|(j, item)| {
                    item.as_f64()
                        .ok_or_else(|| expected(&format!("{place}[{j}]"), "a number"))
                })
                .collect::<Result<Vec<f64>>>()?
        }
        Value::Object(fields) => {
            let mut weights = vec![0.0; abilities.len()];
            for (name, item) in fields {
                let Some(j) = abilities.index_of(name) else {
                    return Err(Error::UnknownName {
                        place: place.to_owned(),
                        kind: "ability",
                        name: name.clone(),
                    });
                };
                weights[j] = item
                    .as_f64()
                    .ok_or_else(|| expected(&format!("{place}.{name}"), "a number"))?;
            }
            weights
        }
        _ => {
            return Err(expected(
                place,
                "a list of weights or an object {ability: weight}",
            ));
        }
    };
    check_all(&weights, Range::Weight, |j| {
        format!("{place}, ability \"{}\"", abilities.names()[j])
    })?;
    Ok(weights)
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINIMAL: &str = r#"{
        "abilities": ["speed", "kick"],
        "tasks": [{"name": "striker", "stages": [[0.5, 0.5]]}],
        "robots": [{"name": "a", "abilities": [1, 1]}],
        "reward": [[2]], "cost": [[1]]
    }"#;

    fn error_of(text: &str) -> String {
        ProblemFile::from_json(text).unwrap_err().to_string()
    }

    #[test]
    fn minimal_file_parses() {
        let file = ProblemFile::from_json(MINIMAL).unwrap();
        assert_eq!(file.problem.robots().len(), 1);
    }

    #[test]
    fn negative_weight_names_task_stage_and_ability() {
        let text = MINIMAL.replace("[[0.5, 0.5]]", "[[0.5, -0.5]]");
        let message = error_of(&text);
        assert!(
            message.contains("tasks[0] (\"striker\").stages[0]") && message.contains("kick"),
            "{message}"
        );
    }

    #[test]
    fn unknown_ability_name_is_named() {
        let text = MINIMAL.replace("[[0.5, 0.5]]", r#"[{"shooting": 1}]"#);
        assert!(error_of(&text).contains("unknown ability \"shooting\""));
    }

    #[test]
    fn a_robot_with_two_current_tasks_is_refused() {
        let text = MINIMAL.replace(
            r#""reward": [[2]], "cost": [[1]]"#,
            r#""tasks": [{"name": "striker", "stages": [[0.5, 0.5]]}, {"name": "keeper", "stages": [[0.5, 0.5]]}],
               "reward": [[2, 1]], "cost": [[1, 1]],
               "current": [{"robot": "a", "task": "striker"}, {"robot": "a", "task": "keeper"}]"#,
        ).replace(r#""tasks": [{"name": "striker", "stages": [[0.5, 0.5]]}],"#, "");
        let error = error_of(&text);
        assert!(
            error.contains("current[1]: robot \"a\" already has task \"striker\" in current[0]"),
            "{error}"
        );
    }

    #[test]
    fn unknown_task_name_in_robot_is_named() {
        let text = MINIMAL.replace(
            r#""abilities": [1, 1]}"#,
            r#""tasks": {"keeper": [[1, 1]]}}"#,
        );
        assert!(
            error_of(&text).contains("unknown task \"keeper\""),
            "{}",
            error_of(&text)
        );
    }

    #[test]
    fn ragged_reward_table_is_named() {
        let text = MINIMAL.replace(r#""reward": [[2]]"#, r#""reward": [[2, 3]]"#);
        assert!(
            error_of(&text).contains("reward (robots x tasks)"),
            "{}",
            error_of(&text)
        );
    }

    #[test]
    fn nan_is_a_json_error_with_position() {
        let text = MINIMAL.replace(r#""cost": [[1]]"#, r#""cost": [[NaN]]"#);
        assert!(error_of(&text).contains("line"), "{}", error_of(&text));
    }

    #[test]
    fn huge_reward_is_refused_naming_the_cell() {
        let text = MINIMAL.replace(r#""reward": [[2]]"#, r#""reward": [[1e300]]"#);
        assert!(
            error_of(&text).contains("reward[0][0]"),
            "{}",
            error_of(&text)
        );
    }

    #[test]
    fn wrong_type_names_the_key_path() {
        let text = MINIMAL.replace(
            r#""name": "striker""#,
            r#""name": "striker", "tier": "first""#,
        );
        assert!(
            error_of(&text).contains("tasks[0].tier"),
            "{}",
            error_of(&text)
        );
    }
}
