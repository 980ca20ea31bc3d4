//! VSS-v0's world with every robot an agent, for multi-agent learning (PettingZoo): the six
//! robots of both teams are driven by their agents' actions, nothing on noise. Each agent
//! sees what rSoccer's multi-agent environment (`VSSMAEnv`) shows a robot: the ball, itself,
//! its teammates, then the opponents (40 values, normalised as VSS-v0's), yellow's agents
//! with the field turned half a turn so that every agent attacks towards +x. Each is
//! rewarded as `VSSMAEnv` rewards a robot: ±10 to the whole team for a goal; otherwise the
//! team's ball-potential gradient (0.8) plus its own move-to-ball (0.2) and energy (2e-4)
//! terms.

use hymas_sim::{PlayerId, SimConfig, Team, World, WorldState};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::error::{GymError, Result};
use crate::render::{Frame, render};
use crate::vss::{
    OBSERVATIONS, RewardTerms, Scale, TEAM_SIZE, ball_potential, command, episode_end, move_reward,
    new_world, place_start, potential_gradient, seen_ball, seen_robot, vss_config, wheel_speeds,
};

/// Agents: blue 0, 1, 2, then yellow 0, 1, 2.
pub const AGENTS: usize = 2 * TEAM_SIZE;

/// What one step gave every agent, in [`VssPlayers::agents`]' order.
#[derive(Debug, Clone, PartialEq)]
pub struct PlayersStep {
    /// Each agent's observation.
    pub observations: [[f32; OBSERVATIONS]; AGENTS],
    /// Each agent's reward.
    pub rewards: [f64; AGENTS],
    /// A goal ended the episode (for every agent).
    pub terminated: bool,
    /// The episode reached its last step (for every agent).
    pub truncated: bool,
}

/// Every robot of VSS-v0 an agent.
pub struct VssPlayers {
    config: SimConfig,
    rng: ChaCha8Rng,
    world: World,
    /// Each team's ball potential after the last step, as the team sees it.
    potentials: Option<[f64; 2]>,
    steps: u32,
    over: Option<&'static str>,
}

impl VssPlayers {
    /// Six agents whose first episode starts from `seed`; call [`reset`](Self::reset) first.
    pub fn new(seed: u64) -> Result<Self> {
        let config = vss_config();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let world = new_world(&config, &mut rng)?;
        Ok(Self {
            config,
            rng,
            world,
            potentials: None,
            steps: 0,
            over: Some("not started"),
        })
    }

    /// The agents' robots, in the order of observations, actions and rewards.
    pub fn agents() -> [PlayerId; AGENTS] {
        std::array::from_fn(|k| {
            let team = if k < TEAM_SIZE {
                Team::Blue
            } else {
                Team::Yellow
            };
            PlayerId::new(team, (k % TEAM_SIZE) as u8)
        })
    }

    /// Starts an episode from rSoccer's random start, from `seed` when given; returns each
    /// agent's observation.
    pub fn reset(&mut self, seed: Option<u64>) -> Result<[[f32; OBSERVATIONS]; AGENTS]> {
        if let Some(seed) = seed {
            self.rng = ChaCha8Rng::seed_from_u64(seed);
        }
        self.world = new_world(&self.config, &mut self.rng)?;
        place_start(&mut self.world, &mut self.rng, Self::agents().into_iter())?;
        self.potentials = None;
        self.steps = 0;
        self.over = None;
        Ok(self.observe(&self.world.state()))
    }

    /// Plays 25 ms with each agent's wheels at its action (fractions of rSoccer's top
    /// speed, left then right). Every action is checked before anything moves.
    pub fn step(&mut self, actions: [[f64; 2]; AGENTS]) -> Result<PlayersStep> {
        if let Some(why) = self.over {
            return Err(GymError::EpisodeOver(why));
        }
        for (agent, action) in actions.iter().enumerate() {
            if let Some(index) = action.iter().position(|a| !a.is_finite()) {
                return Err(GymError::Invalid(format!(
                    "agent {}'s action {index} is {}: actions must be finite numbers",
                    agent_name(agent),
                    action[index]
                )));
            }
        }
        let sent = actions.map(wheel_speeds);
        let commands: Vec<_> = (Self::agents().into_iter())
            .zip(sent)
            .map(|(id, wheels)| (id, command(wheels)))
            .collect();
        let state = self.world.step(&commands)?.state;
        self.steps += 1;
        let (rewards, terminated) = self.rewards(&state, &sent);
        let (truncated, over) = episode_end(terminated, self.steps);
        self.over = over;
        Ok(PlayersStep {
            observations: self.observe(&state),
            rewards,
            terminated,
            truncated,
        })
    }

    /// The world now, from above.
    pub fn render(&self) -> Frame {
        render(&self.world.state(), &self.config.small.field, &self.config)
    }

    fn observe(&self, state: &WorldState) -> [[f32; OBSERVATIONS]; AGENTS] {
        let scale = Scale::of(&self.config.small.field);
        let agents = Self::agents();
        std::array::from_fn(|k| {
            let me = agents[k];
            let team = me.team;
            let mut out = Vec::with_capacity(OBSERVATIONS);
            scale.push_ball(&mut out, seen_ball(state, team));
            scale.push_mate(&mut out, seen_robot(state, me, team));
            for mate in agents.iter().filter(|a| a.team == team && **a != me) {
                scale.push_mate(&mut out, seen_robot(state, *mate, team));
            }
            for opponent in agents.iter().filter(|a| a.team != team) {
                scale.push_opponent(&mut out, seen_robot(state, *opponent, team));
            }
            std::array::from_fn(|i| out[i] as f32)
        })
    }

    fn rewards(&mut self, state: &WorldState, sent: &[[f64; 2]; AGENTS]) -> ([f64; AGENTS], bool) {
        let field = self.config.small.field.clone();
        let x = state.ball.position[0];
        let scored = if x > field.length / 2.0 {
            Some(Team::Blue)
        } else if x < -field.length / 2.0 {
            Some(Team::Yellow)
        } else {
            None
        };
        let agents = Self::agents();
        if let Some(scorer) = scored {
            let rewards = agents.map(|a| if a.team == scorer { 10.0 } else { -10.0 });
            return (rewards, true);
        }
        let potentials = [Team::Blue, Team::Yellow].map(|team| {
            let [x, y, ..] = seen_ball(state, team);
            ball_potential(&field, [x, y])
        });
        let previous = self.potentials.replace(potentials);
        let gradients: [f64; 2] =
            std::array::from_fn(|t| potential_gradient(previous.map(|p| p[t]), potentials[t]));
        let rewards = std::array::from_fn(|k| {
            let me = agents[k];
            let [x, y, ..] = seen_ball(state, me.team);
            let [rx, ry, _, vx, vy, _] = seen_robot(state, me, me.team);
            let moving = move_reward([x, y], [rx, ry], [vx, vy]);
            let gradient = gradients[usize::from(me.team == Team::Yellow)];
            RewardTerms::of(moving, gradient, sent[k]).total()
        });
        (rewards, false)
    }
}

/// Agent `k`'s name: `blue_0` .. `yellow_2`.
pub fn agent_name(k: usize) -> String {
    let team = if k < TEAM_SIZE { "blue" } else { "yellow" };
    format!("{team}_{}", k % TEAM_SIZE)
}
