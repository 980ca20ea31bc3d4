//! The world the robots live in, as the runtimes see it: something to sense, to drive and to
//! step. A simulator, a toy world or real hardware implements it.

use crate::id::RobotId;
use crate::percept::Percept;
use crate::wheels::WheelSpeeds;

/// What a runtime needs of the world. In lockstep, every cycle the runtime senses every
/// robot, runs the agents, applies the wheel commands and steps the world by one period.
pub trait World: Send {
    /// Writes what `robot` senses now into `percept`; false if there is no such robot.
    fn sense(&mut self, robot: RobotId, percept: &mut Percept) -> bool;

    /// Sets `robot`'s wheel speeds until the next command.
    fn actuate(&mut self, robot: RobotId, wheels: WheelSpeeds);

    /// Advances the world by `dt` seconds.
    fn step(&mut self, dt: f64);
}
