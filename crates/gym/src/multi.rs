//! rSoccer's `VSSMA-v0` (its `VSSMAEnv`, `rsoccer_gym/vss/env_ma/vss_gym_ma.py`): the
//! three blue robots as agents, each observing what that environment shows a robot (40
//! values: the ball, itself, its teammates, the opponents) and rewarded as it rewards one
//! (±10 to each for a goal; otherwise the team's ball-potential gradient, 0.8, plus its own
//! move-to-ball, 0.2, and energy, 2e-4, terms), 25 ms a step, 1200 steps or a goal.
//!
//! rSoccer's opponents there need trained torch models its package does not ship; here
//! yellow is hymas's simple team, the team's attacker skill on the robot nearest the ball
//! and the others holding their kick-off spots, played through the match layer (its camera
//! and world model). The match starts from the kick-off formation, not rSoccer's random
//! start, and the physics is hymas's.

use std::sync::{Arc, Mutex};

use hymas_lab::config::Config;
use hymas_sim::{League, PlayerId, Pose, RobotType, Team, WheelCommand, WorldState};
use hymas_team::matches::{
    ExternalSide, Match, MatchSetup, MatchSide, SideContext, SideInput, SideOutput, SideTally,
    TeamKind, match_sim_config,
};
use hymas_team::shooting::{GeometricShot, ShotDecision};

use crate::error::{GymError, Result};
use crate::render::{Frame, render};
use crate::vss::{
    MAX_STEPS, OBSERVATIONS, RewardTerms, STEP_SECONDS, Scale, TEAM_SIZE, ball_potential,
    episode_end, move_reward, potential_gradient, seen_ball, seen_robot, wheel_speeds,
};

/// Blue's side: the agents' wheel speeds, as the task last set them.
struct Agents(Arc<Mutex<Vec<(PlayerId, WheelCommand)>>>);

impl MatchSide for Agents {
    fn play(&mut self, _input: &SideInput<'_>) -> hymas_team::Result<SideOutput> {
        Ok(SideOutput {
            commands: self.0.lock().expect("one match a task").clone(),
            ..SideOutput::default()
        })
    }

    fn robot_failed(&mut self, _: u8, _: f64) {}

    fn robot_joined(&mut self, _: u8, _: &RobotType, _: Pose) -> hymas_team::Result<()> {
        Ok(())
    }

    fn tally(&self) -> SideTally {
        SideTally::default()
    }
}

/// What a step gave the three agents.
#[derive(Debug, Clone, PartialEq)]
pub struct MultiStep {
    /// Each blue robot's observation.
    pub observations: [[f32; OBSERVATIONS]; TEAM_SIZE],
    /// Each blue robot's reward.
    pub rewards: [f64; TEAM_SIZE],
    /// A goal ended the episode.
    pub terminated: bool,
    /// The episode reached its 1200 steps.
    pub truncated: bool,
}

/// `VSSMA-v0`: the three blue robots against hymas's simple team.
pub struct VssMulti {
    config: Config,
    game: Option<Match>,
    commands: Arc<Mutex<Vec<(PlayerId, WheelCommand)>>>,
    potential: Option<f64>,
    steps: u32,
    over: Option<&'static str>,
}

impl VssMulti {
    /// The task; call [`reset`](Self::reset) first.
    pub fn new() -> Self {
        // VSS-v0's 25 ms control cycle (three 120 Hz substeps); the match's camera stays.
        let mut config = Config::default();
        config.sim.physics.control_hz = 1.0 / STEP_SECONDS;
        config.sim.physics.substeps = 3;
        Self {
            config,
            game: None,
            commands: Arc::default(),
            potential: None,
            steps: 0,
            over: Some("not started"),
        }
    }

    /// Starts an episode from the kick-off, the opponents' and the camera's randomness
    /// from `seed`; returns the agents' observations.
    pub fn reset(&mut self, seed: u64) -> Result<[[f32; OBSERVATIONS]; TEAM_SIZE]> {
        let mut setup = self.setup();
        setup.seed = seed;
        let commands = self.commands.clone();
        let make: ExternalSide<'_> = Box::new(move |_: &SideContext<'_>| {
            Ok(Box::new(Agents(commands)) as Box<dyn MatchSide>)
        });
        let shot: Arc<dyn ShotDecision> = Arc::new(GeometricShot);
        let external = (Team::Blue, make);
        let game =
            Match::with_external(&self.config.sim, &self.config.team, &setup, shot, external)?;
        let observations = observe(&game.world().state(), &self.config);
        self.game = Some(game);
        self.commands.lock().expect("one match a task").clear();
        self.potential = None;
        self.steps = 0;
        self.over = None;
        Ok(observations)
    }

    /// Plays 25 ms with each blue robot's wheels at its action (fractions of rSoccer's top
    /// speed).
    pub fn step(&mut self, actions: [[f64; 2]; TEAM_SIZE]) -> Result<MultiStep> {
        if let Some(why) = self.over {
            return Err(GymError::EpisodeOver(why));
        }
        for (k, action) in actions.iter().enumerate() {
            if let Some(i) = action.iter().position(|a| !a.is_finite()) {
                return Err(GymError::Invalid(format!(
                    "robot {k}'s action {i} is {}: actions must be finite numbers",
                    action[i]
                )));
            }
        }
        let sent = actions.map(wheel_speeds);
        *self.commands.lock().expect("one match a task") = (0..TEAM_SIZE)
            .map(|k| {
                let [l, r] = sent[k];
                (PlayerId::new(Team::Blue, k as u8), WheelCommand::new(l, r))
            })
            .collect();
        let game = self.game.as_mut().expect("started above");
        let before = game.score();
        game.step(false)?;
        let state = game.world().state();
        // The match's referee counts the goal (the ball's centre past the goal line, as
        // rSoccer's rule) and restarts from the kick-off in the same cycle.
        let after = game.score();
        let scored = if after.0 > before.0 {
            Some(Team::Blue)
        } else if after.1 > before.1 {
            Some(Team::Yellow)
        } else {
            None
        };
        self.steps += 1;
        let observations = observe(&state, &self.config);
        let (rewards, terminated) = match scored {
            Some(team) => {
                let reward = if team == Team::Blue { 10.0 } else { -10.0 };
                ([reward; TEAM_SIZE], true)
            }
            None => (self.shaping(&state, &sent), false),
        };
        let (truncated, over) = episode_end(terminated, self.steps);
        self.over = over;
        Ok(MultiStep {
            observations,
            rewards,
            terminated,
            truncated,
        })
    }

    /// The match's world now, from above (the true state); `None` before the first reset.
    pub fn render(&self) -> Option<Frame> {
        let world = self.game.as_ref()?.world();
        // The match's own simulator parameters: the team's robot types added.
        let sim = match_sim_config(&self.config.sim, &self.config.team, &self.setup());
        Some(render(&world.state(), world.field(), &sim))
    }

    fn shaping(&mut self, state: &WorldState, sent: &[[f64; 2]; TEAM_SIZE]) -> [f64; TEAM_SIZE] {
        let field = &self.config.sim.small.field;
        let [bx, by, ..] = seen_ball(state, Team::Blue);
        let potential = ball_potential(field, [bx, by]);
        let gradient = potential_gradient(self.potential.replace(potential), potential);
        std::array::from_fn(|k| {
            let me = PlayerId::new(Team::Blue, k as u8);
            let [x, y, _, vx, vy, _] = seen_robot(state, me, Team::Blue);
            let moving = move_reward([bx, by], [x, y], [vx, vy]);
            RewardTerms::of(moving, gradient, sent[k]).total()
        })
    }
}

impl VssMulti {
    /// The match an episode plays, but for its seed.
    fn setup(&self) -> MatchSetup {
        let mut setup = MatchSetup::new(League::Small, TEAM_SIZE, 0);
        setup.blue = TeamKind::External;
        setup.yellow = TeamKind::Simple;
        // Long enough for the 1200 steps, so that no half time falls inside an episode.
        setup.minutes = 4.0 * f64::from(MAX_STEPS) * STEP_SECONDS / 60.0;
        setup
    }
}

impl Default for VssMulti {
    fn default() -> Self {
        Self::new()
    }
}

/// rSoccer's `VSSMAEnv` observation of each blue robot: the ball, itself, its teammates,
/// then the opponents.
fn observe(state: &WorldState, config: &Config) -> [[f32; OBSERVATIONS]; TEAM_SIZE] {
    let scale = Scale::of(&config.sim.small.field);
    std::array::from_fn(|k| {
        let me = PlayerId::new(Team::Blue, k as u8);
        let mut out = Vec::with_capacity(OBSERVATIONS);
        scale.push_ball(&mut out, seen_ball(state, Team::Blue));
        scale.push_mate(&mut out, seen_robot(state, me, Team::Blue));
        for mate in (0..TEAM_SIZE as u8).filter(|m| *m != k as u8) {
            scale.push_mate(
                &mut out,
                seen_robot(state, PlayerId::new(Team::Blue, mate), Team::Blue),
            );
        }
        for opponent in 0..TEAM_SIZE as u8 {
            let id = PlayerId::new(Team::Yellow, opponent);
            scale.push_opponent(&mut out, seen_robot(state, id, Team::Blue));
        }
        std::array::from_fn(|i| out[i] as f32)
    })
}
