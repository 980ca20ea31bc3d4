//! The paper's shooting experiment (Section 4.3) as a task of one decision: an episode is
//! one trial of hymas's protocol (`hymas_lab::protocol`), the observation what the attacker
//! sees when it chooses, the action the shot angle, the reward 1 for a goal. Any trial of
//! `shoot reproduce` can be played by naming it, so that a policy is scored on the very
//! scenarios of the README's table.

use hymas_lab::config::Config;
use hymas_lab::protocol::{ShootArena, Split};
use hymas_sim::wrap_angle;
use hymas_team::shooting::ShotSituation;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::error::{GymError, Result};
use crate::render::{Frame, render};

/// Values in an observation: the ball (x, y), `<d1, theta_d1, d2, theta_d2>`, the goal
/// mouth's two shot angles, each defender's pose (x, y, heading in (-pi, pi]), all as seen.
pub const SHOOT_OBSERVATIONS: usize = 14;

/// One trial of the protocol: its run seed, split and index, as `shoot reproduce` numbers
/// them (its table is run seed 1's `evaluation` trials).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Trial {
    /// The run seed.
    pub seed: u64,
    /// The split.
    pub split: Split,
    /// The trial's index in it.
    pub index: u64,
}

/// How a shot ended.
#[derive(Debug, Clone, PartialEq)]
pub struct ShootStep {
    /// 1 for a goal, else 0.
    pub reward: f64,
    /// Why the trial ended, as the store names it (`goal`, `intercepted_by_1`, ...).
    pub reason: &'static str,
    /// Seconds from the shot to the end.
    pub duration: f64,
}

/// The shooting experiment's trials one at a time.
pub struct ShootTask {
    arena: ShootArena,
    rng: ChaCha8Rng,
    trial: Option<Trial>,
    /// The world at Step 1 of the last trial started, for frames.
    step1: Option<hymas_sim::WorldState>,
}

impl ShootTask {
    /// The protocol at its defaults; episodes without a named trial are drawn from `seed`.
    pub fn new(seed: u64) -> Result<Self> {
        let arena = Config::default().experiment().arena()?;
        Ok(Self {
            arena,
            rng: ChaCha8Rng::seed_from_u64(seed),
            trial: None,
            step1: None,
        })
    }

    /// Starts an episode: `trial` when named, else a collection trial of a run seed drawn
    /// from `seed` (or from where the task's randomness left off). Returns the observation.
    pub fn reset(
        &mut self,
        seed: Option<u64>,
        trial: Option<Trial>,
    ) -> Result<[f64; SHOOT_OBSERVATIONS]> {
        if let Some(seed) = seed {
            self.rng = ChaCha8Rng::seed_from_u64(seed);
        }
        let trial = trial.unwrap_or_else(|| Trial {
            seed: self.rng.random(),
            split: Split::Collection,
            index: 0,
        });
        let (view, state) =
            (self.arena).situation_and_state(trial.seed, trial.split, trial.index)?;
        self.trial = Some(trial);
        self.step1 = Some(state);
        Ok(observation(&view))
    }

    /// Shoots at `angle` (rad, from the ball-to-goal-centre direction, counter-clockwise;
    /// the centre rule's angle is 0) and plays the trial to its end.
    pub fn step(&mut self, angle: f64) -> Result<ShootStep> {
        let trial = self
            .trial
            .take()
            .ok_or(GymError::EpisodeOver("a shot ends it"))?;
        if !angle.is_finite() {
            self.trial = Some(trial);
            return Err(GymError::NotAnAction {
                index: 0,
                value: angle,
            });
        }
        let record = self
            .arena
            .run(trial.seed, trial.split, trial.index, |_| angle, false)?;
        Ok(ShootStep {
            reward: if record.success { 1.0 } else { 0.0 },
            reason: record.reason.name(),
            duration: record.duration,
        })
    }

    /// The last trial started, at Step 1, from above; `None` before the first reset.
    pub fn render(&self) -> Option<Frame> {
        let state = self.step1.as_ref()?;
        Some(render(state, self.arena.field(), self.arena.sim_config()))
    }

    /// The trial of the episode under way.
    pub fn trial(&self) -> Option<Trial> {
        self.trial
    }
}

fn observation(view: &ShotSituation) -> [f64; SHOOT_OBSERVATIONS] {
    let f = view.features;
    let [a, b] = view.defenders;
    [
        view.ball[0],
        view.ball[1],
        f.d1,
        f.theta_d1,
        f.d2,
        f.theta_d2,
        view.mouth.0,
        view.mouth.1,
        a.x,
        a.y,
        wrap_angle(a.theta),
        b.x,
        b.y,
        wrap_angle(b.theta),
    ]
}
