//! A side played outside the match loop: fed camera frames one at a time (from another
//! simulator, over the league's protocol) and answering with wheel commands. It keeps its
//! own world model and game view, as the match loop does for the sides it runs, and a
//! local world for the field, the robot types and the kick-off places only.

use std::collections::BTreeMap;
use std::sync::{Arc, RwLock};

use hymas_sim::{PlayerId, Pose, Side, Team, VisionFrame, WheelCommand, World, kickoff_pose};

use crate::drive::DriveLimits;
use crate::error::Result;
use crate::r#match::game::{match_lineup, match_sim_config};
use crate::r#match::hymas_side::HymasSide;
use crate::r#match::setup::{MatchSetup, TeamConfig, TeamKind};
use crate::r#match::side::{MatchSide, SideContext, SideInput};
use crate::r#match::simple_side::SimpleSide;
use crate::shot::ShotDecision;
use crate::view::{GameView, Mate, SharedView};
use crate::world_model::WorldModel;

/// One team, played from frames.
pub struct RemoteTeam {
    world: World,
    model: WorldModel,
    view: SharedView,
    side: Box<dyn MatchSide>,
    colour: Team,
    limits: BTreeMap<u8, DriveLimits>,
    tracks: BTreeMap<u8, f64>,
    duration: f64,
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
        team: &TeamConfig,
        setup: &MatchSetup,
        colour: Team,
        defends: Side,
        shot: Arc<dyn ShotDecision>,
    ) -> Result<Self> {
        setup.validate()?;
        team.validate()?;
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
        let view: SharedView = Arc::new(RwLock::new(view));
        let context = SideContext {
            world: &world,
            team,
            setup,
            colour,
            dt: sim.control_dt(),
            view: view.clone(),
            shot,
        };
        let kind = match colour {
            Team::Blue => setup.blue,
            Team::Yellow => setup.yellow,
        };
        let side: Box<dyn MatchSide> = match kind {
            TeamKind::Hymas => Box::new(HymasSide::new(&context)?),
            TeamKind::Simple => Box::new(SimpleSide::new(&context)),
        };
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
            view,
            side,
            colour,
            limits,
            tracks,
            duration: setup.minutes * 60.0,
        })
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
        self.model.update(time, Some(frame));
        self.refresh_view(time, score, frame);
        let input = SideInput {
            time,
            model: &self.model,
            want_frame: false,
        };
        let output = self.side.play(&input)?;
        let mut commands = Vec::with_capacity(output.commands.len());
        for (id, wheels) in output.commands {
            if id.team != self.colour {
                continue;
            }
            if let Some(&track) = self.tracks.get(&id.number) {
                self.model.command(id, wheels, track);
            }
            commands.push((id.number, wheels));
        }
        Ok(commands)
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
