//! The join protocol's checks: a newcomer's request, its ability matrices read against the
//! team's tasks, and why it qualifies for none of the strategy's tasks.

use hymas_geom::Pose;
use hymas_roles::{Matrix, Problem, Task};

use crate::id::RobotId;

/// A join request, kept until the master's tick handles it.
pub(super) struct JoinRequest {
    pub(super) robot: RobotId,
    pub(super) abilities: Vec<(String, Vec<Vec<f64>>)>,
    pub(super) health: f64,
    pub(super) pose: Pose,
}

/// The newcomer's A_r for every task in `tasks`, in task order, from its matrices by task
/// name; the refusal's reason when one is missing or malformed.
pub(super) fn ability_matrices(
    tasks: &[Task],
    abilities: &[(String, Vec<Vec<f64>>)],
) -> Result<Vec<Matrix>, String> {
    let mut matrices = Vec::with_capacity(tasks.len());
    for task in tasks {
        let Some((_, rows)) = abilities.iter().find(|(name, _)| name == task.name()) else {
            return Err(format!("no ability matrix for task \"{}\"", task.name()));
        };
        let what = format!("abilities for task \"{}\"", task.name());
        matrices.push(Matrix::from_rows(rows, &what).map_err(|e| e.to_string())?);
    }
    Ok(matrices)
}

/// Why robot `robot` of `trial` is qualified for none of its tasks, one sentence a task;
/// empty as soon as it is qualified for one.
pub(super) fn qualification_shortfalls(trial: &Problem, robot: usize) -> Vec<String> {
    let mut shortfalls = Vec::new();
    for (t, task) in trial.tasks().iter().enumerate() {
        let have = trial.robots()[robot].abilities(t);
        match trial
            .qualification()
            .check(trial.abilities(), task.requirements(), have)
        {
            None => shortfalls.clear(),
            Some(s) => {
                let ability = s.ability.map_or("the weighted sum".to_owned(), |a| {
                    trial.abilities().names()[a].clone()
                });
                shortfalls.push(format!(
                    "{}: stage {} needs {ability} {}, has {}",
                    task.name(),
                    s.stage,
                    s.required,
                    s.available
                ));
            }
        }
        if shortfalls.is_empty() {
            break;
        }
    }
    shortfalls
}
