//! The shooting policies by name: the one spelling the store, the reports, the JSON and the
//! command line share.

use std::cmp::Ordering;

use serde::{Deserialize, Serialize};

/// Every way the experiment picks a shot angle, the oracle bound included.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PolicyKind {
    /// Uniform over the goal mouth: the paper's baseline and the data-collection rule.
    Random,
    /// The centre of the goal.
    Center,
    /// The middle of the widest angular gap the defenders cannot reach.
    Gap,
    /// The paper's RBF regression of theta_s on the defenders' positions.
    RbfPaper,
    /// The angle of highest predicted success probability of the RBF success model.
    RbfSuccess,
    /// The first of several angles that scores on each scenario: an upper bound, not a
    /// policy a robot could follow.
    Oracle,
}

hymas_sim::text_form!(PolicyKind, UnknownPolicy, UnknownPolicy, [
    Random => "random",
    RbfPaper => "rbf-paper",
    Center => "center",
    Gap => "gap",
    RbfSuccess => "rbf-success",
    Oracle => "oracle",
]);

impl PolicyKind {
    /// The successes and trials the paper reports for the policy, where it reports any:
    /// 597 of 1000 collection trials for random angles, 224 of 300 for its regression.
    pub fn paper_result(self) -> Option<(u64, u64)> {
        match self {
            PolicyKind::Random => Some((597, 1000)),
            PolicyKind::RbfPaper => Some((224, 300)),
            _ => None,
        }
    }

    /// One line on what the policy does, for help texts.
    pub fn description(self) -> &'static str {
        match self {
            PolicyKind::Random => "Uniform over the goal mouth (the paper's baseline)",
            PolicyKind::Center => "Aim at the goal's centre",
            PolicyKind::Gap => "Aim at the widest angular gap the defenders cannot reach",
            PolicyKind::RbfPaper => "The paper's RBF regression (needs a trained model)",
            PolicyKind::RbfSuccess => "The RBF success-probability model (needs a trained model)",
            PolicyKind::Oracle => "The first of several angles that scores (an upper bound)",
        }
    }
}

/// A policy name that is none of [`PolicyKind::ALL`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown policy `{0}` (the policies: {names})", names = known_names())]
pub struct UnknownPolicy(pub String);

fn known_names() -> String {
    PolicyKind::ALL.map(PolicyKind::name).join(", ")
}

/// By name, so that maps keyed by policy list them in the order the reports' JSON always
/// had (alphabetical), whatever the order of the variants.
impl Ord for PolicyKind {
    fn cmp(&self, other: &Self) -> Ordering {
        self.name().cmp(other.name())
    }
}

impl PartialOrd for PolicyKind {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_parse_back_and_order_alphabetically() {
        for kind in PolicyKind::ALL {
            assert_eq!(kind.to_string().parse::<PolicyKind>(), Ok(kind));
            let json = serde_json::to_string(&kind).unwrap();
            assert_eq!(json, format!("\"{kind}\""));
        }
        let mut sorted = PolicyKind::ALL;
        sorted.sort();
        let names: Vec<&str> = sorted.iter().map(|k| k.name()).collect();
        let mut alphabetical = names.clone();
        alphabetical.sort_unstable();
        assert_eq!(names, alphabetical);
        assert!("keeper".parse::<PolicyKind>().is_err());
    }
}
