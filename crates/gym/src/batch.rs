//! Many [`VssTask`]s stepped together on a pool of threads, for vectorised environments.
//! Each task draws only from its own generator, so the results do not depend on the number
//! of threads. An episode that ended is reset at the next step instead of stepped
//! (Gymnasium's `NEXT_STEP` autoreset).

use rayon::prelude::*;

use crate::error::{GymError, Result};
use crate::vss::{OBSERVATIONS, Shaping, VssTask};

/// What a step of the batch gave, one entry per task, observations row after row.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct BatchStep {
    /// `tasks x OBSERVATIONS` values.
    pub observations: Vec<f32>,
    /// Each task's reward; 0 for a task reset in this step.
    pub rewards: Vec<f64>,
    /// Each task's episode ended by a goal.
    pub terminated: Vec<bool>,
    /// Each task's episode reached its last step.
    pub truncated: Vec<bool>,
    /// Each task's shaping totals in its episode so far.
    pub shaping: Vec<Shaping>,
}

/// [`VssTask`]s stepped together.
pub struct VssBatch {
    tasks: Vec<VssTask>,
    /// Whose episode ended at the last step: reset at the next.
    ended: Vec<bool>,
    pool: rayon::ThreadPool,
}

impl VssBatch {
    /// `tasks` tasks on `threads` threads (at least one each).
    pub fn new(tasks: usize, threads: usize) -> Result<Self> {
        if tasks == 0 {
            return Err(GymError::Invalid("a batch needs at least one task".into()));
        }
        if threads == 0 {
            return Err(GymError::Invalid(
                "a batch needs at least one thread".into(),
            ));
        }
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .thread_name(|k| format!("hymas-env-{k}"))
            .build()
            .map_err(|error| {
                GymError::Invalid(format!("cannot start {threads} threads: {error}"))
            })?;
        let tasks = (0..tasks)
            .map(|k| VssTask::new(k as u64))
            .collect::<Result<Vec<_>>>()?;
        let ended = vec![false; tasks.len()];
        Ok(Self { tasks, ended, pool })
    }

    /// The number of tasks.
    pub fn len(&self) -> usize {
        self.tasks.len()
    }

    /// Always false: a batch has at least one task.
    pub fn is_empty(&self) -> bool {
        self.tasks.is_empty()
    }

    /// Starts every task's episode, task `k` from `seeds[k]` when seeds are given, else
    /// where its randomness left off. Returns the observations, row after row.
    pub fn reset(&mut self, seeds: Option<&[u64]>) -> Result<Vec<f32>> {
        if let Some(seeds) = seeds {
            if seeds.len() != self.tasks.len() {
                return Err(GymError::Invalid(format!(
                    "{} seeds for {} environments",
                    seeds.len(),
                    self.tasks.len()
                )));
            }
        }
        let mut observations = vec![0.0; self.tasks.len() * OBSERVATIONS];
        let tasks = &mut self.tasks;
        self.pool.install(|| {
            (tasks.par_iter_mut())
                .zip(observations.par_chunks_mut(OBSERVATIONS))
                .enumerate()
                .try_for_each(|(k, (task, out))| {
                    out.copy_from_slice(&task.reset(seeds.map(|s| s[k]))?);
                    Ok::<_, GymError>(())
                })
        })?;
        self.ended.fill(false);
        Ok(observations)
    }

    /// Steps every task with its two values of `actions` (row after row), or resets the
    /// tasks whose episode ended at the last step. Every action is checked before any task
    /// moves: one that is not finite is refused, naming its task.
    pub fn step(&mut self, actions: &[f64]) -> Result<BatchStep> {
        let n = self.tasks.len();
        if actions.len() != 2 * n {
            return Err(GymError::Invalid(format!(
                "{} action values for {n} environments of 2 wheels each",
                actions.len()
            )));
        }
        if let Some(k) = actions.iter().position(|a| !a.is_finite()) {
            return Err(GymError::Invalid(format!(
                "environment {}'s action {} is {}: actions must be finite numbers",
                k / 2,
                k % 2,
                actions[k]
            )));
        }
        let (tasks, ended) = (&mut self.tasks, &mut self.ended);
        let mut steps = vec![Slot::default(); n];
        let work =
            |(((task, ended), action), slot): (((&mut VssTask, &mut bool), &[f64]), &mut Slot)| {
                *slot = step_one(task, ended, action)?;
                Ok::<_, GymError>(())
            };
        if self.pool.current_num_threads() == 1 {
            // On one thread the pool would only add a hand-over to it at every step.
            (tasks
                .iter_mut()
                .zip(ended.iter_mut())
                .zip(actions.chunks(2)))
            .zip(steps.iter_mut())
            .try_for_each(work)?;
        } else {
            self.pool.install(|| {
                (tasks.par_iter_mut().zip(ended.par_iter_mut()))
                    .zip(actions.par_chunks(2))
                    .zip(steps.par_iter_mut())
                    .try_for_each(work)
            })?;
        }
        let mut out = BatchStep {
            observations: Vec::with_capacity(n * OBSERVATIONS),
            rewards: Vec::with_capacity(n),
            terminated: Vec::with_capacity(n),
            truncated: Vec::with_capacity(n),
            shaping: Vec::with_capacity(n),
        };
        for slot in steps {
            out.observations.extend_from_slice(&slot.observation);
            out.rewards.push(slot.reward);
            out.terminated.push(slot.terminated);
            out.truncated.push(slot.truncated);
            out.shaping.push(slot.shaping);
        }
        Ok(out)
    }
}

/// One task's part of a batch step.
#[derive(Clone)]
struct Slot {
    observation: [f32; OBSERVATIONS],
    reward: f64,
    terminated: bool,
    truncated: bool,
    shaping: Shaping,
}

impl Default for Slot {
    fn default() -> Self {
        Self {
            observation: [0.0; OBSERVATIONS],
            reward: 0.0,
            terminated: false,
            truncated: false,
            shaping: Shaping::default(),
        }
    }
}

/// Steps `task` with `action`, or resets it if its episode `ended` at the last step.
fn step_one(task: &mut VssTask, ended: &mut bool, action: &[f64]) -> Result<Slot> {
    if *ended {
        *ended = false;
        return Ok(Slot {
            observation: task.reset(None)?,
            reward: 0.0,
            terminated: false,
            truncated: false,
            shaping: Shaping::default(),
        });
    }
    let step = task.step([action[0], action[1]])?;
    *ended = step.terminated || step.truncated;
    Ok(Slot {
        observation: step.observation,
        reward: step.reward,
        terminated: step.terminated,
        truncated: step.truncated,
        shaping: step.shaping,
    })
}
