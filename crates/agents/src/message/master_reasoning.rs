//! Master <-> reasoning: roles, heartbeats, faults, the join protocol and learning.

use hymas_geom::Pose;
use serde::{Deserialize, Serialize};

use crate::id::RobotId;
use crate::message::learning::{Experience, ModelUpdate};

/// From the master to reasoning agents.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MasterToReasoning {
    /// The team's roles (broadcast when they change and now and then): the strategy in force
    /// and each assigned robot's task. A robot not listed has no role.
    Roles {
        /// The strategy in force.
        strategy: String,
        /// (robot, task) pairs.
        roles: Vec<(RobotId, String)>,
    },
    /// A join request granted; `role` is the task given (or none yet).
    Admitted {
        /// The task given.
        role: Option<String>,
    },
    /// A join request refused, with the reason in one sentence.
    Refused {
        /// Why.
        reason: String,
    },
    /// The model the master learned from the team's experience, for the decision level.
    Model(ModelUpdate),
}

/// From a reasoning agent to the master.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ReasoningToMaster {
    /// "I am alive", sent every cycle (or every few): the robot's state as the master needs it.
    Heartbeat {
        /// Where the robot is.
        pose: Pose,
        /// Health in [0, 1] (battery, damage).
        health: f64,
        /// The role it is playing.
        role: Option<String>,
        /// Its stage in that role (row of the task's requirement matrix).
        stage: usize,
    },
    /// A fault the robot detected itself; the master treats it as lost at once.
    Fault {
        /// What failed.
        reason: String,
    },
    /// A new robot asks to join, with its ability matrices A_r: for each task the master
    /// knows, by task name, one row per stage and one weight per ability.
    JoinRequest {
        /// (task name, A_r rows).
        abilities: Vec<(String, Vec<Vec<f64>>)>,
        /// Health in [0, 1].
        health: f64,
        /// Where it is.
        pose: Pose,
    },
    /// Something the robot experienced, for the team's learning.
    Experience(Experience),
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::message::Wire;

    #[test]
    fn join_request_round_trips() {
        let m = ReasoningToMaster::JoinRequest {
            abilities: vec![("keeper".into(), vec![vec![0.5, 1.0]])],
            health: 1.0,
            pose: Pose::new(0.0, 1.0, 0.0),
        };
        assert_eq!(ReasoningToMaster::decode(&m.encode()).unwrap(), m);
        let r = MasterToReasoning::Refused {
            reason: "no".into(),
        };
        assert_eq!(MasterToReasoning::decode(&r.encode()).unwrap(), r);
    }

    #[test]
    fn nan_health_does_not_decode() {
        let m = ReasoningToMaster::Heartbeat {
            pose: Pose::default(),
            health: f64::NAN,
            role: None,
            stage: 0,
        };
        assert!(ReasoningToMaster::decode(&m.encode()).is_err());
    }
}
