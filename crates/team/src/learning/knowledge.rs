//! What a learning team knows at the end of a series, as a file (`hymas match
//! --save-knowledge`, `--knowledge`): its experience, every shot it committed to, and the
//! model the next match's master would start from, trained on that experience before
//! kick-off; and, when the master learned which types attack well, its robots' attacks and
//! its verdict on each type. A series started from it goes on as the longer series would
//! have; a team frozen with it shoots with that model, assigns the attacker's role by those
//! verdicts, and learns nothing more.

use std::collections::BTreeMap;
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use hymas_sim::{PlayerId, SimConfig, Team, World};

use crate::learning::{
    AttackEstimate, AttackLearner, AttackRecord, LearningConfig, ShotLearner, ShotRecord,
    training_samples,
};
use crate::matches::{
    BlueKnowledge, MatchSetup, TeamConfig, ValidTeamConfig, match_lineup, match_sim_config,
};
use crate::shooting::{GeometricShot, ShotDecision, ShotModel, ShotPhysics};

/// The name in every knowledge file.
const FORMAT: &str = "hymas-knowledge";

/// The knowledge file's format version; others are refused.
pub const KNOWLEDGE_FORMAT_VERSION: u32 = 1;

/// A knowledge file that cannot be read or made.
#[derive(Debug, thiserror::Error)]
pub enum KnowledgeError {
    /// Not JSON of a knowledge file.
    #[error("not a hymas knowledge file: {0}")]
    NotKnowledge(String),
    /// Another format version.
    #[error(
        "knowledge format version {0} is not one this hymas reads ({KNOWLEDGE_FORMAT_VERSION})"
    )]
    Version(u32),
    /// The model in the file cannot be read.
    #[error("its model: {0}")]
    Model(String),
    /// The knowledge was learned in matches of other kinematics than these.
    #[error(
        "it was learned in matches of another field, ball, opponents' robots or \
         [team.learning] shot_speed than this one's, and its model reads shots with those"
    )]
    OtherPhysics,
    /// The model could not be trained on the experience.
    #[error("the model could not be trained on its {shots} shots: {why}")]
    Training {
        /// Shots of experience.
        shots: usize,
        /// What the training said.
        why: String,
    },
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct KnowledgeFile {
    format: String,
    format_version: u32,
    matches: u64,
    next_seed: u64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    model: Option<serde_json::Value>,
    experience: Vec<ShotRecord>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    attacks: Vec<AttackRecord>,
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    attackers: BTreeMap<String, AttackEstimate>,
}

/// A learning team's knowledge after some matches.
#[derive(Debug, Clone, PartialEq)]
pub struct Knowledge {
    /// Matches it was learned over, earlier knowledge's included.
    pub matches: u64,
    /// The seed of the match that would come next, which the model was trained with.
    pub next_seed: u64,
    /// Every shot, in order.
    pub experience: Vec<ShotRecord>,
    /// The model the next match would start from; `None` while the shots that teach are
    /// fewer than `[team.learning] first_model_after`, when the team shoots by its
    /// starting rule.
    pub model: Option<ShotModel>,
    /// Every attack its robots reported, in order, when the master learned which types
    /// attack well.
    pub attacks: Vec<AttackRecord>,
    /// What those attacks say of each type (empty when it did not learn it).
    pub attackers: BTreeMap<String, AttackEstimate>,
}

impl Knowledge {
    /// The knowledge of `experience` after `matches`: the model trained as the master of
    /// the match seeded `next_seed` trains it before kick-off, when the team learns to
    /// shoot (`config.shots`); a team that does not keeps its shots but learned no model.
    /// (The shots are recorded either way: a series from the knowledge that does learn to
    /// shoot starts from them.)
    ///
    /// # Errors
    ///
    /// A model that cannot be trained on the shots.
    pub fn learned(
        config: LearningConfig,
        physics: ShotPhysics,
        (matches, next_seed): (u64, u64),
        experience: Vec<ShotRecord>,
    ) -> Result<Self, KnowledgeError> {
        let shots = training_samples(&experience).len();
        let model = if config.shots {
            ShotLearner::new(config, physics, next_seed, experience.clone())
                .starting_model()
                .map_err(|why| KnowledgeError::Training { shots, why })?
        } else {
            None
        };
        Ok(Self {
            matches,
            next_seed,
            experience,
            model,
            attacks: Vec::new(),
            attackers: BTreeMap::new(),
        })
    }

    /// The same knowledge with what its robots' `attacks` taught blue's master in matches
    /// of `setup`.
    ///
    /// # Errors
    ///
    /// A setup or lineup the simulator refuses.
    pub fn with_attacks(
        mut self,
        (sim, team, setup): (&SimConfig, &ValidTeamConfig, &MatchSetup),
        attacks: Vec<AttackRecord>,
    ) -> crate::Result<Self> {
        self.attackers = team_attack_estimates(sim, team, setup, &attacks)?;
        self.attacks = attacks;
        Ok(self)
    }

    /// Blue frozen with this knowledge in matches of `team`: its verdicts in its team's
    /// parameters ([`Knowledge::frozen_team`]), and its model, or the geometric rule
    /// without one.
    ///
    /// # Errors
    ///
    /// Verdicts the team's check refuses (a type not in its lineup).
    pub fn blue(&self, team: &TeamConfig) -> crate::Result<BlueKnowledge> {
        let shot: Arc<dyn ShotDecision> = match &self.model {
            Some(model) => Arc::new(model.clone()),
            None => Arc::new(GeometricShot),
        };
        Ok(BlueKnowledge {
            team: self.frozen_team(team).check()?,
            shot,
        })
    }

    /// `team` frozen with this knowledge's verdicts: each type's ball control in attack
    /// as they set it ([`TeamConfig::attacker_ball_control`]).
    pub fn frozen_team(&self, team: &TeamConfig) -> TeamConfig {
        let mut frozen = team.clone();
        for (name, estimate) in &self.attackers {
            frozen
                .attacker_ball_control
                .insert(name.clone(), estimate.attacker_ball_control);
        }
        frozen
    }

    /// Refuses knowledge whose model was trained with other kinematics than `physics`,
    /// a match's ([`learning_physics`]): its inputs would describe another game.
    ///
    /// # Errors
    ///
    /// [`KnowledgeError::OtherPhysics`].
    pub fn check_physics(&self, physics: &ShotPhysics) -> Result<(), KnowledgeError> {
        match self.model.as_ref().and_then(ShotModel::physics) {
            Some(own) if own != physics => Err(KnowledgeError::OtherPhysics),
            _ => Ok(()),
        }
    }

    /// The knowledge as JSON.
    pub fn to_json(&self) -> Result<String, KnowledgeError> {
        let model = self
            .model
            .as_ref()
            .map(|m| {
                let text = m
                    .to_json()
                    .map_err(|e| KnowledgeError::Model(e.to_string()))?;
                serde_json::from_str(&text).map_err(|e| KnowledgeError::Model(e.to_string()))
            })
            .transpose()?;
        let file = KnowledgeFile {
            format: FORMAT.to_owned(),
            format_version: KNOWLEDGE_FORMAT_VERSION,
            matches: self.matches,
            next_seed: self.next_seed,
            model,
            experience: self.experience.clone(),
            attacks: self.attacks.clone(),
            attackers: self.attackers.clone(),
        };
        serde_json::to_string(&file).map_err(|e| KnowledgeError::NotKnowledge(e.to_string()))
    }

    /// Reads knowledge [`Knowledge::to_json`] wrote.
    ///
    /// # Errors
    ///
    /// Text that is not a knowledge file, another format version, a model that does not
    /// read.
    pub fn from_json(text: &str) -> Result<Self, KnowledgeError> {
        let value: serde_json::Value =
            serde_json::from_str(text).map_err(|e| KnowledgeError::NotKnowledge(e.to_string()))?;
        if value.get("format").and_then(|f| f.as_str()) != Some(FORMAT) {
            return Err(KnowledgeError::NotKnowledge(format!(
                "no \"format\": \"{FORMAT}\""
            )));
        }
        match value
            .get("format_version")
            .and_then(serde_json::Value::as_u64)
        {
            Some(version) if version == u64::from(KNOWLEDGE_FORMAT_VERSION) => {}
            Some(version) => {
                return Err(KnowledgeError::Version(
                    u32::try_from(version).unwrap_or(u32::MAX),
                ));
            }
            None => return Err(KnowledgeError::NotKnowledge("no format_version".into())),
        }
        let file: KnowledgeFile = serde_json::from_value(value)
            .map_err(|e| KnowledgeError::NotKnowledge(e.to_string()))?;
        let model = file
            .model
            .map(|m| {
                ShotModel::from_json(&m.to_string())
                    .map_err(|e| KnowledgeError::Model(e.to_string()))
            })
            .transpose()?;
        Ok(Self {
            matches: file.matches,
            next_seed: file.next_seed,
            experience: file.experience,
            model,
            attacks: file.attacks,
            attackers: file.attackers,
        })
    }
}

/// The kinematics a hymas blue side's learner computes its model's inputs with in matches
/// of `setup`: the field, the ball and yellow's robots.
///
/// # Errors
///
/// A setup or lineup the simulator refuses.
pub fn learning_physics(
    sim: &SimConfig,
    team: &ValidTeamConfig,
    setup: &MatchSetup,
) -> crate::Result<ShotPhysics> {
    let world = match_world(sim, team, setup)?;
    let opponent = world.robot_type(PlayerId::new(Team::Yellow, 0))?;
    Ok(ShotPhysics::for_match(
        world.field(),
        &world.config().ball,
        opponent,
        team.learning.shot_speed,
    ))
}

/// Each type of blue's lineup in matches of `setup`: what `attacks` teach its master of
/// it as attacker, as the master of a match from them would judge it
/// ([`AttackLearner::for_team`]).
///
/// # Errors
///
/// A setup or lineup the simulator refuses.
pub fn team_attack_estimates(
    sim: &SimConfig,
    team: &ValidTeamConfig,
    setup: &MatchSetup,
    attacks: &[AttackRecord],
) -> crate::Result<BTreeMap<String, AttackEstimate>> {
    let world = match_world(sim, team, setup)?;
    let members = (0..setup.team_size as u8)
        .map(|k| Ok((k, world.robot_type(PlayerId::new(Team::Blue, k))?.clone())))
        .collect::<crate::Result<Vec<_>>>()?;
    let learner = AttackLearner::for_team(team, &members, attacks.to_vec(), Arc::default());
    Ok(learner.estimates())
}

/// The world of a match of `setup`, its robots placed.
fn match_world(
    sim: &SimConfig,
    team: &ValidTeamConfig,
    setup: &MatchSetup,
) -> crate::Result<World> {
    let sim = match_sim_config(sim, team, setup);
    Ok(World::new(
        &sim,
        setup.league,
        &match_lineup(team, setup),
        setup.seed,
    )?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learning::learner::tests::{physics, record};

    #[test]
    fn knowledge_survives_its_file_and_its_model_is_the_next_kick_offs() {
        let experience: Vec<ShotRecord> = (0..120).map(record).collect();
        let config = LearningConfig::default();
        let knowledge = Knowledge::learned(config, physics(), (3, 9), experience.clone()).unwrap();
        let model = knowledge.model.clone().expect("120 shots train a model");
        // The master of match 9 starts from the same model.
        let mut learner = ShotLearner::new(config, physics(), 9, experience);
        let first = hymas_agents::Learning::poll(&mut learner, 0, 0.0).unwrap();
        assert_eq!(ShotModel::from_json(&first.content).unwrap(), model);
        let again = Knowledge::from_json(&knowledge.to_json().unwrap()).unwrap();
        assert_eq!(again, knowledge);
        assert!(knowledge.check_physics(&physics()).is_ok());
        let mut faster = physics();
        faster.shot_speed = 1.5;
        assert!(matches!(
            knowledge.check_physics(&faster),
            Err(KnowledgeError::OtherPhysics)
        ));
        // Too few shots: no model, the starting rule plays.
        let few = Knowledge::learned(config, physics(), (1, 2), (0..30).map(record).collect());
        assert_eq!(few.unwrap().model, None);
        // A team that learns only which types attack learned no shot model from its shots.
        let attackers = LearningConfig {
            shots: false,
            attackers: true,
            ..config
        };
        let kept = Knowledge::learned(attackers, physics(), (3, 9), (0..120).map(record).collect());
        let kept = kept.unwrap();
        assert_eq!((kept.model, kept.experience.len()), (None, 120));
    }

    #[test]
    fn a_file_of_another_kind_or_version_is_refused_by_name() {
        let knowledge = Knowledge::learned(
            LearningConfig::default(),
            physics(),
            (1, 2),
            vec![record(0)],
        )
        .unwrap();
        let text = knowledge.to_json().unwrap();
        let refusal = |text: &str| Knowledge::from_json(text).unwrap_err().to_string();
        assert!(refusal("{").starts_with("not a hymas knowledge file"));
        assert!(refusal("{\"format\": \"hymas-rbf\"}").contains("no \"format\""));
        let newer = text.replace("\"format_version\":1", "\"format_version\":7");
        assert_eq!(
            refusal(&newer),
            "knowledge format version 7 is not one this hymas reads (1)"
        );
        let extra = text.replacen('{', "{\"shots\":3,", 1);
        assert!(
            refusal(&extra).contains("unknown field `shots`"),
            "{}",
            refusal(&extra)
        );
    }
}
