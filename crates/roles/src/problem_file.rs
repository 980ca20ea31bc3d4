//! The JSON problem format read by `hymas roles solve` (documented in `docs/formats.md`): every
//! mistake is reported as one sentence naming its place, before any work.

use std::collections::BTreeMap;

use serde::Deserialize;
use serde_json::Value;

use crate::ability::AbilitySet;
use crate::error::{Error, Result};
use crate::lsap::MAX_MAGNITUDE;
use crate::matrix::Matrix;
use crate::problem::Problem;
use crate::qualification::Qualification;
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
}

impl RawFile {
    fn into_problem(self) -> Result<ProblemFile> {
        let mut names = Vec::new();
        let mut values = Vec::new();
        for (k, entry) in self.abilities.iter().enumerate() {
            let place = format!("abilities[{k}]");
            match entry {
                Value::String(name) => {
                    names.push(name.clone());
                    values.push(1.0);
                }
                Value::Object(fields) => {
                    let name = fields.get("name").and_then(Value::as_str);
                    let value = fields.get("value").map_or(Some(1.0), Value::as_f64);
                    let unknown = fields.keys().find(|key| *key != "name" && *key != "value");
                    match (name, value, unknown) {
                        (Some(name), Some(value), None) => {
                            names.push(name.to_owned());
                            values.push(value);
                        }
                        _ => {
                            return Err(expected(
                                &place,
                                "a name or {\"name\": ..., \"value\": number}",
                            ));
                        }
                    }
                }
                _ => {
                    return Err(expected(
                        &place,
                        "a name or {\"name\": ..., \"value\": number}",
                    ));
                }
            }
        }
        let abilities = AbilitySet::new(names)?.with_values(&values)?;

        let mut tasks = Vec::with_capacity(self.tasks.len());
        for (k, raw) in self.tasks.iter().enumerate() {
            let place = format!("tasks[{k}] (\"{}\").stages", raw.name);
            let requirements = stage_matrix(&raw.stages, &abilities, &place)?;
            tasks.push(Task::new(raw.name.clone(), requirements).with_tier(raw.tier));
        }
        let task_index = |name: &str| tasks.iter().position(|t| t.name() == name);

        let mut robots = Vec::with_capacity(self.robots.len());
        for (k, raw) in self.robots.iter().enumerate() {
            let place = format!("robots[{k}] (\"{}\")", raw.name);
            if let Some(task) = raw.tasks.keys().find(|name| task_index(name).is_none()) {
                return Err(Error::UnknownName {
                    place: format!("{place}.tasks"),
                    kind: "task",
                    name: task.clone(),
                });
            }
            let everywhere = match &raw.abilities {
                Some(row) => Some(stage_row(row, &abilities, &format!("{place}.abilities"))?),
                None => None,
            };
            let mut matrices = Vec::with_capacity(tasks.len());
            for task in &tasks {
                let matrix = match (raw.tasks.get(task.name()), &everywhere) {
                    (Some(stages), _) => stage_matrix(
                        stages,
                        &abilities,
                        &format!("{place}.tasks.{}", task.name()),
                    )?,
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
            robots.push(Robot::new(raw.name.clone(), matrices));
        }
        let problem =
            Problem::new(abilities, tasks, robots)?.with_qualification(self.qualification);

        let table = |rows: &[Vec<f64>], place: &str| -> Result<Matrix> {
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
            let magnitude = matrix
                .as_slice()
                .iter()
                .position(|x| x.abs() > MAX_MAGNITUDE);
            if let Some(k) = magnitude {
                return Err(Error::OutOfRange {
                    place: format!("{place}[{}][{}]", k / matrix.cols(), k % matrix.cols()),
                    value: matrix.as_slice()[k],
                    limit: MAX_MAGNITUDE,
                });
            }
            Ok(matrix)
        };
        let reward = table(&self.reward, "reward")?;
        let cost = table(&self.cost, "cost")?;

        let mut current = Vec::with_capacity(self.current.len());
        for (k, pair) in self.current.into_iter().enumerate() {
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
            current.push((pair.robot, pair.task));
        }
        let place = "switching_bonus".to_owned();
        if self.switching_bonus < 0.0 {
            return Err(Error::Negative {
                place,
                value: self.switching_bonus,
            });
        }
        Ok(ProblemFile {
            problem,
            reward,
            cost,
            current,
            switching_bonus: self.switching_bonus,
        })
    }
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
    if let Some(j) = weights.iter().position(|&w| w < 0.0) {
        let name = &abilities.names()[j];
        return Err(Error::Negative {
            place: format!("{place}, ability \"{name}\""),
            value: weights[j],
        });
    }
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
