//! Property tests: a problem written in the JSON format of `hymas roles solve` (rows as
//! lists or as objects) reads back as the problem built directly, numbers bit for bit, and
//! is solved.

use hymas_roles::{AbilitySet, Matrix, Problem, ProblemFile, Qualification, Robot, Task};
use proptest::prelude::*;
use serde_json::{Map, Value, json};

/// A robot's ability row, and its own stages for task 0 when given.
type RobotSpec = (Vec<f64>, Option<Vec<Vec<f64>>>);

/// A problem as plain data: every name derived from its index, so names are unique.
#[derive(Debug, Clone)]
struct Spec {
    values: Vec<f64>,
    /// (tier, stages) per task.
    tasks: Vec<(u32, Vec<Vec<f64>>)>,
    robots: Vec<RobotSpec>,
    reward: Vec<Vec<f64>>,
    cost: Vec<Vec<f64>>,
    weighted: bool,
    as_objects: bool,
    current: bool,
    bonus: f64,
}

fn spec() -> impl Strategy<Value = Spec> {
    (1..4usize, 1..4usize, 1..4usize).prop_flat_map(|(n, t, r)| {
        let row = move || prop::collection::vec(0.0..2.0f64, n);
        let stages = move || prop::collection::vec(row(), 1..3);
        let table = move || prop::collection::vec(prop::collection::vec(-1e3..1e3f64, t), r);
        (
            prop::collection::vec(0.1..10.0f64, n),
            prop::collection::vec((0..3u32, stages()), t),
            prop::collection::vec((row(), prop::option::of(stages())), r),
            table(),
            table(),
            (any::<bool>(), any::<bool>(), any::<bool>(), 0.0..5.0f64),
        )
            .prop_map(
                |(values, tasks, robots, reward, cost, (weighted, as_objects, current, bonus))| {
                    Spec {
                        values,
                        tasks,
                        robots,
                        reward,
                        cost,
                        weighted,
                        as_objects,
                        current,
                        bonus,
                    }
                },
            )
    })
}

fn ability(k: usize) -> String {
    format!("a{k}")
}

/// A row as JSON: a list, or an object naming the non-zero weights.
fn row_json(row: &[f64], as_object: bool) -> Value {
    if !as_object {
        return json!(row);
    }
    let fields: Map<String, Value> = (row.iter().enumerate())
        .filter(|(_, w)| **w != 0.0)
        .map(|(k, w)| (ability(k), json!(w)))
        .collect();
    Value::Object(fields)
}

fn to_json(spec: &Spec) -> String {
    let o = spec.as_objects;
    let stages = |rows: &[Vec<f64>]| Value::Array(rows.iter().map(|r| row_json(r, o)).collect());
    let abilities: Vec<Value> = (spec.values.iter().enumerate())
        .map(|(k, v)| json!({"name": ability(k), "value": v}))
        .collect();
    let tasks: Vec<Value> = (spec.tasks.iter().enumerate())
        .map(|(k, (tier, rows))| json!({"name": format!("t{k}"), "tier": tier, "stages": stages(rows)}))
        .collect();
    let robots: Vec<Value> = (spec.robots.iter().enumerate())
        .map(|(k, (row, own))| {
            let mut robot = json!({"name": format!("r{k}"), "abilities": row_json(row, o)});
            if let Some(rows) = own {
                robot["tasks"] = json!({"t0": stages(rows)});
            }
            robot
        })
        .collect();
    let mut file = json!({
        "qualification": if spec.weighted { "weighted_sum" } else { "componentwise" },
        "abilities": abilities,
        "tasks": tasks,
        "robots": robots,
        "reward": spec.reward,
        "cost": spec.cost,
        "switching_bonus": spec.bonus,
    });
    if spec.current {
        file["current"] = json!([{"robot": "r0", "task": "t0"}]);
    }
    file.to_string()
}

/// The problem built with the library's constructors.
fn built(spec: &Spec) -> Option<ProblemFile> {
    let names: Vec<String> = (0..spec.values.len()).map(ability).collect();
    let abilities = AbilitySet::new(names)
        .ok()?
        .with_values(&spec.values)
        .ok()?;
    let tasks: Vec<Task> = (spec.tasks.iter().enumerate())
        .map(|(k, (tier, rows))| {
            Some(Task::new(format!("t{k}"), Matrix::from_rows(rows, "").ok()?).with_tier(*tier))
        })
        .collect::<Option<_>>()?;
    let robots: Vec<Robot> = (spec.robots.iter().enumerate())
        .map(|(k, (row, own))| {
            let matrices = (tasks.iter().enumerate())
                .map(|(j, task)| match own {
                    Some(rows) if j == 0 => Matrix::from_rows(rows, "").ok(),
                    _ => Matrix::from_rows(&vec![row.clone(); task.stages()], "").ok(),
                })
                .collect::<Option<Vec<_>>>()?;
            Some(Robot::new(format!("r{k}"), matrices))
        })
        .collect::<Option<_>>()?;
    let qualification = if spec.weighted {
        Qualification::WeightedSum
    } else {
        Qualification::Componentwise
    };
    let problem = Problem::new(abilities, tasks, robots)
        .ok()?
        .with_qualification(qualification);
    Some(ProblemFile {
        problem,
        reward: Matrix::from_rows(&spec.reward, "").ok()?,
        cost: Matrix::from_rows(&spec.cost, "").ok()?,
        current: if spec.current {
            vec![("r0".to_owned(), "t0".to_owned())]
        } else {
            Vec::new()
        },
        switching_bonus: spec.bonus,
    })
}

proptest! {
    #[test]
    fn a_problem_reads_back_from_its_json(spec in spec()) {
        let text = to_json(&spec);
        let parsed = ProblemFile::from_json(&text);
        match built(&spec) {
            Some(expected) => {
                let parsed = parsed.unwrap();
                prop_assert_eq!(&parsed, &expected, "{}", text);
                prop_assert!(parsed.solve().is_ok());
            }
            // The constructors refused it (a stage row count mismatch): so must the parser.
            None => prop_assert!(parsed.is_err(), "{}", text),
        }
    }
}
