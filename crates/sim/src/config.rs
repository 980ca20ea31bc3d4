//! Every parameter of the simulated world, with documented defaults.
//!
//! All values are SI: metres, seconds, kilograms, radians. A config is checked once by
//! [`SimConfig::check`] before a world is built, so a bad value fails with the key that
//! holds it rather than as odd physics later.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::check::Checker;
use crate::error::{ConfigError, Result, SimError};
use crate::field::{FieldGeometry, League};

/// The whole simulator configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimConfig {
    /// The league played when a command does not say (`--league`).
    pub league: League,
    /// The FIRA MiroSot middle league, 2.20 x 1.80 m, 5 robots a side. A config file may
    /// give any of its keys; the rest keep the defaults.
    #[serde(deserialize_with = "middle_over_defaults")]
    pub middle: LeagueSpec,
    /// The small league (IEEE Very Small Size), 1.50 x 1.30 m, 3 robots a side, as
    /// `middle`.
    #[serde(deserialize_with = "small_over_defaults")]
    pub small: LeagueSpec,
    /// Time stepping and solver settings.
    pub physics: PhysicsConfig,
    /// The golf ball.
    pub ball: BallConfig,
    /// The robot types a team can be made of, by name. `standard` is the default type; a
    /// config file adds types or changes fields of existing ones, and a field a type
    /// leaves out takes the standard default.
    #[serde(deserialize_with = "robot_types_over_defaults")]
    pub robot_types: BTreeMap<String, RobotType>,
    /// Battery drain; off by default.
    pub battery: BatteryConfig,
    /// The noisy camera.
    pub vision: VisionConfig,
    /// The software referee.
    pub referee: RefereeConfig,
}

/// A league: its field and how many robots a side play by default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LeagueSpec {
    /// Robots per team when `--team-size` is not given.
    pub team_size: usize,
    /// The field's geometry.
    pub field: FieldGeometry,
}

/// Time stepping.
///
/// The default physics rate is 120 Hz, two substeps per 60 Hz control step. At the ball's
/// top speed (about 3 m/s after a shot) a 120 Hz step moves it 2.5 cm, close to one ball
/// radius, and rapier's continuous collision detection catches what a step would skip, so
/// nothing tunnels; the same scene at 240 Hz costs twice the time for no change a test or
/// experiment can see. Vision and referee decisions run at the control rate, touches and
/// goals are checked on every substep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PhysicsConfig {
    /// Control steps per second: commands are applied and frames produced at this rate.
    pub control_hz: f64,
    /// Physics substeps per control step (120 Hz physics at the defaults).
    pub substeps: u32,
    /// Rapier's velocity solver iterations per substep.
    pub solver_iterations: usize,
    /// Gravity, only used for wheel traction (the world is seen from above).
    pub gravity: f64,
}

/// The ball: an orange golf ball.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BallConfig {
    /// Radius (m): 42.7 mm diameter.
    pub radius: f64,
    /// Mass (kg).
    pub mass: f64,
    /// Rolling deceleration on the field (m/s^2). A golf ball on a putting-green-like
    /// carpet rolls 2.4-3.6 m from 1.83 m/s (stimpmeter), i.e. 0.45-0.7 m/s^2.
    pub rolling_deceleration: f64,
    /// Coefficient of restitution against walls.
    pub wall_restitution: f64,
    /// Coefficient of restitution against robots.
    pub robot_restitution: f64,
    /// Coulomb friction against walls and robots.
    pub friction: f64,
}

/// A kind of robot: a 7.5 cm differential-drive cube with its own motors and mass.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RobotType {
    /// Side of the cube (m).
    pub size: f64,
    /// Mass (kg).
    pub mass: f64,
    /// Distance between the two wheels' contact points (m).
    pub track_width: f64,
    /// Wheel radius (m), used to convert rim speed to rad/s at the league-protocol edge.
    pub wheel_radius: f64,
    /// Maximum wheel rim speed (m/s).
    pub max_wheel_speed: f64,
    /// Maximum wheel rim acceleration (m/s^2).
    pub max_wheel_acceleration: f64,
    /// Tyre-floor friction coefficient: bounds the force the wheels can apply, so a robot
    /// can be pushed by a stronger one and slides only when pushed hard.
    pub traction: f64,
    /// How well the robot controls the ball, in [0, 1]: sets its restitution and friction
    /// against the ball (see `physics::ball_contact`; 0.5 gives the ball's own values).
    pub ball_control: f64,
}

/// Battery drain. When enabled, charge falls with effort and the motors' top speed falls
/// with the charge.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BatteryConfig {
    /// Whether batteries drain at all.
    pub enabled: bool,
    /// Seconds of driving both wheels at top speed that a full battery lasts.
    pub full_effort_seconds: f64,
    /// Charge used per second standing still, as a fraction of full effort.
    pub idle_fraction: f64,
    /// Top speed at zero charge, as a fraction of the robot type's top speed.
    pub empty_speed_fraction: f64,
}

/// The camera over the field: noise and dropped frames.
///
/// Defaults follow overhead-camera setups of the small leagues: about 2 mm of position
/// noise and 0.02 rad (1.1 degrees) of heading noise, one frame in fifty lost.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct VisionConfig {
    /// Whether noise and drops are applied; when false, frames are the true state.
    pub enabled: bool,
    /// Standard deviation of x and y noise on robots (m).
    pub robot_position_sigma: f64,
    /// Standard deviation of heading noise (rad).
    pub robot_angle_sigma: f64,
    /// Standard deviation of x and y noise on the ball (m).
    pub ball_position_sigma: f64,
    /// Probability that a whole frame is lost.
    pub drop_probability: f64,
    /// Scale applied to every sigma (the `--noise` flag).
    pub noise_scale: f64,
}

/// The software referee's limits.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RefereeConfig {
    /// Simulated seconds after which the referee calls time; none means no limit.
    pub time_limit: Option<f64>,
    /// The ball counts as stuck after this long below `stuck_speed` (s).
    pub stuck_seconds: f64,
    /// Speed below which the ball counts as not moving (m/s).
    pub stuck_speed: f64,
}

impl Default for SimConfig {
    fn default() -> Self {
        let mut robot_types = BTreeMap::new();
        robot_types.insert(RobotType::STANDARD.to_owned(), RobotType::default());
        Self {
            league: League::Middle,
            middle: LeagueSpec {
                team_size: 5,
                field: FieldGeometry::middle_league(),
            },
            small: LeagueSpec {
                team_size: 3,
                field: FieldGeometry::small_league(),
            },
            physics: PhysicsConfig::default(),
            ball: BallConfig::default(),
            robot_types,
            battery: BatteryConfig::default(),
            vision: VisionConfig::default(),
            referee: RefereeConfig::default(),
        }
    }
}

impl Default for PhysicsConfig {
    fn default() -> Self {
        Self {
            control_hz: 60.0,
            substeps: 2,
            solver_iterations: 4,
            gravity: 9.81,
        }
    }
}

impl Default for BallConfig {
    fn default() -> Self {
        Self {
            radius: 0.02135,
            mass: 0.046,
            rolling_deceleration: 0.5,
            wall_restitution: 0.6,
            robot_restitution: 0.4,
            friction: 0.2,
        }
    }
}

/// Reads `robot_types` on top of the defaults, so naming a new type keeps `standard`.
fn middle_over_defaults<'de, D>(deserializer: D) -> std::result::Result<LeagueSpec, D::Error>
where
    D: serde::Deserializer<'de>,
{
    over_defaults(deserializer, SimConfig::default().middle)
}

fn small_over_defaults<'de, D>(deserializer: D) -> std::result::Result<LeagueSpec, D::Error>
where
    D: serde::Deserializer<'de>,
{
    over_defaults(deserializer, SimConfig::default().small)
}

/// A section given in part: the keys given over `defaults`, at any depth.
fn over_defaults<'de, D, T>(deserializer: D, defaults: T) -> std::result::Result<T, D::Error>
where
    D: serde::Deserializer<'de>,
    T: Serialize + serde::de::DeserializeOwned,
{
    use serde::de::Error;
    let given = serde_json::Value::deserialize(deserializer)?;
    let mut merged = serde_json::to_value(defaults).map_err(D::Error::custom)?;
    merge(&mut merged, given);
    serde_path_to_error::deserialize(merged)
        .map_err(|error| D::Error::custom(format!("key `{}`: {}", error.path(), error.inner())))
}

fn merge(base: &mut serde_json::Value, given: serde_json::Value) {
    match (base, given) {
        (serde_json::Value::Object(base), serde_json::Value::Object(given)) => {
            for (key, value) in given {
                match base.get_mut(&key) {
                    Some(slot) => merge(slot, value),
                    None => {
                        base.insert(key, value);
                    }
                }
            }
        }
        (base, given) => *base = given,
    }
}

fn robot_types_over_defaults<'de, D>(
    deserializer: D,
) -> std::result::Result<BTreeMap<String, RobotType>, D::Error>
where
    D: serde::Deserializer<'de>,
{
    let given = BTreeMap::<String, RobotType>::deserialize(deserializer)?;
    let mut types = SimConfig::default().robot_types;
    types.extend(given);
    Ok(types)
}

impl RobotType {
    /// The name of the default robot type.
    pub const STANDARD: &'static str = "standard";
}

impl Default for RobotType {
    fn default() -> Self {
        Self {
            size: 0.075,
            mass: 0.25,
            track_width: 0.068,
            wheel_radius: 0.02,
            max_wheel_speed: 1.2,
            max_wheel_acceleration: 4.0,
            traction: 0.8,
            ball_control: 0.5,
        }
    }
}

impl Default for BatteryConfig {
    fn default() -> Self {
        Self {
            enabled: false,
            full_effort_seconds: 600.0,
            idle_fraction: 0.02,
            empty_speed_fraction: 0.3,
        }
    }
}

impl Default for VisionConfig {
    fn default() -> Self {
        Self {
            enabled: true,
            robot_position_sigma: 0.002,
            robot_angle_sigma: 0.02,
            ball_position_sigma: 0.002,
            drop_probability: 0.02,
            noise_scale: 1.0,
        }
    }
}

impl Default for RefereeConfig {
    fn default() -> Self {
        Self {
            time_limit: None,
            stuck_seconds: 10.0,
            stuck_speed: 0.01,
        }
    }
}

impl SimConfig {
    /// The spec of `league`.
    pub fn league_spec(&self, league: League) -> &LeagueSpec {
        match league {
            League::Middle => &self.middle,
            League::Small => &self.small,
        }
    }

    /// The robot type called `name`.
    pub fn robot_type(&self, name: &str) -> Result<&RobotType> {
        self.robot_types
            .get(name)
            .ok_or_else(|| SimError::UnknownRobotType(name.to_owned()))
    }

    /// The control step (s).
    pub fn control_dt(&self) -> f64 {
        1.0 / self.physics.control_hz
    }

    /// The physics substep (s).
    pub fn physics_dt(&self) -> f64 {
        self.control_dt() / f64::from(self.physics.substeps)
    }

    /// Checks every value; the error names the first bad key, with `sim.` prefixed.
    pub fn check(&self) -> std::result::Result<(), ConfigError> {
        let mut check = Checker::default();
        for (name, spec) in [("middle", &self.middle), ("small", &self.small)] {
            let team_size = spec.team_size as f64;
            check.range(&format!("{name}.team_size"), team_size, 1.0, 11.0);
            spec.field.check(&format!("{name}.field"), &mut check);
        }
        self.physics.check(&mut check);
        self.ball.check(&mut check);
        if self.robot_types.is_empty() {
            let message = "at least one robot type is needed".to_owned();
            check.fail("robot_types", message);
        }
        for (name, robot_type) in &self.robot_types {
            robot_type.check(&format!("robot_types.{name}."), &mut check);
        }
        self.battery.check(&mut check);
        self.vision.check(&mut check);
        self.referee.check(&mut check);
        check.finish()
    }
}

impl PhysicsConfig {
    fn check(&self, check: &mut Checker) {
        let iterations = self.solver_iterations as f64;
        let substeps = f64::from(self.substeps);
        check.ranges(
            "physics.",
            &[
                ("control_hz", self.control_hz, 1.0, 1000.0),
                ("substeps", substeps, 1.0, 64.0),
                ("solver_iterations", iterations, 1.0, 64.0),
                ("gravity", self.gravity, 0.1, 100.0),
            ],
        );
        let rate = self.control_hz * substeps;
        check.range("physics (control_hz * substeps)", rate, 120.0, 10_000.0);
    }
}

impl BallConfig {
    fn check(&self, check: &mut Checker) {
        check.ranges(
            "ball.",
            &[
                ("radius", self.radius, 0.005, 0.2),
                ("mass", self.mass, 0.001, 10.0),
                ("rolling_deceleration", self.rolling_deceleration, 0.0, 20.0),
                ("wall_restitution", self.wall_restitution, 0.0, 1.0),
                ("robot_restitution", self.robot_restitution, 0.0, 1.0),
                ("friction", self.friction, 0.0, 2.0),
            ],
        );
    }
}

impl RobotType {
    /// Checks the type's values, at keys `{prefix}{field}`.
    fn check(&self, prefix: &str, check: &mut Checker) {
        let acceleration = self.max_wheel_acceleration;
        check.ranges(
            prefix,
            &[
                ("size", self.size, 0.01, 0.5),
                ("mass", self.mass, 0.01, 50.0),
                ("track_width", self.track_width, 0.005, self.size.max(0.005)),
                ("wheel_radius", self.wheel_radius, 0.001, 0.25),
                ("max_wheel_speed", self.max_wheel_speed, 0.01, 10.0),
                ("max_wheel_acceleration", acceleration, 0.01, 200.0),
                ("traction", self.traction, 0.01, 5.0),
                ("ball_control", self.ball_control, 0.0, 1.0),
            ],
        );
    }
}

impl BatteryConfig {
    fn check(&self, check: &mut Checker) {
        check.ranges(
            "battery.",
            &[
                ("full_effort_seconds", self.full_effort_seconds, 1.0, 1e7),
                ("idle_fraction", self.idle_fraction, 0.0, 1.0),
                ("empty_speed_fraction", self.empty_speed_fraction, 0.0, 1.0),
            ],
        );
    }
}

impl VisionConfig {
    fn check(&self, check: &mut Checker) {
        check.ranges(
            "vision.",
            &[
                ("robot_position_sigma", self.robot_position_sigma, 0.0, 1.0),
                ("robot_angle_sigma", self.robot_angle_sigma, 0.0, 3.2),
                ("ball_position_sigma", self.ball_position_sigma, 0.0, 1.0),
                ("drop_probability", self.drop_probability, 0.0, 1.0),
                ("noise_scale", self.noise_scale, 0.0, 100.0),
            ],
        );
    }
}

impl RefereeConfig {
    fn check(&self, check: &mut Checker) {
        check.ranges(
            "referee.",
            &[
                // No limit passes as 0 s.
                ("time_limit", self.time_limit.unwrap_or(0.0), 0.0, 1e7),
                ("stuck_seconds", self.stuck_seconds, 0.0, 1e7),
                ("stuck_speed", self.stuck_speed, 0.0, 10.0),
            ],
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid() {
        SimConfig::default().check().unwrap();
    }

    #[test]
    fn out_of_range_value_names_its_key() {
        let mut config = SimConfig::default();
        config.ball.radius = -1.0;
        let error = config.check().unwrap_err();
        assert_eq!(error.key, "sim.ball.radius");
        let mut config = SimConfig::default();
        config.physics.substeps = 1;
        let error = config.check().unwrap_err();
        assert!(error.key.contains("substeps"), "{error}");
    }

    #[test]
    fn nan_is_rejected() {
        let mut config = SimConfig::default();
        config.robot_types.get_mut("standard").unwrap().mass = f64::NAN;
        assert_eq!(
            config.check().unwrap_err().key,
            "sim.robot_types.standard.mass"
        );
    }

    #[test]
    fn a_league_section_may_give_any_subset_of_its_keys() {
        let config: SimConfig =
            toml::from_str("[middle]\nteam_size = 4\n[small.field]\nlength = 1.6\n").unwrap();
        let defaults = SimConfig::default();
        assert_eq!(config.middle.team_size, 4);
        assert_eq!(config.middle.field, defaults.middle.field);
        assert_eq!(config.small.field.length, 1.6);
        assert_eq!(config.small.field.width, defaults.small.field.width);
        assert_eq!(config.small.team_size, defaults.small.team_size);
        let error = toml::from_str::<SimConfig>("[middle.field]\nlenght = 2.0\n")
            .unwrap_err()
            .to_string();
        assert!(
            error.contains("key `field.lenght`: unknown field `lenght`"),
            "{error}"
        );
        let error = toml::from_str::<SimConfig>("[small.field.goal_area]\nwidth = \"wide\"\n")
            .unwrap_err()
            .to_string();
        assert!(error.contains("key `field.goal_area.width`"), "{error}");
    }
}
