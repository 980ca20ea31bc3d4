//! A full hymas match with the blue team under the agent's control (`hymas/Match-v0`): the
//! agent is blue's side of the match layer, so the referee's restarts, half time, the
//! camera's noise and the world model are the match's own; yellow is hymas's team or the
//! simple one. A step is one control cycle (1/60 s); the reward is +1 for a blue goal and
//! -1 for a yellow one; the episode is the whole match.

use std::sync::{Arc, Mutex};

use hymas_lab::config::Config;
use hymas_sim::{PlayerId, Pose, RobotType, Team, WheelCommand};
use hymas_team::matches::{
    ExternalSide, HymasSide, Match, MatchSetup, MatchSide, SideContext, SideInput, SideOutput,
    SideTally, TeamKind, match_sim_config,
};
use hymas_team::perception::{GameView, SharedView};
use hymas_team::shooting::{GeometricShot, ShotDecision};

use crate::error::{GymError, Result};
use crate::render::{Frame, render};

/// What the agent's side shares with the task: the wheel speeds to send and the view the
/// match writes.
#[derive(Default)]
struct Shared {
    commands: Vec<(PlayerId, WheelCommand)>,
    view: Option<SharedView>,
}

/// What the agent controls of blue.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Control {
    /// Every blue robot.
    Team,
    /// Blue robot 0; hymas's team (master, roles, agents) plays the others.
    Robot,
}

/// Blue's side: the agent's robots take whatever the task last put in `shared`; with
/// [`Control::Robot`], hymas's side plays the rest.
struct AgentSide {
    shared: Arc<Mutex<Shared>>,
    rest: Option<Box<dyn MatchSide>>,
}

impl MatchSide for AgentSide {
    fn play(&mut self, input: &SideInput<'_>) -> hymas_team::Result<SideOutput> {
        let commands = self
            .shared
            .lock()
            .expect("one match a task")
            .commands
            .clone();
        let mut out = match &mut self.rest {
            Some(rest) => rest.play(input)?,
            None => SideOutput::default(),
        };
        out.commands
            .retain(|(id, _)| commands.iter().all(|(agent, _)| agent != id));
        out.commands.extend(commands);
        Ok(out)
    }

    fn robot_failed(&mut self, number: u8, time: f64) {
        if let Some(rest) = &mut self.rest {
            rest.robot_failed(number, time);
        }
    }

    fn robot_joined(&mut self, number: u8, kind: &RobotType, pose: Pose) -> hymas_team::Result<()> {
        match &mut self.rest {
            Some(rest) => rest.robot_joined(number, kind, pose),
            None => Ok(()),
        }
    }

    fn ends_changed(&mut self) {
        if let Some(rest) = &mut self.rest {
            rest.ends_changed();
        }
    }

    fn tally(&self) -> SideTally {
        self.rest
            .as_ref()
            .map_or_else(SideTally::default, |rest| rest.tally())
    }
}

/// What one control cycle gave.
#[derive(Debug, Clone, PartialEq)]
pub struct MatchStep {
    /// The observation after the cycle ([`MatchTask::observation_size`] values).
    pub observation: Vec<f32>,
    /// +1 for a blue goal in the cycle, -1 for a yellow one.
    pub reward: f64,
    /// The match is over.
    pub terminated: bool,
    /// Goals for blue and for yellow so far.
    pub score: (u32, u32),
}

/// A match, blue played by the agent.
pub struct MatchTask {
    config: Config,
    setup: MatchSetup,
    control: Control,
    game: Option<Match>,
    shared: Arc<Mutex<Shared>>,
    score: (u32, u32),
}

impl MatchTask {
    /// Matches of `minutes` in `league` against `opponent` (hymas or simple), the agent
    /// controlling what `control` says of blue.
    pub fn new(
        league: hymas_sim::League,
        opponent: TeamKind,
        minutes: f64,
        control: Control,
    ) -> Result<Self> {
        if opponent == TeamKind::External {
            return Err(GymError::Invalid(
                "the opponent is hymas or simple; the agent plays blue".into(),
            ));
        }
        if !(minutes.is_finite() && minutes > 0.0) {
            return Err(GymError::Invalid(format!(
                "minutes is {minutes}: a match lasts a positive time"
            )));
        }
        let config = Config::default();
        let team_size = config.sim.league_spec(league).team_size;
        let mut setup = MatchSetup::new(league, team_size, 1);
        setup.minutes = minutes;
        setup.blue = TeamKind::External;
        setup.yellow = opponent;
        Ok(Self {
            config,
            setup,
            control,
            game: None,
            shared: Arc::default(),
            score: (0, 0),
        })
    }

    /// Robots a side.
    pub fn team_size(&self) -> usize {
        self.setup.team_size
    }

    /// Robots the agent drives: the team, or robot 0.
    pub fn controlled(&self) -> usize {
        match self.control {
            Control::Team => self.team_size(),
            Control::Robot => 1,
        }
    }

    /// Values in an observation: the ball (x, y, vx, vy, seen), each blue robot (x, y,
    /// sin θ, cos θ, vx, vy, on), each opponent (x, y, sin θ, cos θ), then the score for
    /// and against and the share of the match left.
    pub fn observation_size(&self) -> usize {
        5 + 7 * self.team_size() + 4 * self.team_size() + 3
    }

    /// Starts a match from `seed` (its camera noise and its opponents' choices).
    pub fn reset(&mut self, seed: u64) -> Result<Vec<f32>> {
        self.setup.seed = seed;
        *self.shared.lock().expect("one match a task") = Shared::default();
        let shared = self.shared.clone();
        let control = self.control;
        let make: ExternalSide<'_> = Box::new(move |context: &SideContext<'_>| {
            shared.lock().expect("one match a task").view = Some(context.view.clone());
            let rest = match control {
                Control::Team => None,
                Control::Robot => Some(Box::new(HymasSide::new(context)?) as Box<dyn MatchSide>),
            };
            Ok(Box::new(AgentSide {
                shared: shared.clone(),
                rest,
            }) as Box<dyn MatchSide>)
        });
        let shot: Arc<dyn ShotDecision> = Arc::new(GeometricShot);
        let external = (Team::Blue, make);
        let game = Match::with_external(
            &self.config.sim,
            &self.config.team,
            &self.setup,
            shot,
            external,
        )?;
        self.game = Some(game);
        self.score = (0, 0);
        Ok(self.observe())
    }

    /// Plays one control cycle with blue robot `k`'s wheels at `actions[k]` (fractions of
    /// its top speed, left then right), for each robot the agent controls.
    pub fn step(&mut self, actions: &[[f64; 2]]) -> Result<MatchStep> {
        let n = self.controlled();
        if actions.len() != n {
            return Err(GymError::Invalid(format!(
                "{} actions for the {n} robots the agent drives",
                actions.len()
            )));
        }
        if let Some((k, i)) = (0..n)
            .flat_map(|k| [(k, 0), (k, 1)])
            .find(|&(k, i)| !actions[k][i].is_finite())
        {
            return Err(GymError::Invalid(format!(
                "robot {k}'s action {i} is {}: actions must be finite numbers",
                actions[k][i]
            )));
        }
        let game = self
            .game
            .as_mut()
            .ok_or(GymError::EpisodeOver("not started"))?;
        if game.is_over() {
            return Err(GymError::EpisodeOver("the match is over"));
        }
        let top = self
            .config
            .sim
            .robot_types
            .values()
            .next()
            .map_or(1.2, |r| r.max_wheel_speed);
        let commands = (0..n)
            .map(|k| {
                let [l, r] = actions[k].map(|a| a.clamp(-1.0, 1.0) * top);
                (PlayerId::new(Team::Blue, k as u8), WheelCommand::new(l, r))
            })
            .collect();
        self.shared.lock().expect("one match a task").commands = commands;
        game.step(false)?;
        let terminated = game.is_over();
        let observation = self.observe();
        let score = self.view().map_or((0, 0), |v| v.score);
        let reward = f64::from(score.0)
            - f64::from(self.score.0)
            - (f64::from(score.1) - f64::from(self.score.1));
        self.score = score;
        Ok(MatchStep {
            observation,
            reward,
            terminated,
            score,
        })
    }

    /// The match's world now, from above (the true state, not blue's view of it); `None`
    /// before the first reset.
    pub fn render(&self) -> Option<Frame> {
        let world = self.game.as_ref()?.world();
        // The match's own simulator parameters: the team's robot types added.
        let sim = match_sim_config(&self.config.sim, &self.config.team, &self.setup);
        Some(render(&world.state(), world.field(), &sim))
    }

    /// Blue's view of the match now.
    fn view(&self) -> Option<GameView> {
        let shared = self.shared.lock().expect("one match a task");
        let view = shared.view.as_ref()?;
        Some(view.read().expect("the match writes views whole").clone())
    }

    fn observe(&self) -> Vec<f32> {
        let mut out = Vec::with_capacity(self.observation_size());
        let Some(view) = self.view() else {
            return vec![0.0; self.observation_size()];
        };
        let (hl, hw) = (view.field.length / 2.0, view.field.width / 2.0);
        match &view.ball {
            Some(ball) => out.extend([
                ball.position[0] / hl,
                ball.position[1] / hw,
                ball.velocity[0] / 2.0,
                ball.velocity[1] / 2.0,
                1.0,
            ]),
            None => out.extend([0.0; 5]),
        }
        for k in 0..self.team_size() as u8 {
            match view.mates.iter().find(|m| m.number == k) {
                Some(m) => {
                    let (p, v) = (m.estimate.pose, m.estimate.velocity);
                    let on = if m.powered { 1.0 } else { 0.0 };
                    out.extend([
                        p.x / hl,
                        p.y / hw,
                        p.theta.sin(),
                        p.theta.cos(),
                        v[0] / 1.2,
                        v[1] / 1.2,
                        on,
                    ]);
                }
                None => out.extend([0.0; 7]),
            }
        }
        for k in 0..self.team_size() {
            match view.opponents.get(k) {
                Some(p) => out.extend([p.x / hl, p.y / hw, p.theta.sin(), p.theta.cos()]),
                None => out.extend([0.0; 4]),
            }
        }
        let total = self.setup.minutes * 60.0;
        out.extend([
            f64::from(view.score.0),
            f64::from(view.score.1),
            view.time_left / total,
        ]);
        out.into_iter().map(|v| v as f32).collect()
    }
}
