//! The hymas simulator as FIRASim shows it: wheel commands in rad/s, replacements in
//! degrees, frames with ids from 0 and the field, goals from hymas's referee. No sockets
//! here: [`Arena`] takes decoded messages and gives the messages to send, so the server's
//! modes and the tests drive the same code.

use std::ops::Bound::{Excluded, Unbounded};

use hymas_sim::{
    Annotations, League, Lineup, PlayerId, Pose, REPLAY_FORMAT_VERSION, RefereeEvent, ReplayFrame,
    ReplayHeader, Side, SimConfig, SimError, StepOutput, Team, WheelCommand, World, wrap_angle,
};
use serde::Serialize;

use crate::check::in_range;
use crate::fira;
use crate::flow::{Flow, FlowTimings, Placements, TimingError};
use crate::referee::{Color, VssRefCommand, VssRefPlacement};

/// FIRASim's VSSS robot wheel radius (m): wheel speeds arrive in rad/s and are rim speeds
/// in m/s inside hymas.
pub const FIRASIM_WHEEL_RADIUS: f64 = 0.02;

/// Who runs the set pieces.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum RefereeMode {
    /// hymas's referee: kick-offs, free balls, placements, STOP and GAME_ON on the wire.
    Internal,
    /// Another program (VSSReferee) places the ball and robots through replacements; hymas
    /// only counts the goals.
    External,
    /// Nobody: the ball stays where it goes, as in FIRASim; goals are counted.
    Off,
}

hymas_sim::text_form!(RefereeMode, "referee", [
    Internal => "internal",
    External => "external",
    Off => "off",
]);

/// Whose replacements (`Packet.replace`) the arena takes.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Replacements {
    /// The referee's, as in the league: while hymas's own referee runs, a team's are
    /// refused and counted (teams place their robots with `VSSRef_Placement`); with an
    /// external referee or none, every replacement is taken.
    #[default]
    Referee,
    /// Anyone's, even while hymas's referee runs (tests and training scripts that reset
    /// scenes).
    Any,
}

hymas_sim::text_form!(Replacements, "replacements", [
    Referee => "referee",
    Any => "any",
]);

/// The fastest ball or robot a replacement may set moving (m/s): above any shot in the
/// league, and far below what would take the ball out of the physics.
pub const MAX_REPLACEMENT_SPEED: f64 = 10.0;

/// What an arena is built from.
#[derive(Debug, Clone)]
pub struct ArenaConfig {
    /// The simulator's parameters.
    pub sim: SimConfig,
    /// The field.
    pub league: League,
    /// Robots a side, 1 to 7 (a larger frame would not fit in a datagram).
    pub team_size: usize,
    /// The world's seed.
    pub seed: u64,
    /// Wheel radius (m) turning rad/s into rim speed.
    pub wheel_radius: f64,
    /// The match's length (s); the second half starts at half of it.
    pub duration: f64,
    /// Who runs the set pieces.
    pub referee: RefereeMode,
    /// The referee's windows.
    pub timings: FlowTimings,
    /// Whose replacements are taken.
    pub replacements: Replacements,
}

/// The most robots a side: a 7v7 frame is 954 bytes, an 8v8 frame over the 1024 allowed.
pub const MAX_TEAM_SIZE: usize = 7;

/// Datagrams dropped, by reason.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct Dropped {
    /// Cut short inside a field.
    pub truncated: u64,
    /// Longer than 1024 bytes.
    pub oversized: u64,
    /// Not a valid encoding.
    pub malformed: u64,
    /// Commands or placements for a robot that is not on the field (counted per robot).
    pub unknown_robot: u64,
    /// Holding a NaN or an infinite number.
    pub non_finite: u64,
    /// Placements the field does not take (outside it, or faster than
    /// [`MAX_REPLACEMENT_SPEED`]), counted per ball or robot.
    pub refused_placement: u64,
    /// A team's replacements while hymas's referee runs ([`Replacements::Referee`]), counted
    /// per packet.
    pub refused_replacement: u64,
}

impl Dropped {
    /// Counts a datagram refused by the wire layer.
    pub fn count(&mut self, error: &crate::WireError) {
        match error {
            crate::WireError::Truncated { .. } => self.truncated += 1,
            crate::WireError::Oversized { .. } => self.oversized += 1,
            crate::WireError::Malformed { .. } => self.malformed += 1,
            crate::WireError::NonFinite { .. } => self.non_finite += 1,
        }
    }

    /// All drops.
    pub fn total(&self) -> u64 {
        self.truncated
            + self.oversized
            + self.malformed
            + self.unknown_robot
            + self.non_finite
            + self.refused_placement
            + self.refused_replacement
    }
}

/// What a packet carried.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Applied {
    /// Commands for blue's robots.
    pub blue: bool,
    /// Commands for yellow's robots.
    pub yellow: bool,
    /// A replacement.
    pub replaced: bool,
}

/// An arena that cannot be set up.
#[derive(Debug, thiserror::Error)]
pub enum ArenaError {
    /// More robots a side than a frame FIRASim's clients read can hold.
    #[error(
        "--team-size {0}: 1 to {MAX_TEAM_SIZE} (a frame of more robots would not fit in the \
         1024-byte datagram FIRASim's clients read)"
    )]
    TeamSize(usize),
    /// A wheel radius that is not a positive length.
    #[error("wheel radius {0}: a positive number of metres")]
    WheelRadius(f64),
    /// A match length that is not a positive time.
    #[error("match length {0} s: a positive number")]
    Duration(f64),
    /// A phase of the referee's set pieces that is not a time of 0 s or more.
    #[error(transparent)]
    Timing(#[from] TimingError),
    /// The simulator refused its configuration.
    #[error(transparent)]
    Sim(#[from] SimError),
}

/// The simulator behind FIRASim's messages.
pub struct Arena {
    world: World,
    config: ArenaConfig,
    /// The last command of every robot, rim speeds (m/s), blue then yellow by number.
    commands: Vec<(PlayerId, WheelCommand)>,
    /// Robots switched off by a replacement: out of the frames, their commands ignored.
    off: Vec<PlayerId>,
    goals: [u32; 2],
    flow: Option<Flow>,
    /// Referee commands to send, oldest first.
    calls: Vec<VssRefCommand>,
    /// The last step's output, for a replay.
    last: Option<StepOutput>,
    /// What was dropped.
    pub dropped: Dropped,
}

/// The team a message's `yellowteam` names.
fn team_of(yellowteam: bool) -> Team {
    if yellowteam { Team::Yellow } else { Team::Blue }
}

fn index(team: Team) -> usize {
    match team {
        Team::Blue => 0,
        Team::Yellow => 1,
    }
}

impl Arena {
    /// A world of `team_size` a side, blue defending the left goal (as in FIRASim).
    ///
    /// # Errors
    ///
    /// A team size outside 1 to [`MAX_TEAM_SIZE`], a non-positive wheel radius or duration,
    /// a negative referee time, or a simulator configuration the world refuses.
    pub fn new(config: ArenaConfig) -> Result<Self, ArenaError> {
        if !(1..=MAX_TEAM_SIZE).contains(&config.team_size) {
            return Err(ArenaError::TeamSize(config.team_size));
        }
        if !in_range(config.wheel_radius, (Excluded(0.0), Unbounded)) {
            return Err(ArenaError::WheelRadius(config.wheel_radius));
        }
        if !in_range(config.duration, (Excluded(0.0), Unbounded)) {
            return Err(ArenaError::Duration(config.duration));
        }
        config.timings.check()?;
        let mut world = World::new(
            &config.sim,
            config.league,
            &Lineup::uniform(config.team_size),
            config.seed,
        )?;
        world.set_blue_defends(Side::Left);
        let commands = world
            .state()
            .robots
            .iter()
            .map(|r| (r.id, WheelCommand::STOP))
            .collect();
        let dt = world.config().control_dt();
        let field = world.field();
        let flow = (config.referee == RefereeMode::Internal).then(|| {
            Flow::new(
                config.timings,
                dt,
                config.duration,
                field.length,
                field.width,
            )
        });
        let mut arena = Self {
            world,
            config,
            commands,
            off: Vec::new(),
            goals: [0, 0],
            flow,
            calls: Vec::new(),
            last: None,
            dropped: Dropped::default(),
        };
        arena.advance_flow(&[]);
        Ok(arena)
    }

    /// The first line of a replay of this arena's run.
    pub fn replay_header(&self, program: &str) -> ReplayHeader {
        let n = self.config.team_size;
        ReplayHeader {
            format_version: REPLAY_FORMAT_VERSION,
            program: program.to_owned(),
            title: format!("sim serve, {n} a side, seed {}", self.config.seed),
            league: self.config.league,
            field: self.world.field().clone(),
            lineup: Lineup::uniform(n),
            blue_defends: Side::Left,
            control_hz: 1.0 / self.world.config().control_dt(),
            seed: self.config.seed,
        }
    }

    /// The last step as a replay frame, the referee's calls as notes.
    pub fn replay_frame(&self) -> Option<ReplayFrame> {
        let output = self.last.as_ref()?;
        Some(ReplayFrame {
            state: output.state.clone(),
            vision: output.vision.clone(),
            events: output.events.clone(),
            annotations: Annotations::default(),
        })
    }

    /// The world.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// Goals (blue, yellow).
    pub fn goals(&self) -> [u32; 2] {
        self.goals
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.world.state().step
    }

    /// Whether the match's time is up.
    pub fn is_over(&self) -> bool {
        self.world.time() >= self.config.duration - 1e-9
    }

    /// What hymas's referee has called (nothing without it).
    pub fn referee_calls(&self) -> crate::flow::Calls {
        self.flow.as_ref().map(Flow::calls).unwrap_or_default()
    }

    /// Referee commands issued since the last call, oldest first.
    pub fn take_calls(&mut self) -> Vec<VssRefCommand> {
        std::mem::take(&mut self.calls)
    }

    /// Applies a packet: commands replace those of the robots named (rad/s to m/s), a
    /// replacement moves the ball and robots at once. Unknown robots and placements off the
    /// field are counted and skipped; the rest of the packet still applies.
    pub fn apply(&mut self, packet: &fira::Packet) -> Applied {
        let mut applied = Applied::default();
        if let Some(commands) = &packet.cmd {
            for c in &commands.robot_commands {
                let team = team_of(c.yellowteam);
                let Some(slot) = self.slot(team, c.id) else {
                    self.dropped.unknown_robot += 1;
                    continue;
                };
                let r = self.config.wheel_radius;
                self.commands[slot].1 = WheelCommand::new(c.wheel_left * r, c.wheel_right * r);
                match team {
                    Team::Blue => applied.blue = true,
                    Team::Yellow => applied.yellow = true,
                }
            }
        }
        if let Some(replace) = &packet.replace {
            self.replace(replace);
            applied.replaced = true;
        }
        applied
    }

    /// Stops every robot of `team` (a team that went silent).
    pub fn stand(&mut self, team: Team) {
        for (id, wheels) in &mut self.commands {
            if id.team == team {
                *wheels = WheelCommand::STOP;
            }
        }
    }

    /// The index in `commands` of robot `id` of `team`.
    fn slot(&self, team: Team, id: u32) -> Option<usize> {
        let number = u8::try_from(id).ok()?;
        let player = PlayerId::new(team, number);
        self.commands.iter().position(|(p, _)| *p == player)
    }

    fn replace(&mut self, replace: &fira::Replacement) {
        if self.flow.is_some() && self.config.replacements == Replacements::Referee {
            self.dropped.refused_replacement += 1;
            return;
        }
        if let Some(ball) = &replace.ball
            && (ball.vx.hypot(ball.vy) > MAX_REPLACEMENT_SPEED
                || self
                    .world
                    .place_ball([ball.x, ball.y], [ball.vx, ball.vy])
                    .is_err())
        {
            self.dropped.refused_placement += 1;
        }
        for robot in &replace.robots {
            let Some(position) = &robot.position else {
                continue;
            };
            let team = team_of(robot.yellowteam);
            let Some(slot) = self.slot(team, position.robot_id) else {
                self.dropped.unknown_robot += 1;
                continue;
            };
            let id = self.commands[slot].0;
            if position.vx.hypot(position.vy) > MAX_REPLACEMENT_SPEED {
                self.dropped.refused_placement += 1;
                continue;
            }
            let pose = Pose::new(
                position.x,
                position.y,
                wrap_angle(position.orientation.to_radians()),
            );
            if self.world.place_robot(id, pose).is_err() {
                self.dropped.refused_placement += 1;
                continue;
            }
            self.commands[slot].1 = WheelCommand::STOP;
            self.off.retain(|p| *p != id);
            if !robot.turnon {
                self.off.push(id);
            }
        }
        self.world.reset_referee();
    }

    /// Takes a team's placement for the set piece under way (ignored at other times).
    pub fn take_placement(&mut self, placement: &VssRefPlacement) {
        let Some(frame) = &placement.world else {
            return;
        };
        let team = match Color::try_from(frame.team_color) {
            Ok(Color::Blue) => Team::Blue,
            Ok(Color::Yellow) => Team::Yellow,
            _ => {
                self.dropped.malformed += 1;
                return;
            }
        };
        let mut poses = Vec::new();
        for robot in &frame.robots {
            match self.slot(team, robot.robot_id) {
                Some(slot) => poses.push((
                    self.commands[slot].0,
                    Pose::new(robot.x, robot.y, wrap_angle(robot.orientation.to_radians())),
                )),
                None => self.dropped.unknown_robot += 1,
            }
        }
        if let Some(flow) = &mut self.flow {
            flow.take_placement(team, poses);
        }
    }

    /// One simulator step with the commands in force (none while the referee has play
    /// stopped); returns the frame to send.
    ///
    /// # Errors
    ///
    /// Only if the simulator fails (it refuses nothing the arena passes it).
    pub fn step(&mut self) -> Result<fira::Environment, SimError> {
        let playing = self.flow.as_ref().is_none_or(Flow::playing);
        let commands: Vec<(PlayerId, WheelCommand)> = self
            .commands
            .iter()
            .map(|&(id, wheels)| {
                let stands = !playing || self.off.contains(&id);
                (id, if stands { WheelCommand::STOP } else { wheels })
            })
            .collect();
        let output = self.world.step(&commands)?;
        // A goal counts once per entry of the ball into the goal, set piece or not.
        for event in &output.events {
            if let RefereeEvent::Goal { scored_by, .. } = event {
                self.goals[index(*scored_by)] += 1;
            }
        }
        self.advance_flow(&output.events);
        self.last = Some(output);
        Ok(self.environment())
    }

    /// Moves the referee's flow on by one step and carries out what it decides.
    fn advance_flow(&mut self, events: &[RefereeEvent]) {
        let Some(flow) = &mut self.flow else {
            return;
        };
        let state = self.world.state();
        let decision = flow.advance(state.step, &state.ball, events);
        self.calls.extend(decision.calls);
        if let Some(placements) = decision.place {
            self.place(&placements);
        }
    }

    /// Places the ball and every robot for a set piece.
    fn place(&mut self, placements: &Placements) {
        if self.world.place_ball(placements.ball, [0.0, 0.0]).is_err() {
            self.dropped.refused_placement += 1;
        }
        let field = self.world.field().clone();
        let n = self.config.team_size;
        for slot in 0..self.commands.len() {
            let id = self.commands[slot].0;
            let side = self.world.defended_side(id.team);
            let default = hymas_sim::kickoff_pose(&field, side, usize::from(id.number), n);
            let pose = placements.pose(id).unwrap_or(default);
            if self.world.place_robot(id, pose).is_err() {
                self.dropped.refused_placement += 1;
                let _ = self.world.place_robot(id, default);
            }
            self.commands[slot].1 = WheelCommand::STOP;
        }
        self.world.reset_referee();
    }

    /// The frame of the current state, as FIRASim sends it.
    pub fn environment(&self) -> fira::Environment {
        let state = self.world.state();
        let mut frame = fira::Frame {
            ball: Some(fira::Ball {
                x: state.ball.position[0],
                y: state.ball.position[1],
                // Its centre's height above the floor, as FIRASim writes it: never 0, so a
                // ball at rest on the centre spot is not an empty message.
                z: self.world.config().ball.radius,
                vx: state.ball.velocity[0],
                vy: state.ball.velocity[1],
                vz: 0.0,
            }),
            ..fira::Frame::default()
        };
        for r in state.robots.iter().filter(|r| !self.off.contains(&r.id)) {
            let robot = fira::Robot {
                robot_id: u32::from(r.id.number),
                x: r.pose.x,
                y: r.pose.y,
                orientation: wrap_angle(r.pose.theta),
                vx: r.velocity[0],
                vy: r.velocity[1],
                vorientation: r.angular_velocity,
            };
            match r.id.team {
                Team::Blue => frame.robots_blue.push(robot),
                Team::Yellow => frame.robots_yellow.push(robot),
            }
        }
        let f = self.world.field();
        fira::Environment {
            step: (state.time * 1000.0).round() as u32,
            frame: Some(frame),
            field: Some(fira::Field {
                width: f.width,
                length: f.length,
                goal_width: f.goal_width,
                goal_depth: f.goal_depth,
                center_radius: f.center_circle_radius,
                penalty_width: f.penalty_area.width,
                penalty_depth: f.penalty_area.depth,
                penalty_point: f.length / 2.0 - f.penalty_area.depth,
            }),
            goals_blue: self.goals[0],
            goals_yellow: self.goals[1],
        }
    }
}
