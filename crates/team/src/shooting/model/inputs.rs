//! rbf-success's inputs: what the protocol's kinematics say about each defender for a
//! candidate shot, and the probability of scoring the networks give for them.

use hymas_rbf::RbfNetwork;

use crate::shooting::{ShotPhysics, ShotSituation};

/// Latenesses (s) beyond these tell nothing more: covered, or far too late.
pub(super) const LATENESS_RANGE: (f64, f64) = (-1.0, 2.0);

/// The joint network's inputs: both defenders' and the post margin.
pub(super) const JOINT_INPUTS: usize = 2 * DefenderInputs::COUNT + 1;

/// What the kinematics say about one defender for a candidate shot.
#[derive(Debug, Clone, Copy)]
pub(super) struct DefenderInputs {
    /// Its lateness over the three Step 3 turns, on average: which defender is the earlier.
    pub(super) mean_lateness: f64,
    /// How late it is at best over the turns ([`ShotPhysics::turned_lateness`]).
    pub(super) earliest: f64,
    /// Its distance from the shot line (m).
    pub(super) off_line: f64,
}

impl DefenderInputs {
    /// A defender network's inputs.
    pub(super) const COUNT: usize = 2;

    /// The inputs from the defender's [`ShotPhysics::turned_lateness`] clamped to
    /// [`LATENESS_RANGE`], `lates`, and the ball-to-defender distance `d` and angle `theta`
    /// of the features.
    pub(super) fn of(lates: [f64; 3], d: f64, theta: f64, theta_s: f64) -> Self {
        Self {
            mean_lateness: lates.iter().sum::<f64>() / lates.len() as f64,
            earliest: lates.iter().copied().fold(f64::INFINITY, f64::min),
            off_line: off_line(d, theta, theta_s),
        }
    }

    /// A defender network's inputs from the earliest of the defender's three latenesses,
    /// unclamped, alone: [`DefenderInputs::of`]'s, bit for bit, as clamping and the
    /// minimum commute.
    pub(super) fn factor(earliest: f64, d: f64, theta: f64, theta_s: f64) -> [f64; Self::COUNT] {
        [
            earliest.clamp(LATENESS_RANGE.0, LATENESS_RANGE.1),
            off_line(d, theta, theta_s),
        ]
    }

    pub(super) fn inputs(&self) -> [f64; Self::COUNT] {
        [self.earliest, self.off_line]
    }
}

/// The distance (m) from the shot line at `theta_s` of a defender `d` (m) away at `theta`.
fn off_line(d: f64, theta: f64, theta_s: f64) -> f64 {
    (d * (theta - theta_s).sin()).abs()
}

/// rbf-success's view of the shot at `theta_s`: each defender as the kinematics see it, in
/// the situation's order, and the shot's angular margin to the nearer post. The kinematics
/// carry what the defenders' headings mean for the shot, which 1000 trials are too few to
/// learn from positions alone.
#[derive(Debug, Clone, Copy)]
pub(super) struct SuccessParts {
    pub(super) defenders: [DefenderInputs; 2],
    pub(super) post_margin: f64,
}

impl SuccessParts {
    pub(super) fn of(physics: &ShotPhysics, view: &ShotSituation, theta_s: f64) -> Self {
        let f = view.features;
        let [first, second] =
            physics.clamped_turned_lateness(view.ball, theta_s, view.defenders, LATENESS_RANGE);
        Self {
            defenders: [
                DefenderInputs::of(first, f.d1, f.theta_d1, theta_s),
                DefenderInputs::of(second, f.d2, f.theta_d2, theta_s),
            ],
            post_margin: post_margin(view, theta_s),
        }
    }

    /// The joint network's inputs: the earlier defender's, the other's, the post margin.
    pub(super) fn joint_inputs(&self) -> [f64; JOINT_INPUTS] {
        let [mut first, mut second] = self.defenders;
        if second.mean_lateness < first.mean_lateness {
            std::mem::swap(&mut first, &mut second);
        }
        let ([a, b], [c, d]) = (first.inputs(), second.inputs());
        [a, b, c, d, self.post_margin]
    }
}

/// The shot at `theta_s`'s angular margin to the nearer post of `view`'s mouth.
pub(super) fn post_margin(view: &ShotSituation, theta_s: f64) -> f64 {
    (theta_s - view.mouth.0).min(view.mouth.1 - theta_s)
}

/// The first output of `network` at `inputs`, kept within [0, 1].
pub(super) fn probability(network: &RbfNetwork, inputs: &[f64]) -> Option<f64> {
    network
        .predict_one(inputs)
        .ok()
        .map(|p| p[0].clamp(0.0, 1.0))
}

/// The factored model's probability of scoring: neither defender intercepts, and the shot
/// does not miss.
pub(super) fn factored_probability(
    defender: &RbfNetwork,
    miss: &RbfNetwork,
    parts: &SuccessParts,
) -> f64 {
    factored_through(defender, parts, on_target(miss, parts.post_margin))
}

/// The factored model's chance that a shot with `post_margin` is on target; `None` when
/// the miss network cannot say. It bounds the probability of scoring from above.
pub(super) fn on_target(miss: &RbfNetwork, post_margin: f64) -> Option<f64> {
    probability(miss, &[post_margin]).map(|q| 1.0 - q)
}

/// [`factored_probability`] of a shot whose [`on_target`] chance is known. Each factor is
/// in [0, 1] and rounding is monotone, so the product is never above `on_target`.
pub(super) fn factored_through(
    defender: &RbfNetwork,
    parts: &SuccessParts,
    on_target: Option<f64>,
) -> f64 {
    let [first, second] = parts
        .defenders
        .map(|inputs| through(defender, &inputs.inputs()));
    product(first, second, on_target)
}

/// The chance that the defender with `inputs` lets the shot through; `None` when the
/// defender network cannot say.
fn through(defender: &RbfNetwork, inputs: &[f64; DefenderInputs::COUNT]) -> Option<f64> {
    probability(defender, inputs).map(|p| 1.0 - p)
}

/// The factored probability from its three factors, in this order; 0 when one is unknown.
fn product(first: Option<f64>, second: Option<f64>, on_target: Option<f64>) -> f64 {
    match (first, second, on_target) {
        (Some(a), Some(b), Some(c)) => a * b * c,
        _ => 0.0,
    }
}

/// [`factored_through`] of the shot at `theta_s` in `view`, bit for bit, its defenders
/// walked one at a time, the one nearer the shot line first; `None`, without the second
/// walk, when `promising` does not hold of the first defender's factor times `on_target`.
/// That bounds the probability from above: the other factor is in [0, 1], and rounding is
/// monotone.
fn factored_unless(
    physics: &ShotPhysics,
    defender: &RbfNetwork,
    view: &ShotSituation,
    theta_s: f64,
    on_target: Option<f64>,
    promising: impl Fn(f64) -> bool,
) -> Option<f64> {
    let f = view.features;
    let seen = [(f.d1, f.theta_d1), (f.d2, f.theta_d2)];
    let shot = physics.shot(view.ball, theta_s);
    // The network reads the earliest lateness clamped: beyond the clamp, it is not needed.
    let through_of = |i: usize| {
        let earliest = shot.as_ref().map_or(f64::NEG_INFINITY, |shot| {
            physics.earliest_turned_lateness_on(shot, view.defenders[i], LATENESS_RANGE.1)
        });
        let (d, theta) = seen[i];
        through(
            defender,
            &DefenderInputs::factor(earliest, d, theta, theta_s),
        )
    };
    let from_line = |(d, theta): (f64, f64)| off_line(d, theta, theta_s);
    let first = usize::from(from_line(seen[1]) < from_line(seen[0]));
    let first_through = through_of(first);
    let bound = match (first_through, on_target) {
        (Some(a), Some(c)) => a * c,
        _ => 0.0,
    };
    if !promising(bound) {
        return None;
    }
    let second_through = through_of(1 - first);
    Some(if first == 0 {
        product(first_through, second_through, on_target)
    } else {
        product(second_through, first_through, on_target)
    })
}

/// The factored model's best of `candidates` for `view`: the first of the highest
/// probabilities in the candidates' order, as a plain scan finds it, with fewer ball paths
/// walked; only among the candidates whose probability `counts`, which must hold of any
/// probability above one it holds of (a threshold); `None` when none does. The candidates
/// are tried likeliest on target first; one whose on-target chance (which bounds its
/// probability) cannot count or beat the best so far is not walked, and one whose first
/// defender already rules it out is not walked for the second.
pub(super) fn best_factored<const N: usize>(
    physics: &ShotPhysics,
    (defender, miss): (&RbfNetwork, &RbfNetwork),
    view: &ShotSituation,
    candidates: [f64; N],
    counts: impl Fn(f64) -> bool,
) -> Option<(f64, f64)> {
    let on_target = candidates.map(|angle| on_target(miss, post_margin(view, angle)));
    let ceiling = |k: usize| on_target[k].unwrap_or(0.0);
    let mut order: [usize; N] = std::array::from_fn(|k| k);
    // Stable: among equal ceilings, the candidates' order.
    order.sort_by(|&i, &j| ceiling(j).total_cmp(&ceiling(i)));
    // (index, probability): a later candidate takes the lead only with a higher one. A
    // NaN beats nothing, as in a scan.
    let mut best = (usize::MAX, f64::NEG_INFINITY);
    let beats = |k: usize, p: f64, (b, p_b): (usize, f64)| p > p_b || (p == p_b && k < b);
    for k in order {
        let wins = |p: f64| counts(p) && beats(k, p, best);
        if !wins(ceiling(k)) {
            continue;
        }
        let probability =
            factored_unless(physics, defender, view, candidates[k], on_target[k], wins);
        if let Some(p) = probability.filter(|&p| wins(p)) {
            best = (k, p);
        }
    }
    (best.0 != usize::MAX).then(|| (candidates[best.0], best.1))
}
