//! Learning from experience during play (Sec. 2 (3)): each side's record of the shots its
//! attackers commit to ([`ShotLog`], [`ShotRecord`]), how a learner explores
//! ([`Exploration`]), and the master's [`ShotLearner`], which retrains the success model on
//! the team's shots and shares it with every reasoning agent; in a series, the grid
//! searches its learners run ahead of the matches that need them ([`SearchesAhead`]); and
//! the master's [`AttackLearner`], which learns which robot types attack well from what
//! their attacks achieved ([`AttackMeter`]) and reassigns roles with it.

mod ahead;
mod attackers;
mod experience;
mod exploration;
mod knowledge;
mod learner;

pub use ahead::SearchesAhead;
pub use attackers::{
    AttackEstimate, AttackLearner, AttackMember, AttackMeter, AttackRecord, REPORT_EVERY,
    TeamLearning, Verdict, Z, attack_estimates, attack_experience, attack_of,
};
pub use experience::{DecidedShot, Explore, RobotShots, ShotLog, ShotOutcome, ShotRecord};
pub use exploration::Exploration;
pub use knowledge::{
    KNOWLEDGE_FORMAT_VERSION, Knowledge, KnowledgeError, learning_physics, team_attack_estimates,
};
pub use learner::{
    AttackTally, LearningConfig, LearningTally, ShotLearner, TRIAL_MINUTES, experience_of,
    shared_decision, training_samples,
};

pub(crate) use experience::ShotBook;
