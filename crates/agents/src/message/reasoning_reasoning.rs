//! Reasoning <-> reasoning: shared intentions and the collision negotiation.

use hymas_geom::{Point, Pose};
use serde::{Deserialize, Serialize};

use crate::id::RobotId;

/// What a robot claims in a negotiation: the higher `priority` has the way, then the higher
/// `benefit`, then the lower robot number (the deterministic tie rule).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Claim {
    /// Priority of what the robot is doing (its role's, say); higher goes first.
    pub priority: i32,
    /// Benefit of going on now; higher goes first at equal priority.
    pub benefit: f64,
}

impl Claim {
    /// Which of two robots yields: the one with lower priority, then lower benefit, then the
    /// higher robot number. Both sides compute the same answer from the same claims.
    pub fn yielder(a: (RobotId, Claim), b: (RobotId, Claim)) -> RobotId {
        let (ra, ca) = a;
        let (rb, cb) = b;
        if ca.priority != cb.priority {
            return if ca.priority < cb.priority { ra } else { rb };
        }
        if ca.benefit != cb.benefit {
            return if ca.benefit < cb.benefit { ra } else { rb };
        }
        ra.max(rb)
    }
}

/// A robot's intention, shared with its teammates: where it is, the velocity it plans,
/// where it is going and what it claims.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Intention {
    /// Current pose.
    pub pose: Pose,
    /// Planned velocity, m/s, world frame.
    pub velocity: Point,
    /// The current target.
    pub goal: Point,
    /// Its claim in negotiations.
    pub claim: Claim,
    /// The robot it is currently giving way to, if any.
    pub yielding_to: Option<RobotId>,
}

/// Between reasoning agents.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ReasoningToReasoning {
    /// Broadcast every deliberation.
    Intention(Intention),
    /// "Our paths conflict": opens negotiation `conflict` with the proposer's claim.
    Propose {
        /// Negotiation number, chosen by the proposer.
        conflict: u64,
        /// The proposer's claim.
        claim: Claim,
    },
    /// The answer to a proposal: who yields. The proposer adopts it.
    Answer {
        /// The proposal's number.
        conflict: u64,
        /// The robot that yields and replans.
        yielder: RobotId,
    },
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::message::Wire;

    #[test]
    fn yielder_is_lower_priority_then_lower_benefit_then_higher_number() {
        let c = |priority, benefit| Claim { priority, benefit };
        let (a, b) = (RobotId(1), RobotId(2));
        assert_eq!(Claim::yielder((a, c(0, 9.0)), (b, c(1, 0.0))), a);
        assert_eq!(Claim::yielder((a, c(1, 2.0)), (b, c(1, 1.0))), b);
        assert_eq!(Claim::yielder((a, c(1, 1.0)), (b, c(1, 1.0))), b);
        assert_eq!(Claim::yielder((b, c(1, 1.0)), (a, c(1, 1.0))), b);
    }

    #[test]
    fn proposal_round_trips() {
        let m = ReasoningToReasoning::Propose {
            conflict: 4,
            claim: Claim {
                priority: 2,
                benefit: 0.5,
            },
        };
        assert_eq!(ReasoningToReasoning::decode(&m.encode()).unwrap(), m);
    }
}
