//! Variants of the paper's regression, one open choice changed at a time, to measure why
//! `rbf-paper` lands short of the paper's 74.7% (`hymas shoot variants` in the lab).
//!
//! The paper gives the inputs, <d1, theta_d1, d2, theta_d2>, and that the network learns
//! from the successful trials; it leaves open when the inputs are measured (it records
//! them at Step 3, but a policy decides at Step 1), which defender is "defender 1", whether
//! the data are mirrored, what the robots' headings add and what to do with an angle past a
//! post. hymas's choices are [`PaperVariant::Paper`]; each other variant changes one.

use hymas_geom::{heading_to, wrap_angle};
use serde::{Deserialize, Serialize};

use crate::shooting::{ShotFeatures, ShotSituation};

/// One way of training and querying the paper's regression.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PaperVariant {
    /// hymas's choices: Step 1 inputs as seen, defender 1 the more clockwise, successes
    /// mirrored in the ball-to-goal line, the angle kept inside the mouth.
    #[default]
    Paper,
    /// The successes only, without their mirror images.
    NoMirror,
    /// Trained on the Step 3 records (true positions as the ball crosses the trigger
    /// distance, as the paper records them); queried, as it must be, at Step 1.
    Step3,
    /// Each defender's seen heading, relative to its bearing to the ball (its cosine and
    /// sine), added to the inputs.
    Headings,
    /// Defender 1 is the one nearer the ball, not the more clockwise.
    NearestFirst,
    /// The network's angle is shot as it is, even past a post.
    Unclamped,
}

hymas_sim::text_form!(PaperVariant, UnknownVariant, UnknownVariant, [
    Paper => "paper",
    NoMirror => "no-mirror",
    Step3 => "step3",
    Headings => "headings",
    NearestFirst => "nearest-first",
    Unclamped => "unclamped",
]);

impl PaperVariant {
    /// One line on what changes, for help texts and the table.
    pub fn description(self) -> &'static str {
        match self {
            PaperVariant::Paper => "hymas's choices (Step 1 inputs, mirrored, clamped)",
            PaperVariant::NoMirror => "no mirrored successes",
            PaperVariant::Step3 => "trained on the Step 3 records, queried at Step 1",
            PaperVariant::Headings => "the defenders' seen headings among the inputs",
            PaperVariant::NearestFirst => "defender 1 is the nearer to the ball",
            PaperVariant::Unclamped => "the angle is not kept inside the goal mouth",
        }
    }

    /// The network's number of inputs.
    pub fn inputs(self) -> usize {
        if self == PaperVariant::Headings { 8 } else { 4 }
    }

    /// Whether training adds each success's mirror image.
    pub fn mirrors(self) -> bool {
        self != PaperVariant::NoMirror
    }

    /// Whether the shot is kept inside the goal mouth.
    pub fn clamps(self) -> bool {
        self != PaperVariant::Unclamped
    }

    /// The network's inputs for the situation `view` at Step 1, or for the Step 3 record
    /// `step3` of its trial in place of the Step 1 features when given. With `mirrored`,
    /// the situation reflected in the ball-to-goal line (defenders swapped so the order
    /// rule still holds, every angle negated). Returns the inputs and the sign the target
    /// angle takes.
    pub fn network_inputs(
        self,
        view: &ShotSituation,
        step3: Option<ShotFeatures>,
        mirrored: bool,
    ) -> (Vec<f64>, f64) {
        let features = step3.unwrap_or(view.features);
        let facing = |k: usize| {
            let pose = view.defenders[k];
            wrap_angle(pose.theta - heading_to([pose.x, pose.y], view.ball))
        };
        let sign = if mirrored { -1.0 } else { 1.0 };
        let mut defenders = [
            (features.d1, sign * features.theta_d1, sign * facing(0)),
            (features.d2, sign * features.theta_d2, sign * facing(1)),
        ];
        let swap = match self {
            PaperVariant::NearestFirst => defenders[1].0 < defenders[0].0,
            _ => mirrored,
        };
        if swap {
            defenders.swap(0, 1);
        }
        let inputs = defenders
            .iter()
            .flat_map(|&(d, theta, facing)| {
                if self == PaperVariant::Headings {
                    vec![d, theta, facing.cos(), facing.sin()]
                } else {
                    vec![d, theta]
                }
            })
            .collect();
        (inputs, sign)
    }
}

/// A variant name that is none of [`PaperVariant::ALL`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown rbf-paper variant `{0}` (the variants: {names})", names = PaperVariant::ALL.map(PaperVariant::name).join(", "))]
pub struct UnknownVariant(pub String);

#[cfg(test)]
mod tests {
    use super::*;
    use hymas_sim::Pose;

    fn view() -> ShotSituation {
        ShotSituation {
            ball: [0.0, 0.0],
            defenders: [Pose::new(0.5, -0.1, 0.0), Pose::new(0.3, 0.2, 1.0)],
            features: ShotFeatures {
                d1: 0.51,
                theta_d1: -0.2,
                d2: 0.36,
                theta_d2: 0.6,
            },
            mouth: (-0.3, 0.3),
        }
    }

    #[test]
    fn names_parse_back() {
        for variant in PaperVariant::ALL {
            assert_eq!(variant.name().parse::<PaperVariant>(), Ok(variant));
        }
        assert!("step1".parse::<PaperVariant>().is_err());
    }

    #[test]
    fn the_mirror_swaps_the_defenders_and_negates_every_angle() {
        let (plain, sign) = PaperVariant::Paper.network_inputs(&view(), None, false);
        assert_eq!((plain, sign), (vec![0.51, -0.2, 0.36, 0.6], 1.0));
        let (mirror, sign) = PaperVariant::Paper.network_inputs(&view(), None, true);
        assert_eq!((mirror, sign), (vec![0.36, -0.6, 0.51, 0.2], -1.0));
    }

    #[test]
    fn nearest_first_orders_by_distance_and_headings_add_four_inputs() {
        let (near, _) = PaperVariant::NearestFirst.network_inputs(&view(), None, false);
        assert_eq!(near, vec![0.36, 0.6, 0.51, -0.2]);
        let (with_headings, _) = PaperVariant::Headings.network_inputs(&view(), None, false);
        assert_eq!(with_headings.len(), PaperVariant::Headings.inputs());
        // Defender 1 at (0.5, -0.1) faces +x; the ball is behind it: cos near -1.
        assert!(with_headings[2] < -0.9, "{with_headings:?}");
        let step3 = ShotFeatures {
            d1: 0.4,
            theta_d1: -0.1,
            d2: 0.2,
            theta_d2: 0.5,
        };
        let (recorded, _) = PaperVariant::Step3.network_inputs(&view(), Some(step3), false);
        assert_eq!(recorded, step3.to_array().to_vec());
    }
}
