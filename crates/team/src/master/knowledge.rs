//! Soccer knowledge for the master agent: the ability set, the soccer roles with their
//! stage requirement matrices (eq. (3)), each robot type's ability matrices (eq. (4)), the
//! strategies and the rules that choose them, and f(rewd) and f(cost) from the game state.

use hymas_agents::{BenefitModel, FactSource, Facts, RobotView, RuleBook};
use hymas_geom::distance;
use hymas_roles::{AbilitySet, Matrix, Task};
use hymas_sim::RobotType;

use crate::action::DriveLimits;
use crate::decision::skills::role_point;
use crate::error::{Result, TeamError};
use crate::master::Role;
use crate::perception::{GameView, SharedView, time_to_reach};

/// The unitary abilities c_j, in matrix column order.
pub const ABILITIES: [&str; 3] = ["speed", "acceleration", "ball_control"];

/// A soccer role as a task: its tier (0 is filled first), reward and requirement rows, one
/// per stage, over [`ABILITIES`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoleSpec {
    /// The role (the task's name is its name).
    pub role: Role,
    /// Priority tier.
    pub tier: u32,
    /// f(rewd) of doing it.
    pub reward: f64,
    /// The stages' requirements: (stage name, [speed, acceleration, ball control]).
    pub stages: &'static [(&'static str, [f64; 3])],
}

/// Every role the team knows. Stages: the goalkeeper keeps the line, then clears; the
/// attacker approaches the ball from behind, dribbles, shoots; a defender positions,
/// then blocks; supporters and the sweeper position.
pub const ROLES: [RoleSpec; 6] = [
    RoleSpec {
        role: Role::Goalkeeper,
        tier: 0,
        reward: 10.0,
        stages: &[("keep_goal", [0.5, 0.5, 0.0]), ("clear", [0.5, 0.5, 0.3])],
    },
    RoleSpec {
        role: Role::Attacker,
        tier: 1,
        reward: 9.0,
        stages: &[
            ("approach_ball", [0.7, 0.6, 0.0]),
            ("dribble", [0.7, 0.6, 0.4]),
            ("shoot", [0.7, 0.6, 0.5]),
        ],
    },
    RoleSpec {
        role: Role::Defender,
        tier: 2,
        reward: 7.0,
        stages: &[("position", [0.5, 0.5, 0.0]), ("block", [0.5, 0.5, 0.2])],
    },
    RoleSpec {
        role: Role::Supporter,
        tier: 2,
        reward: 6.0,
        stages: &[("support", [0.4, 0.3, 0.0])],
    },
    RoleSpec {
        role: Role::Sweeper,
        tier: 3,
        reward: 5.0,
        stages: &[("sweep", [0.4, 0.4, 0.0])],
    },
    RoleSpec {
        role: Role::Wing,
        tier: 3,
        reward: 5.0,
        stages: &[("support", [0.4, 0.3, 0.0])],
    },
];

/// The strategies and the rules that choose them (the master's rational rules). Facts:
/// `ball_x` (m, toward the opponent's goal), `goal_difference`, `time_left` (s), plus the
/// master's own (`robots_alive`...).
pub const SOCCER_RULES: &str = r#"
min_strategy_interval = 2.0
initial_strategy = "balanced"

[[strategy]]
name = "balanced"
tasks = ["goalkeeper", "attacker", "defender", "supporter", "sweeper"]

[[strategy]]
name = "attack"
tasks = ["goalkeeper", "attacker", "wing", "defender", "sweeper"]

[[strategy]]
name = "defend"
tasks = ["goalkeeper", "defender", "sweeper", "attacker", "supporter"]

[[rule]]
name = "losing late: attack"
priority = 20
when = [{ fact = "goal_difference", op = "<", value = 0 }, { fact = "time_left", op = "<", value = 60 }]
action = { strategy = "attack" }

[[rule]]
name = "leading late: defend"
priority = 20
when = [{ fact = "goal_difference", op = ">", value = 0 }, { fact = "time_left", op = "<", value = 60 }]
action = { strategy = "defend" }

[[rule]]
name = "ball deep in our half: defend"
priority = 10
when = [{ fact = "ball_x", op = "<", value = -0.45 }]
action = { strategy = "defend" }

[[rule]]
name = "ball deep in their half: attack"
priority = 10
when = [{ fact = "ball_x", op = ">", value = 0.45 }]
action = { strategy = "attack" }

[[rule]]
name = "otherwise: balanced"
priority = 0
action = { strategy = "balanced" }
"#;

/// The spec of `role`.
pub fn role_spec(role: Role) -> &'static RoleSpec {
    ROLES
        .iter()
        .find(|r| r.role == role)
        .expect("ROLES has every role")
}

/// The tasks of [`ROLES`] with their requirement matrices A_t.
pub fn soccer_tasks() -> Result<Vec<Task>> {
    ROLES
        .iter()
        .map(|role| {
            let name = role.role.name();
            let rows: Vec<[f64; 3]> = role.stages.iter().map(|s| s.1).collect();
            Ok(Task::new(name, Matrix::from_rows(&rows, name)?).with_tier(role.tier))
        })
        .collect()
}

/// The ability set C.
pub fn soccer_abilities() -> Result<AbilitySet> {
    Ok(AbilitySet::new(ABILITIES)?)
}

/// A robot type's unitary abilities: top speed and acceleration against the standard
/// robot's 1.2 m/s and 4 m/s^2, and its ball control.
pub fn robot_abilities(robot_type: &RobotType) -> [f64; 3] {
    [
        robot_type.max_wheel_speed / 1.2,
        robot_type.max_wheel_acceleration / 4.0,
        robot_type.ball_control,
    ]
}

/// A robot's ability matrices A_r, one per role (every stage the same row), as rows.
pub fn ability_rows(robot_type: &RobotType) -> Vec<(String, Vec<Vec<f64>>)> {
    let row = robot_abilities(robot_type).to_vec();
    ROLES
        .iter()
        .map(|role| (role.role.to_string(), vec![row.clone(); role.stages.len()]))
        .collect()
}

/// The same as matrices, for the master's founding members.
pub fn ability_matrices(robot_type: &RobotType) -> Result<Vec<Matrix>> {
    let row = robot_abilities(robot_type);
    ROLES
        .iter()
        .map(|role| {
            Ok(Matrix::from_rows(
                &vec![row; role.stages.len()],
                role.role.name(),
            )?)
        })
        .collect()
}

/// [`ability_matrices`] of `robot_type` but for the attacker's, whose ball control is
/// `attacking`: what the master believes of the type's ball control in attack.
pub fn attack_ability_matrices(robot_type: &RobotType, attacking: f64) -> Result<Vec<Matrix>> {
    let mut as_attacker = robot_type.clone();
    as_attacker.ball_control = attacking;
    let (row, attack_row) = (robot_abilities(robot_type), robot_abilities(&as_attacker));
    ROLES
        .iter()
        .map(|role| {
            let row = if role.role == Role::Attacker {
                attack_row
            } else {
                row
            };
            Ok(Matrix::from_rows(
                &vec![row; role.stages.len()],
                role.role.name(),
            )?)
        })
        .collect()
}

/// The ball control the attacker's stages need: the most any of them requires.
pub fn attacker_ball_control_needed() -> f64 {
    role_spec(Role::Attacker)
        .stages
        .iter()
        .map(|(_, row)| row[2])
        .fold(0.0, f64::max)
}

/// The built-in rule book.
pub fn soccer_rules() -> Result<RuleBook> {
    rules_from(SOCCER_RULES).map_err(TeamError::Knowledge)
}

/// A rule book from the text of a rules file naming the soccer roles; why not, when it
/// does not read.
pub fn rules_from(text: &str) -> std::result::Result<RuleBook, String> {
    let names: Vec<&str> = ROLES.iter().map(|r| r.role.name()).collect();
    RuleBook::from_toml(text, &names).map_err(|e| e.to_string())
}

/// f(rewd) and f(cost) from the game state: the role's reward; the cost is the time to
/// the role's spot (for the attacker: to the ball), a crowding term for standing near a
/// teammate (the distance between robots), and the energy already spent (battery).
pub struct SoccerBenefit {
    view: SharedView,
}

impl SoccerBenefit {
    /// A benefit model reading `view`.
    pub fn new(view: SharedView) -> Self {
        Self { view }
    }
}

/// The cost of robot `number` at `pose` doing `role` in `view`, before capping.
pub fn role_cost(view: &GameView, number: u8, pose: hymas_sim::Pose, role: Role) -> f64 {
    let Some(mate) = view.mate(number) else {
        return f64::INFINITY;
    };
    let limits: DriveLimits = mate.limits;
    let spot = role_point(view, role);
    let travel = time_to_reach(pose, spot, 0.0, &limits);
    let weight = if role == Role::Attacker { 3.0 } else { 2.0 };
    let crowding: f64 = view
        .mates
        .iter()
        .filter(|m| m.number != number && m.powered)
        .map(|m| {
            let d = distance(m.estimate.pose.position(), spot);
            (0.25 - d).max(0.0) * 4.0
        })
        .sum();
    weight * travel + crowding + 3.0 * (1.0 - mate.battery)
}

// The master's tasks are built from `ROLES` (`soccer_tasks`), so every task names a role;
// another task would be worth nothing to the team.
impl BenefitModel for SoccerBenefit {
    fn reward(&self, _robot: &RobotView, task: &Task) -> f64 {
        task.name()
            .parse::<Role>()
            .map_or(0.0, |role| role_spec(role).reward)
    }

    fn cost(&self, robot: &RobotView, task: &Task) -> f64 {
        let Ok(role) = task.name().parse::<Role>() else {
            return 0.0;
        };
        let view = GameView::read(&self.view);
        let reward = role_spec(role).reward;
        let cost = role_cost(&view, robot.id.0 as u8, robot.pose, role);
        // Capped below the reward: a needed role is never left empty for being costly.
        if cost.is_finite() {
            cost.min(0.95 * reward)
        } else {
            reward
        }
    }
}

/// The team's facts for the rules: `ball_x` toward the opponent, `goal_difference`,
/// `time_left`.
pub struct SoccerFacts {
    view: SharedView,
}

impl SoccerFacts {
    /// Facts read from `view`.
    pub fn new(view: SharedView) -> Self {
        Self { view }
    }
}

impl FactSource for SoccerFacts {
    fn update(&mut self, _time: f64, facts: &mut Facts) {
        let view = GameView::read(&self.view);
        facts.set("ball_x", view.ball_position()[0] * view.attack_sign());
        facts.set(
            "goal_difference",
            f64::from(view.score.0) - f64::from(view.score.1),
        );
        facts.set("time_left", view.time_left);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_role_has_its_spec_in_the_order_of_role_all() {
        let order: Vec<Role> = ROLES.iter().map(|r| r.role).collect();
        assert_eq!(order, Role::ALL.to_vec());
    }

    #[test]
    fn the_rules_parse_and_name_only_known_roles() {
        assert!(soccer_rules().is_ok());
        assert_eq!(soccer_tasks().unwrap().len(), ROLES.len());
    }

    #[test]
    fn a_fast_robot_with_poor_ball_control_cannot_shoot() {
        let fast = RobotType {
            max_wheel_speed: 1.5,
            ball_control: 0.3,
            ..RobotType::default()
        };
        let abilities = robot_abilities(&fast);
        let attacker = role_spec(Role::Attacker);
        assert!(attacker.stages.iter().any(|s| s.1[2] > abilities[2]));
    }
}
