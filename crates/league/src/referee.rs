//! VSSReferee's messages: the commands the referee sends both teams, and the placement a
//! team answers with before a set piece.
//!
//! Three protobuf packages, as in VSSReferee's `include/proto/` folder:
//!
//! - `VSSRef` (`vssref_common.proto`): the enums [`Foul`], [`Color`], [`Quadrant`],
//!   [`Half`], and the referee's own [`Robot`] and [`Frame`] (not FIRASim's);
//! - `VSSRef.ref_to_team` (`vssref_command.proto`): [`VssRefCommand`] (`VSSRef_Command`);
//! - `VSSRef.team_to_ref` (`vssref_placement.proto`): [`VssRefPlacement`]
//!   (`VSSRef_Placement`).
//!
//! Enum fields are `i32` on the wire and in the structs, as proto3 keeps values it does
//! not know. The generated getters (`cmd.foul()`) turn an unknown value into the enum's
//! first variant, which for [`Foul`] is a free kick: code acting on a command should use
//! `Foul::try_from(cmd.foul)` and refuse what it does not know.

/// What the referee calls (`VSSRef.Foul`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, prost::Enumeration)]
#[repr(i32)]
pub enum Foul {
    /// A free kick.
    FreeKick = 0,
    /// A penalty kick.
    PenaltyKick = 1,
    /// A goal kick.
    GoalKick = 2,
    /// A free ball, in the quadrant of the command.
    FreeBall = 3,
    /// A kick-off.
    Kickoff = 4,
    /// Stop: robots stay still.
    Stop = 5,
    /// Play on.
    GameOn = 6,
    /// Halt: everything stops, including the clock.
    Halt = 7,
}

/// A team's colour (`VSSRef.Color`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, prost::Enumeration)]
#[repr(i32)]
pub enum Color {
    /// The blue team.
    Blue = 0,
    /// The yellow team.
    Yellow = 1,
    /// Neither team (a free ball, a stop).
    None = 2,
}

/// A quadrant of the field, for free balls (`VSSRef.Quadrant`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, prost::Enumeration)]
#[repr(i32)]
pub enum Quadrant {
    /// No quadrant.
    NoQuadrant = 0,
    /// The first quadrant.
    Quadrant1 = 1,
    /// The second quadrant.
    Quadrant2 = 2,
    /// The third quadrant.
    Quadrant3 = 3,
    /// The fourth quadrant.
    Quadrant4 = 4,
}

/// The part of the game under way (`VSSRef.Half`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, prost::Enumeration)]
#[repr(i32)]
pub enum Half {
    /// Not in a half.
    NoHalf = 0,
    /// The first half.
    FirstHalf = 1,
    /// The second half.
    SecondHalf = 2,
    /// The first half of overtime.
    OvertimeFirstHalf = 3,
    /// The second half of overtime.
    OvertimeSecondHalf = 4,
    /// The penalty shoot-out.
    PenaltyShootouts = 5,
}

/// A robot's pose in a placement (`VSSRef.Robot`).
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
    /// Heading, degrees (VSSReferee converts to radians on receipt).
    #[prost(double, tag = "4")]
    pub orientation: f64,
}

/// One team's robots (`VSSRef.Frame`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct Frame {
    /// The team the robots belong to (`teamColor` upstream).
    #[prost(enumeration = "Color", tag = "1")]
    pub team_color: i32,
    /// The robots.
    #[prost(message, repeated, tag = "2")]
    pub robots: Vec<Robot>,
}

/// A call of the referee, sent to both teams (`VSSRef.ref_to_team.VSSRef_Command`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct VssRefCommand {
    /// What is called, a [`Foul`].
    #[prost(enumeration = "Foul", tag = "1")]
    pub foul: i32,
    /// The team it favours, a [`Color`].
    #[prost(enumeration = "Color", tag = "2")]
    pub teamcolor: i32,
    /// Where, for a free ball, a [`Quadrant`] (`foulQuadrant` upstream).
    #[prost(enumeration = "Quadrant", tag = "3")]
    pub foul_quadrant: i32,
    /// Seconds into the current half (VSSReferee sends a float's value).
    #[prost(double, tag = "4")]
    pub timestamp: f64,
    /// The part of the game, a [`Half`] (`gameHalf` upstream).
    #[prost(enumeration = "Half", tag = "5")]
    pub game_half: i32,
}

/// A team's placement before a set piece (`VSSRef.team_to_ref.VSSRef_Placement`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct VssRefPlacement {
    /// The team and where its robots go, when sent.
    #[prost(message, optional, tag = "1")]
    pub world: Option<Frame>,
}
