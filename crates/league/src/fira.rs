//! FIRASim's messages: the vision frame the simulator sends, and the commands and
//! replacements a team (or a referee) sends it.
//!
//! Two protobuf packages, as in FIRASim's `msg/` folder:
//!
//! - `fira_message` (`common.proto`): [`Ball`], [`Robot`], [`Field`], [`Frame`];
//! - `fira_message.sim_to_ref` (`command.proto`, `replacement.proto`, `packet.proto`):
//!   [`Command`], [`Commands`], [`RobotReplacement`], [`BallReplacement`], [`Replacement`],
//!   [`Packet`], [`Environment`].
//!
//! Lengths are metres, measured from the centre of the field; velocities metres per second.
//! Angles differ by message: a vision [`Robot`]'s `orientation` is radians, but the
//! `orientation` of a [`RobotReplacement`]'s `position` is degrees (FIRASim turns it with
//! `setDir`, which takes degrees). Wheel speeds are radians per second.

/// The ball as the simulator sees it (`fira_message.Ball`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct Ball {
    /// Position along the field's length, m.
    #[prost(double, tag = "1")]
    pub x: f64,
    /// Position across the field, m.
    #[prost(double, tag = "2")]
    pub y: f64,
    /// Height, m.
    #[prost(double, tag = "3")]
    pub z: f64,
    /// Velocity along x, m/s.
    #[prost(double, tag = "4")]
    pub vx: f64,
    /// Velocity along y, m/s.
    #[prost(double, tag = "5")]
    pub vy: f64,
    /// Velocity along z, m/s.
    #[prost(double, tag = "6")]
    pub vz: f64,
}

/// One robot as the simulator sees it (`fira_message.Robot`); also the pose of a
/// [`RobotReplacement`], where `orientation` is degrees.
#[derive(Clone, PartialEq, prost::Message)]
pub struct Robot {
    /// The robot's number within its team.
    #[prost(uint32, tag = "1")]
    pub robot_id: u32,
    /// Position along the field's length, m.
    #[prost(double, tag = "2")]
    pub x: f64,
    /// Position across the field, m.
    #[prost(double, tag = "3")]
    pub y: f64,
    /// Heading: radians in a vision frame, degrees in a replacement.
    #[prost(double, tag = "4")]
    pub orientation: f64,
    /// Velocity along x, m/s.
    #[prost(double, tag = "5")]
    pub vx: f64,
    /// Velocity along y, m/s.
    #[prost(double, tag = "6")]
    pub vy: f64,
    /// Angular velocity, rad/s.
    #[prost(double, tag = "7")]
    pub vorientation: f64,
}

/// The field's geometry (`fira_message.Field`), m.
///
/// Fields 5 to 8 came with FIRASim's commit 618476f (June 2021); older copies of
/// `common.proto` (VSSReferee's, rSoccer 1.4's) stop at `goal_depth`, and their decoders
/// skip the rest as unknown fields.
#[derive(Clone, PartialEq, prost::Message)]
pub struct Field {
    /// Width of the field (along y), m.
    #[prost(double, tag = "1")]
    pub width: f64,
    /// Length of the field (along x), m.
    #[prost(double, tag = "2")]
    pub length: f64,
    /// Width of a goal's mouth, m.
    #[prost(double, tag = "3")]
    pub goal_width: f64,
    /// Depth of a goal, m.
    #[prost(double, tag = "4")]
    pub goal_depth: f64,
    /// Radius of the centre circle, m.
    #[prost(double, tag = "5")]
    pub center_radius: f64,
    /// Width of a penalty area, m.
    #[prost(double, tag = "6")]
    pub penalty_width: f64,
    /// Depth of a penalty area, m.
    #[prost(double, tag = "7")]
    pub penalty_depth: f64,
    /// Distance of the penalty mark from the goal line, m.
    #[prost(double, tag = "8")]
    pub penalty_point: f64,
}

/// Everything on the field at one instant (`fira_message.Frame`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct Frame {
    /// The ball, when sent.
    #[prost(message, optional, tag = "1")]
    pub ball: Option<Ball>,
    /// The yellow team's robots.
    #[prost(message, repeated, tag = "2")]
    pub robots_yellow: Vec<Robot>,
    /// The blue team's robots.
    #[prost(message, repeated, tag = "3")]
    pub robots_blue: Vec<Robot>,
}

/// What the simulator sends after each step (`fira_message.sim_to_ref.Environment`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct Environment {
    /// Simulated time since the start, ms.
    #[prost(uint32, tag = "1")]
    pub step: u32,
    /// The frame, when sent.
    #[prost(message, optional, tag = "2")]
    pub frame: Option<Frame>,
    /// The field's geometry, when sent.
    #[prost(message, optional, tag = "3")]
    pub field: Option<Field>,
    /// Goals scored by blue.
    #[prost(uint32, tag = "4")]
    pub goals_blue: u32,
    /// Goals scored by yellow.
    #[prost(uint32, tag = "5")]
    pub goals_yellow: u32,
}

/// Wheel speeds for one robot (`fira_message.sim_to_ref.Command`). Tags 3 to 5 are unused
/// upstream.
#[derive(Clone, PartialEq, prost::Message)]
pub struct Command {
    /// The robot's number within its team.
    #[prost(uint32, tag = "1")]
    pub id: u32,
    /// The robot's team: yellow when true, blue when false.
    #[prost(bool, tag = "2")]
    pub yellowteam: bool,
    /// Left wheel's angular speed, rad/s.
    #[prost(double, tag = "6")]
    pub wheel_left: f64,
    /// Right wheel's angular speed, rad/s.
    #[prost(double, tag = "7")]
    pub wheel_right: f64,
}

/// The wheel speeds of any number of robots (`fira_message.sim_to_ref.Commands`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct Commands {
    /// One entry per robot commanded.
    #[prost(message, repeated, tag = "1")]
    pub robot_commands: Vec<Command>,
}

/// Moves one robot, and turns it on or off
/// (`fira_message.sim_to_ref.RobotReplacement`). Tags 2 to 4 are unused upstream.
#[derive(Clone, PartialEq, prost::Message)]
pub struct RobotReplacement {
    /// Which robot (`robot_id`) and where: `x`, `y` in m, `orientation` in degrees. FIRASim
    /// ignores the velocities.
    #[prost(message, optional, tag = "1")]
    pub position: Option<Robot>,
    /// The robot's team: yellow when true, blue when false.
    #[prost(bool, tag = "5")]
    pub yellowteam: bool,
    /// Whether the robot is on after the move (an off robot ignores commands).
    #[prost(bool, tag = "6")]
    pub turnon: bool,
}

/// Moves the ball (`fira_message.sim_to_ref.BallReplacement`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct BallReplacement {
    /// New position along x, m.
    #[prost(double, tag = "1")]
    pub x: f64,
    /// New position along y, m.
    #[prost(double, tag = "2")]
    pub y: f64,
    /// New velocity along x, m/s.
    #[prost(double, tag = "3")]
    pub vx: f64,
    /// New velocity along y, m/s.
    #[prost(double, tag = "4")]
    pub vy: f64,
}

/// Places the ball and robots (`fira_message.sim_to_ref.Replacement`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct Replacement {
    /// The ball's new state, when it moves.
    #[prost(message, optional, tag = "1")]
    pub ball: Option<BallReplacement>,
    /// The robots that move.
    #[prost(message, repeated, tag = "2")]
    pub robots: Vec<RobotReplacement>,
}

/// What a team or referee sends the simulator (`fira_message.sim_to_ref.Packet`).
///
/// Upstream `packet.proto` also declares a gRPC service `Simulate(Packet) returns
/// (Environment)`; the league uses UDP, and this crate has no service.
#[derive(Clone, PartialEq, prost::Message)]
pub struct Packet {
    /// Wheel speeds, when sent.
    #[prost(message, optional, tag = "1")]
    pub cmd: Option<Commands>,
    /// Placements, when sent.
    #[prost(message, optional, tag = "2")]
    pub replace: Option<Replacement>,
}
