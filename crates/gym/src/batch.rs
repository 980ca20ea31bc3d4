//! Many [`VssTask`]s stepped together on threads, for vectorised environments.
//! Each task draws only from its own generator, so the results do not depend on the number
//! of threads. An episode that ended is reset at the next step instead of stepped
//! (Gymnasium's `NEXT_STEP` autoreset).

use crate::crew::Crew;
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
    /// The first run of tasks, played on the caller's thread.
    own: Share,
    /// The other runs, each on a thread of its own.
    crew: Option<Crew<Share>>,
    len: usize,
}

/// A run of the batch's tasks, and what a round asks of them and gave.
struct Share {
    tasks: Vec<VssTask>,
    /// Whose episode ended at the last step: reset at the next.
    ended: Vec<bool>,
    job: Job,
    out: Result<Vec<Slot>>,
}

/// A round's work for a share: its own tasks' seeds or actions.
enum Job {
    Reset(Option<Vec<u64>>),
    Step(Vec<f64>),
}

impl Share {
    fn new(tasks: Vec<VssTask>) -> Self {
        Self {
            ended: vec![false; tasks.len()],
            tasks,
            job: Job::Reset(None),
            out: Ok(Vec::new()),
        }
    }

    /// Plays its job on its tasks.
    fn play(&mut self) {
        let tasks = self.tasks.iter_mut().zip(&mut self.ended).enumerate();
        self.out = match &self.job {
            Job::Reset(seeds) => tasks
                .map(|(k, (task, ended))| {
                    *ended = false;
                    Ok(Slot {
                        observation: task.reset(seeds.as_ref().map(|s| s[k]))?,
                        ..Slot::default()
                    })
                })
                .collect(),
            Job::Step(actions) => tasks
                .map(|(k, (task, ended))| step_one(task, ended, &actions[2 * k..2 * k + 2]))
                .collect(),
        };
    }

    fn take(&mut self) -> Result<Vec<Slot>> {
        std::mem::replace(&mut self.out, Ok(Vec::new()))
    }
}

impl VssBatch {
    /// `tasks` tasks on `threads` threads (at least one each): the caller's and
    /// `threads - 1` of the batch's own, each playing an equal run of the tasks.
    pub fn new(tasks: usize, threads: usize) -> Result<Self> {
        if tasks == 0 {
            return Err(GymError::Invalid("a batch needs at least one task".into()));
        }
        if threads == 0 {
            return Err(GymError::Invalid(
                "a batch needs at least one thread".into(),
            ));
        }
        let mut all = (0..tasks)
            .map(|k| VssTask::new(k as u64))
            .collect::<Result<Vec<_>>>()?;
        let run = tasks.div_ceil(threads.min(tasks));
        let mut shares = Vec::new();
        while !all.is_empty() {
            let rest = all.split_off(run.min(all.len()));
            shares.push(Share::new(std::mem::replace(&mut all, rest)));
        }
        let own = shares.remove(0);
        let crew = (!shares.is_empty())
            .then(|| Crew::new(shares, Share::play))
            .transpose()?;
        Ok(Self {
            own,
            crew,
            len: tasks,
        })
    }

    /// The number of tasks.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Always false: a batch has at least one task.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Starts every task's episode, task `k` from `seeds[k]` when seeds are given, else
    /// where its randomness left off. Returns the observations, row after row.
    pub fn reset(&mut self, seeds: Option<&[u64]>) -> Result<Vec<f32>> {
        if let Some(seeds) = seeds {
            if seeds.len() != self.len {
                return Err(GymError::Invalid(format!(
                    "{} seeds for {} environments",
                    seeds.len(),
                    self.len
                )));
            }
        }
        let slots =
            self.round(|start, n| Job::Reset(seeds.map(|s| s[start..start + n].to_vec())))?;
        Ok(slots.iter().flat_map(|slot| slot.observation).collect())
    }

    /// Steps every task with its two values of `actions` (row after row), or resets the
    /// tasks whose episode ended at the last step. Every action is checked before any task
    /// moves: one that is not finite is refused, naming its task.
    pub fn step(&mut self, actions: &[f64]) -> Result<BatchStep> {
        let n = self.len;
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
        let steps =
            self.round(|start, n| Job::Step(actions[2 * start..2 * (start + n)].to_vec()))?;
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

    /// Gives each share its `job(first task, tasks)` and plays them all, the caller's
    /// thread the first; the slots in task order, or the first error in task order.
    fn round(&mut self, job: impl Fn(usize, usize) -> Job) -> Result<Vec<Slot>> {
        let own = &mut self.own;
        own.job = job(0, own.tasks.len());
        let Some(crew) = &mut self.crew else {
            own.play();
            return own.take();
        };
        let mut next = own.tasks.len();
        let mut theirs = Vec::new();
        crew.round(
            |_, share| {
                share.job = job(next, share.tasks.len());
                next += share.tasks.len();
            },
            || own.play(),
            |_, share| theirs.push(share.take()),
        )?;
        let mut slots = own.take()?;
        for out in theirs {
            slots.extend(out?);
        }
        Ok(slots)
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
