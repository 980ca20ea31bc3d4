//! A side played outside the match loop: fed camera frames one at a time (from another
//! simulator, over the league's protocol) and answering with wheel commands. Its
//! [`FrameFeed`] keeps its own world model and game view, as the match loop does for the
//! sides it runs; the agents in processes of their own keep one each.

use std::collections::BTreeMap;
use std::sync::{Arc, RwLock};

use hymas_sim::{PlayerId, Pose, Side, Team, VisionFrame, WheelCommand, World, kickoff_pose};

use crate::action::DriveLimits;
use crate::error::Result;
use crate::learning::ShotLog;
use crate::matches::hymas_side::HymasSide;
use crate::matches::setup::{MatchSetup, TeamKind, ValidTeamConfig};
use crate::matches::setup::{match_lineup, match_sim_config};
use crate::matches::side::{MatchSide, SideContext, SideInput};
use crate::matches::simple_side::SimpleSide;
use crate::perception::{GameView, Mate, SharedView, WorldModel};
use crate::shooting::ShotDecision;

/// One team's picture of the game, made from camera frames: a world model filtered from
/// them (and the wheel speeds the team commanded), and the game view its agents read. A
/// local world holds the field, the robot types and the kick-off places only.
pub struct FrameFeed {
    world: World,
    model: WorldModel,
    view: SharedView,
    colour: Team,
    limits: BTreeMap<u8, DriveLimits>,
    tracks: BTreeMap<u8, f64>,
    duration: f64,
    dt: f64,
}

impl FrameFeed {
    /// The feed of `colour` in `setup`, defending `defends`.
    ///
    /// # Errors
    ///
    /// A setup or team configuration the match would refuse.
    pub fn new(
        sim: &hymas_sim::SimConfig,
        team: &ValidTeamConfig,
        setup: &MatchSetup,
        colour: Team,
        defends: Side,
    ) -> Result<Self> {
        setup.check()?;
        let sim = match_sim_config(sim, team, setup);
        let lineup = match_lineup(team, setup);
        let mut world = World::new(&sim, setup.league, &lineup, setup.seed)?;
        world.set_blue_defends(match colour {
            Team::Blue => defends,
            Team::Yellow => defends.opposite(),
        });
        let mut filter = team.filter;
        filter.rolling_deceleration = sim.ball.rolling_deceleration;
        let view = GameView::new(world.field().clone(), sim.ball.radius, colour, defends);
        let mut limits = BTreeMap::new();
        let mut tracks = BTreeMap::new();
        for k in 0..setup.team_size {
            let spec = world.robot_type(PlayerId::new(colour, k as u8))?;
            limits.insert(k as u8, DriveLimits::of(spec));
            tracks.insert(k as u8, spec.track_width);
        }
        Ok(Self {
            world,
            model: WorldModel::new(filter),
            view: Arc::new(RwLock::new(view)),
            colour,
            limits,
            tracks,
            duration: setup.minutes * 60.0,
            dt: sim.control_dt(),
        })
    }

    /// The local world: field, robot types, kick-off places (its robots do not move).
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The game view the team's agents read.
    pub fn view(&self) -> &SharedView {
        &self.view
    }

    /// The world model.
    pub fn model(&self) -> &WorldModel {
        &self.model
    }

    /// The team's colour.
    pub fn colour(&self) -> Team {
        self.colour
    }

    /// The control period (s).
    pub fn control_dt(&self) -> f64 {
        self.dt
    }

    /// The team's robots and their types, by number.
    ///
    /// # Errors
    ///
    /// Never for the numbers of the setup (the world has them all).
    pub fn robot_types(&self) -> Result<Vec<(u8, hymas_sim::RobotType)>> {
        self.limits
            .keys()
            .map(|&k| {
                Ok((
                    k,
                    self.world
                        .robot_type(PlayerId::new(self.colour, k))?
                        .clone(),
                ))
            })
            .collect()
    }

    /// The goal this team defends.
    pub fn defends(&self) -> Side {
        self.world.defended_side(self.colour)
    }

    /// Where each of this team's robots stands at a kick-off.
    pub fn kickoff_poses(&self) -> Vec<(u8, Pose)> {
        let n = self.limits.len();
        (0..n)
            .map(|k| {
                let pose = kickoff_pose(self.world.field(), self.defends(), k, n);
                (k as u8, pose)
            })
            .collect()
    }

    /// Takes the frame seen at `time` (s) with the score `(ours, theirs)`.
    pub fn update(&mut self, time: f64, frame: &VisionFrame, score: (u32, u32)) {
        self.model.update(time, Some(frame));
        self.refresh_view(time, score, frame);
    }

    /// Robot `number` of the team was commanded `wheels` (the model predicts with them).
    pub fn commanded(&mut self, number: u8, wheels: WheelCommand) {
        if let Some(&track) = self.tracks.get(&number) {
            self.model
                .command(PlayerId::new(self.colour, number), wheels, track);
        }
    }

    /// The side's view of the model: the robots in the frame are on and charged (a remote
    /// simulator does not say more).
    fn refresh_view(&self, time: f64, score: (u32, u32), frame: &VisionFrame) {
        let mut view = self
            .view
            .write()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        view.time = time;
        view.time_left = (self.duration - time).max(0.0);
        view.defends = self.defends();
        view.ball = self.model.ball();
        view.score = score;
        view.mates.clear();
        view.opponents.clear();
        for (id, estimate) in self.model.robots() {
            if id.team != self.colour {
                view.opponents.push(estimate.pose);
                continue;
            }
            let Some(&limits) = self.limits.get(&id.number) else {
                continue;
            };
            view.mates.push(Mate {
                number: id.number,
                estimate,
                limits,
                battery: 1.0,
                powered: frame.robots.iter().any(|r| r.id == id),
            });
        }
    }
}

/// One team, played from frames.
pub struct RemoteTeam {
    feed: FrameFeed,
    side: Box<dyn MatchSide>,
}

impl RemoteTeam {
    /// `colour`'s side of `setup` (its kind from `setup.blue` or `setup.yellow`), defending
    /// `defends`.
    ///
    /// # Errors
    ///
    /// A setup or team configuration the match would refuse.
    pub fn new(
        sim: &hymas_sim::SimConfig,
        team: &ValidTeamConfig,
        setup: &MatchSetup,
        colour: Team,
        defends: Side,
        shot: Arc<dyn ShotDecision>,
    ) -> Result<Self> {
        let feed = FrameFeed::new(sim, team, setup, colour, defends)?;
        let context = SideContext {
            world: &feed.world,
            team,
            setup,
            colour,
            dt: feed.dt,
            view: feed.view.clone(),
            shot,
            shot_log: ShotLog::default(),
            learning: None,
        };
        let kind = match colour {
            Team::Blue => setup.blue,
            Team::Yellow => setup.yellow,
        };
        let side: Box<dyn MatchSide> = match kind {
            TeamKind::Hymas => Box::new(HymasSide::new(&context)?),
            TeamKind::Simple => Box::new(SimpleSide::new(&context)),
            TeamKind::External => return Err(crate::matches::external_refused(colour)),
        };
        Ok(Self { feed, side })
    }

    /// The goal this team defends.
    pub fn defends(&self) -> Side {
        self.feed.defends()
    }

    /// Where each of this team's robots stands at a kick-off.
    pub fn kickoff_poses(&self) -> Vec<(u8, Pose)> {
        self.feed.kickoff_poses()
    }

    /// Takes the frame seen at `time` (s) with the score `(ours, theirs)`, and returns the
    /// wheel commands (rim speeds, m/s) for this team's robots.
    ///
    /// # Errors
    ///
    /// What the side's agents report.
    pub fn cycle(
        &mut self,
        time: f64,
        frame: &VisionFrame,
        score: (u32, u32),
    ) -> Result<Vec<(u8, WheelCommand)>> {
        self.feed.update(time, frame, score);
        let input = SideInput {
            time,
            model: &self.feed.model,
            want_frame: false,
        };
        let output = self.side.play(&input)?;
        let mut commands = Vec::with_capacity(output.commands.len());
        for (id, wheels) in output.commands {
            if id.team != self.feed.colour {
                continue;
            }
            self.feed.commanded(id.number, wheels);
            commands.push((id.number, wheels));
        }
        Ok(commands)
    }
}
