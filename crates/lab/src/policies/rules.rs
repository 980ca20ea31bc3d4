//! Shooting policies: how the attacker picks theta_s at Step 1 from what it sees.

use hymas_team::shooting::ShotPhysics;
use hymas_team::shooting::ShotSituation;
use rand::RngExt;
use rand_chacha::ChaCha8Rng;

use crate::error::Result;
use crate::policies::PolicyKind;
use crate::protocol::ShootArena;

/// A rule for the shot angle.
pub trait ShotPolicy: Sync {
    /// Which policy this is; its name is stored and printed.
    fn policy_kind(&self) -> PolicyKind;

    /// The decision model the policy follows, as JSON to store with its experiment; `None`
    /// for a fixed rule.
    fn model_json(&self) -> Result<Option<String>> {
        Ok(None)
    }

    /// The shot angle theta_s (rad, from the ball-to-goal-centre direction) for `view`;
    /// `rng` is the trial's own policy stream.
    fn choose(&self, view: &ShotSituation, rng: &mut ChaCha8Rng) -> f64;
}

/// The paper's baseline and the data-collection rule: uniform over the goal mouth.
#[derive(Debug, Clone, Copy, Default)]
pub struct RandomPolicy;

impl ShotPolicy for RandomPolicy {
    fn policy_kind(&self) -> PolicyKind {
        PolicyKind::Random
    }

    fn choose(&self, view: &ShotSituation, rng: &mut ChaCha8Rng) -> f64 {
        rng.random_range(view.mouth.0..=view.mouth.1)
    }
}

/// Aim at the centre of the goal.
#[derive(Debug, Clone, Copy, Default)]
pub struct CenterPolicy;

impl ShotPolicy for CenterPolicy {
    fn policy_kind(&self) -> PolicyKind {
        PolicyKind::Center
    }

    fn choose(&self, _view: &ShotSituation, _rng: &mut ChaCha8Rng) -> f64 {
        0.0
    }
}

/// A conventional geometric rule.
///
/// For each of [`GapPolicy::CANDIDATES`] angles across the goal mouth, it predicts the
/// ball's path (the arena's measured shot speed, rolling deceleration) and asks of each
/// defender whether it covers that angle: either the ball passes within reach of where the
/// defender stands, or the defender, leaving when the ball crosses the Step 3 distance and
/// after turning by the mean |A|, reaches a point of the path before the ball does
/// ([`time_to_reach`](hymas_team::perception::time_to_reach)). Covered angles are removed from the mouth; the policy aims at the
/// middle of the widest remaining interval, or, when none remains, at the angle whose best
/// defender would be latest.
#[derive(Debug, Clone)]
pub struct GapPolicy {
    physics: ShotPhysics,
}

impl GapPolicy {
    /// Angles tried across the mouth.
    pub const CANDIDATES: usize = 41;

    /// The rule for the trials of `arena`.
    pub fn new(arena: &ShootArena) -> Self {
        Self {
            physics: arena.physics(),
        }
    }
}

impl ShotPolicy for GapPolicy {
    fn policy_kind(&self) -> PolicyKind {
        PolicyKind::Gap
    }

    fn choose(&self, view: &ShotSituation, _rng: &mut ChaCha8Rng) -> f64 {
        let (low, high) = view.mouth;
        let n = Self::CANDIDATES;
        let angles: Vec<f64> = (0..n)
            .map(|k| low + (high - low) * k as f64 / (n - 1) as f64)
            .collect();
        // Open: later than 0 s for every defender. Which angles are open needs no margin.
        let open: Vec<bool> = angles
            .iter()
            .map(|&angle| {
                self.physics
                    .all_later_than(view.ball, angle, view.defenders, 0.0)
            })
            .collect();
        // The widest run of open angles; ties go to the one nearer the centre.
        let mut best: Option<(usize, usize)> = None;
        let mut k = 0;
        while k < n {
            if open[k] {
                let begin = k;
                while k < n && open[k] {
                    k += 1;
                }
                let run = (begin, k - 1);
                let width = |r: (usize, usize)| r.1 - r.0;
                let off_centre = |r: (usize, usize)| (r.0 + r.1).abs_diff(n - 1);
                if best.is_none_or(|b| {
                    width(run) > width(b)
                        || (width(run) == width(b) && off_centre(run) < off_centre(b))
                }) {
                    best = Some(run);
                }
            } else {
                k += 1;
            }
        }
        match best {
            Some((begin, end)) => (angles[begin] + angles[end]) / 2.0,
            None => {
                // No angle is open: the one whose best defender would be latest.
                let margins: Vec<f64> = angles
                    .iter()
                    .map(|&angle| {
                        self.physics
                            .mean_turn_lateness_of(view.ball, angle, view.defenders)
                            .into_iter()
                            .fold(f64::INFINITY, f64::min)
                    })
                    .collect();
                let latest = (0..n)
                    .max_by(|&a, &b| margins[a].total_cmp(&margins[b]))
                    .unwrap_or(n / 2);
                angles[latest]
            }
        }
    }
}
