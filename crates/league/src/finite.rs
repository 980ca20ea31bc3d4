//! Finding the first double that is NaN or infinite, by its field path.

use crate::{fira, referee};

/// A message whose doubles can be checked.
pub(crate) trait Finite {
    /// The path of the first NaN or infinite double (`frame.robots_blue[2].x`), or `None`
    /// when every double is finite.
    fn non_finite(&self) -> Option<String>;
}

/// The first of `fields` that is not finite.
fn doubles(fields: &[(&str, f64)]) -> Option<String> {
    fields
        .iter()
        .find(|(_, v)| !v.is_finite())
        .map(|(name, _)| (*name).to_string())
}

/// A submessage's path under `name`.
fn optional<T: Finite>(name: &str, inner: Option<&T>) -> Option<String> {
    inner?.non_finite().map(|path| format!("{name}.{path}"))
}

/// The path of the first repeated element with a non-finite double, under `name[i]`.
fn repeated<T: Finite>(name: &str, items: &[T]) -> Option<String> {
    items
        .iter()
        .enumerate()
        .find_map(|(i, item)| item.non_finite().map(|path| format!("{name}[{i}].{path}")))
}

impl Finite for fira::Ball {
    fn non_finite(&self) -> Option<String> {
        let b = self;
        doubles(&[
            ("x", b.x),
            ("y", b.y),
            ("z", b.z),
            ("vx", b.vx),
            ("vy", b.vy),
            ("vz", b.vz),
        ])
    }
}

impl Finite for fira::Robot {
    fn non_finite(&self) -> Option<String> {
        let r = self;
        doubles(&[
            ("x", r.x),
            ("y", r.y),
            ("orientation", r.orientation),
            ("vx", r.vx),
            ("vy", r.vy),
            ("vorientation", r.vorientation),
        ])
    }
}

impl Finite for fira::Field {
    fn non_finite(&self) -> Option<String> {
        let f = self;
        doubles(&[
            ("width", f.width),
            ("length", f.length),
            ("goal_width", f.goal_width),
            ("goal_depth", f.goal_depth),
            ("center_radius", f.center_radius),
            ("penalty_width", f.penalty_width),
            ("penalty_depth", f.penalty_depth),
            ("penalty_point", f.penalty_point),
        ])
    }
}

impl Finite for fira::Frame {
    fn non_finite(&self) -> Option<String> {
        optional("ball", self.ball.as_ref())
            .or_else(|| repeated("robots_yellow", &self.robots_yellow))
            .or_else(|| repeated("robots_blue", &self.robots_blue))
    }
}

impl Finite for fira::Environment {
    fn non_finite(&self) -> Option<String> {
        optional("frame", self.frame.as_ref()).or_else(|| optional("field", self.field.as_ref()))
    }
}

impl Finite for fira::Command {
    fn non_finite(&self) -> Option<String> {
        doubles(&[
            ("wheel_left", self.wheel_left),
            ("wheel_right", self.wheel_right),
        ])
    }
}

impl Finite for fira::Commands {
    fn non_finite(&self) -> Option<String> {
        repeated("robot_commands", &self.robot_commands)
    }
}

impl Finite for fira::RobotReplacement {
    fn non_finite(&self) -> Option<String> {
        optional("position", self.position.as_ref())
    }
}

impl Finite for fira::BallReplacement {
    fn non_finite(&self) -> Option<String> {
        let b = self;
        doubles(&[("x", b.x), ("y", b.y), ("vx", b.vx), ("vy", b.vy)])
    }
}

impl Finite for fira::Replacement {
    fn non_finite(&self) -> Option<String> {
        optional("ball", self.ball.as_ref()).or_else(|| repeated("robots", &self.robots))
    }
}

impl Finite for fira::Packet {
    fn non_finite(&self) -> Option<String> {
        optional("cmd", self.cmd.as_ref()).or_else(|| optional("replace", self.replace.as_ref()))
    }
}

impl Finite for referee::Robot {
    fn non_finite(&self) -> Option<String> {
        let r = self;
        doubles(&[("x", r.x), ("y", r.y), ("orientation", r.orientation)])
    }
}

impl Finite for referee::Frame {
    fn non_finite(&self) -> Option<String> {
        repeated("robots", &self.robots)
    }
}

impl Finite for referee::VssRefCommand {
    fn non_finite(&self) -> Option<String> {
        doubles(&[("timestamp", self.timestamp)])
    }
}

impl Finite for referee::VssRefPlacement {
    fn non_finite(&self) -> Option<String> {
        optional("world", self.world.as_ref())
    }
}
