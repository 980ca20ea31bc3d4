//! A side of a match: what plays one team's robots. The match loop gives each side the
//! time and the shared world model every control cycle and takes wheel commands and notes
//! back; a new kind of side (an external client, a learned team) implements [`MatchSide`].

use std::sync::Arc;

use hymas_sim::{PlannedPath, PlayerId, Pose, RobotType, RoleLabel, Team, WheelCommand, World};

use crate::error::{Result, parameter};
use crate::learning::{AttackRecord, LearningTally, SearchesAhead, ShotLog, ShotRecord};
use crate::master::Role;
use crate::matches::report::SideTally;
use crate::matches::setup::{MatchSetup, TeamConfig, ValidTeamConfig};
use crate::perception::{SharedView, WorldModel};
use crate::shooting::ShotDecision;

/// What a side gets each control cycle, besides its own game view.
pub struct SideInput<'a> {
    /// Simulated time (s).
    pub time: f64,
    /// The world model, filtered from the camera (the view is made from it).
    pub model: &'a WorldModel,
    /// Whether the cycle is recorded (the side should then fill the notes).
    pub want_frame: bool,
}

/// What a side returns each control cycle.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SideOutput {
    /// Wheel commands for its robots.
    pub commands: Vec<(PlayerId, WheelCommand)>,
    /// Its robots' roles, for the replay.
    pub roles: Vec<RoleLabel>,
    /// Where its robots are going, for the replay.
    pub paths: Vec<PlannedPath>,
    /// Its decisions, for the replay.
    pub notes: Vec<String>,
}

/// One team's play in a match.
pub trait MatchSide: Send {
    /// One control cycle: the side's wheel commands (and, when recorded, notes).
    fn play(&mut self, input: &SideInput<'_>) -> Result<SideOutput>;

    /// Robot `number` broke down at `time` (it is switched off in the simulator already).
    fn robot_failed(&mut self, number: u8, time: f64);

    /// Robot `number`, of `robot_type`, was added to the field at `pose`.
    fn robot_joined(&mut self, number: u8, robot_type: &RobotType, pose: Pose) -> Result<()>;

    /// The teams changed ends at half time.
    fn ends_changed(&mut self) {}

    /// The current roles of its robots: (number, role); none for a side without roles.
    fn roles(&self) -> Vec<(u8, Role)> {
        Vec::new()
    }

    /// The master's current assignment: (number, role); none for a side without one.
    fn assignment(&self) -> Vec<(u8, Role)> {
        Vec::new()
    }

    /// What the side has counted so far.
    fn tally(&self) -> SideTally;

    /// What its learning has counted so far; none for a side that does not learn.
    fn learning(&self) -> Option<LearningTally> {
        None
    }

    /// The attacks its robots reported so far, when its master learns which types attack.
    fn attacks(&self) -> Vec<AttackRecord> {
        Vec::new()
    }
}

/// What a side is built from.
pub struct SideContext<'a> {
    /// The simulator, with every robot placed.
    pub world: &'a World,
    /// The team's parameters.
    pub team: &'a TeamConfig,
    /// The match's setup.
    pub setup: &'a MatchSetup,
    /// The side's colour.
    pub colour: Team,
    /// Control period (s).
    pub dt: f64,
    /// The side's game view, which the match writes between cycles.
    pub view: SharedView,
    /// The attackers' shooting decision.
    pub shot: Arc<dyn ShotDecision>,
    /// Where each robot's shooting decisions are kept (hand each robot
    /// [`ShotLog::for_robot`]), for the match's shot records.
    pub shot_log: ShotLog,
    /// When the side learns during play: the experience it starts from.
    pub learning: Option<&'a LearningStart>,
}

/// Blue frozen with knowledge of its own (`--knowledge`, a learning series' end): its
/// team's parameters and its attackers' shooting decision, where a hymas yellow keeps the
/// match's.
#[derive(Clone)]
pub struct BlueKnowledge {
    /// Blue's parameters (the match's, with what the knowledge changes).
    pub team: ValidTeamConfig,
    /// Blue's attackers' shooting decision.
    pub shot: Arc<dyn ShotDecision>,
}

/// What a learning side starts a match from.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LearningStart {
    /// The team's shots in earlier matches, in order.
    pub experience: Vec<ShotRecord>,
    /// Its robots' attacks in earlier matches, in order (when it learns which types attack).
    pub attacks: Vec<AttackRecord>,
    /// The seed of its retrains and of its exploring draws.
    pub seed: u64,
    /// In a series: the grid searches its learners share, and the seed of the next match,
    /// whose first search this match starts ([`SearchesAhead`]).
    pub ahead: Option<(SearchesAhead, Option<u64>)>,
}

/// What builds an external side from its context.
pub type ExternalSide<'a> = Box<dyn FnOnce(&SideContext<'_>) -> Result<Box<dyn MatchSide>> + 'a>;

/// The error for an external side with nothing to play it.
pub fn external_refused(colour: Team) -> crate::error::TeamError {
    parameter(
        &colour.to_string(),
        "an external side is played by code outside hymas (a Python object through \
         hymas.match); hymas plays only hymas and simple",
    )
}
