//! A robot's drive: wheel commands, the motor model, the battery and injected faults.
//!
//! The motor model turns a commanded rim speed into the speed the wheel actually turns at,
//! within the robot type's top speed and acceleration, scaled by the battery's charge and
//! the wheel's health. What that speed does to the body (traction, slip, pushing) is the
//! world's business.

use serde::{Deserialize, Serialize};

use crate::config::{BatteryConfig, RobotType};

/// Left and right wheel rim speeds (m/s), positive forward.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct WheelCommand {
    /// Left wheel (m/s).
    pub left: f64,
    /// Right wheel (m/s).
    pub right: f64,
}

impl WheelCommand {
    /// Both wheels stopped.
    pub const STOP: WheelCommand = WheelCommand {
        left: 0.0,
        right: 0.0,
    };

    /// A command from its two speeds.
    pub fn new(left: f64, right: f64) -> Self {
        Self { left, right }
    }
}

/// One of the two wheels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Wheel {
    /// The left wheel.
    Left,
    /// The right wheel.
    Right,
}

/// The health of one wheel.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WheelHealth {
    /// Works as its type says.
    #[default]
    Ok,
    /// Reaches only this fraction (0 to 1) of its top speed and acceleration.
    Weak(f64),
    /// Does not turn at all: the wheel is locked and drags.
    Stuck,
}

impl WheelHealth {
    fn factor(self) -> f64 {
        match self {
            WheelHealth::Ok => 1.0,
            WheelHealth::Weak(factor) => factor,
            WheelHealth::Stuck => 0.0,
        }
    }
}

/// A fault to inject into a robot.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Fault {
    /// The robot is switched off: its wheels stop and hold, it ignores commands and stays
    /// on the field as an obstacle.
    SwitchedOff,
    /// One wheel reaches only `factor` (0 to 1) of its top speed and acceleration.
    WeakWheel {
        /// Which wheel.
        wheel: Wheel,
        /// The fraction it keeps.
        factor: f64,
    },
    /// One wheel is locked.
    StuckWheel {
        /// Which wheel.
        wheel: Wheel,
    },
}

/// A robot's power, battery and wheel health.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RobotCondition {
    /// False once the robot is switched off.
    pub powered: bool,
    /// Charge from 0 (empty) to 1 (full).
    pub battery: f64,
    /// The left wheel.
    pub left_wheel: WheelHealth,
    /// The right wheel.
    pub right_wheel: WheelHealth,
}

impl Default for RobotCondition {
    fn default() -> Self {
        Self {
            powered: true,
            battery: 1.0,
            left_wheel: WheelHealth::Ok,
            right_wheel: WheelHealth::Ok,
        }
    }
}

impl RobotCondition {
    /// Applies `fault`.
    pub fn apply(&mut self, fault: Fault) {
        match fault {
            Fault::SwitchedOff => self.powered = false,
            Fault::WeakWheel { wheel, factor } => {
                *self.wheel_mut(wheel) = WheelHealth::Weak(factor)
            }
            Fault::StuckWheel { wheel } => *self.wheel_mut(wheel) = WheelHealth::Stuck,
        }
    }

    /// Whether the robot works as its type says: powered, both wheels healthy.
    pub fn is_healthy(&self) -> bool {
        self.powered && self.left_wheel == WheelHealth::Ok && self.right_wheel == WheelHealth::Ok
    }

    fn wheel_mut(&mut self, wheel: Wheel) -> &mut WheelHealth {
        match wheel {
            Wheel::Left => &mut self.left_wheel,
            Wheel::Right => &mut self.right_wheel,
        }
    }

    /// Top speed at the current charge, as a fraction of the type's.
    fn battery_factor(&self, battery: &BatteryConfig) -> f64 {
        if battery.enabled {
            battery.empty_speed_fraction + (1.0 - battery.empty_speed_fraction) * self.battery
        } else {
            1.0
        }
    }
}

/// The motor model of one robot: the wheels' actual rim speeds.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Motors {
    pub(crate) speeds: WheelCommand,
}

impl Motors {
    /// Moves the wheel speeds toward `command` for `dt` seconds within the limits of
    /// `robot_type`, the battery and the wheels' health.
    pub(crate) fn update(
        &mut self,
        command: WheelCommand,
        condition: &RobotCondition,
        robot_type: &RobotType,
        battery: &BatteryConfig,
        dt: f64,
    ) {
        let (target, power) = if condition.powered {
            (command, condition.battery_factor(battery))
        } else {
            (WheelCommand::STOP, 0.0)
        };
        let wheel = |speed: f64, target: f64, health: WheelHealth| {
            let factor = health.factor();
            let top = robot_type.max_wheel_speed * power * factor;
            let step = robot_type.max_wheel_acceleration * factor * dt;
            if factor == 0.0 || !condition.powered {
                // A locked wheel or a dead robot's geared motor holds the wheel still.
                return 0.0;
            }
            let goal = target.clamp(-top, top);
            (speed + (goal - speed).clamp(-step, step)).clamp(-top, top)
        };
        self.speeds = WheelCommand {
            left: wheel(self.speeds.left, target.left, condition.left_wheel),
            right: wheel(self.speeds.right, target.right, condition.right_wheel),
        };
    }
}

/// Drains the battery of a robot whose wheels turn at `speeds` for `dt` seconds.
pub(crate) fn drain_battery(
    condition: &mut RobotCondition,
    speeds: WheelCommand,
    robot_type: &RobotType,
    battery: &BatteryConfig,
    dt: f64,
) {
    if !battery.enabled || !condition.powered {
        return;
    }
    let effort = (speeds.left.abs() + speeds.right.abs()) / (2.0 * robot_type.max_wheel_speed);
    let used = (battery.idle_fraction + effort.min(1.0)) * dt / battery.full_effort_seconds;
    condition.battery = (condition.battery - used).max(0.0);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(command: WheelCommand, condition: RobotCondition, seconds: f64) -> WheelCommand {
        let robot_type = RobotType::default();
        let mut motors = Motors::default();
        let dt = 1.0 / 120.0;
        for _ in 0..(seconds / dt).round() as usize {
            motors.update(
                command,
                &condition,
                &robot_type,
                &BatteryConfig::default(),
                dt,
            );
        }
        motors.speeds
    }

    #[test]
    fn wheels_accelerate_at_the_limit_and_saturate_at_top_speed() {
        let t = RobotType::default();
        let after_a_tick = run(
            WheelCommand::new(10.0, -10.0),
            RobotCondition::default(),
            0.1,
        );
        assert!((after_a_tick.left - t.max_wheel_acceleration * 0.1).abs() < 1e-9);
        assert!((after_a_tick.right + t.max_wheel_acceleration * 0.1).abs() < 1e-9);
        let later = run(
            WheelCommand::new(10.0, -10.0),
            RobotCondition::default(),
            2.0,
        );
        assert_eq!(
            later,
            WheelCommand::new(t.max_wheel_speed, -t.max_wheel_speed)
        );
    }

    #[test]
    fn faults_limit_the_wheels() {
        let mut condition = RobotCondition::default();
        condition.apply(Fault::WeakWheel {
            wheel: Wheel::Left,
            factor: 0.5,
        });
        condition.apply(Fault::StuckWheel {
            wheel: Wheel::Right,
        });
        let speeds = run(WheelCommand::new(1.0, 1.0), condition, 2.0);
        assert!((speeds.left - 0.6).abs() < 1e-9);
        assert_eq!(speeds.right, 0.0);
        condition.apply(Fault::SwitchedOff);
        assert_eq!(
            run(WheelCommand::new(1.0, 1.0), condition, 1.0),
            WheelCommand::STOP
        );
    }

    #[test]
    fn battery_drains_with_effort_and_slows_the_motors() {
        let robot_type = RobotType::default();
        let battery = BatteryConfig {
            enabled: true,
            full_effort_seconds: 10.0,
            ..BatteryConfig::default()
        };
        let mut idle = RobotCondition::default();
        let mut busy = RobotCondition::default();
        let top = WheelCommand::new(robot_type.max_wheel_speed, robot_type.max_wheel_speed);
        for _ in 0..120 {
            drain_battery(
                &mut idle,
                WheelCommand::STOP,
                &robot_type,
                &battery,
                1.0 / 120.0,
            );
            drain_battery(&mut busy, top, &robot_type, &battery, 1.0 / 120.0);
        }
        assert!(busy.battery < idle.battery && idle.battery < 1.0);
        assert!((busy.battery - (1.0 - 1.02 / 10.0)).abs() < 1e-9);
        assert!(busy.battery_factor(&battery) < 1.0);
        assert_eq!(busy.battery_factor(&BatteryConfig::default()), 1.0);
    }
}
