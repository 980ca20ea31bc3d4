//! The master agent: the team's global knowledge base (static knowledge, strategies,
//! rational rules), role assignment through `hymas-roles`, heartbeat monitoring and the
//! join protocol.

use std::collections::BTreeMap;

use hymas_roles::{AbilitySet, Matrix, Problem, Robot, RoleAssigner, Task};
use serde::{Deserialize, Serialize};

use crate::agent::{Agent, Context};
use crate::error::{Result, check_range};
use crate::geometry::Pose;
use crate::id::{AgentId, AgentKind, Recipient, RobotId};
use crate::message::{Envelope, MasterToReasoning, Message, ReasoningToMaster};
use crate::rules::{Action, Facts, RuleBook};
use crate::trace::AgentRecord;

/// Static knowledge: the ability set, every task the team knows (with requirement matrices
/// and priority tiers) and the robots known from the start with their ability matrices A_r
/// (one per task, in task order).
#[derive(Debug, Clone)]
pub struct TeamKnowledge {
    /// The ability set C.
    pub abilities: AbilitySet,
    /// The tasks (roles).
    pub tasks: Vec<Task>,
    /// Founding members: robot and A_r per task.
    pub members: Vec<(RobotId, Vec<Matrix>)>,
}

/// Master parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MasterConfig {
    /// A robot unheard for longer than this (seconds) is lost (`> 0`).
    pub heartbeat_timeout: f64,
    /// Reassign every this many cycles, besides on events (0: on events only).
    pub reassign_every: u32,
    /// The assigner's switching bonus (hysteresis), in benefit units (`>= 0`).
    pub switching_bonus: f64,
    /// Re-broadcast the roles every this many cycles even if unchanged (0: only on change),
    /// so a robot that missed a message catches up.
    pub announce_every: u32,
    /// The most robots the team admits.
    pub max_team: usize,
}

impl Default for MasterConfig {
    fn default() -> Self {
        Self {
            heartbeat_timeout: 0.5,
            reassign_every: 1,
            switching_bonus: 0.2,
            announce_every: 30,
            max_team: 11,
        }
    }
}

impl MasterConfig {
    /// Checks every parameter's range.
    pub fn check(&self) -> Result<()> {
        check_range(
            "heartbeat_timeout",
            self.heartbeat_timeout,
            1e-6,
            1e6,
            "seconds > 0",
        )?;
        check_range(
            "switching_bonus",
            self.switching_bonus,
            0.0,
            1e12,
            "a finite number >= 0",
        )?;
        Ok(())
    }
}

/// What the master knows of a robot when it evaluates cost and reward.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RobotView {
    /// The robot.
    pub id: RobotId,
    /// Its last reported pose.
    pub pose: Pose,
    /// Its last reported health in [0, 1].
    pub health: f64,
}

/// f(rewd) and f(cost) of eq. (5) for the team's robots; a team plugs its own in.
pub trait BenefitModel: Send {
    /// What `robot` earns by doing `task`; finite.
    fn reward(&self, robot: &RobotView, task: &Task) -> f64;
    /// What it costs `robot` to do `task`; finite.
    fn cost(&self, robot: &RobotView, task: &Task) -> f64;
}

/// Supplies the team's own facts to the rules, each cycle.
pub trait FactSource: Send {
    /// Updates `facts` at time `time` (seconds).
    fn update(&mut self, time: f64, facts: &mut Facts);
}

#[derive(Debug, Clone)]
struct Member {
    abilities: Vec<Matrix>,
    view: RobotView,
    last_heard: f64,
    lost: Option<String>,
    faulted: bool,
}

struct JoinRequest {
    robot: RobotId,
    abilities: Vec<(String, Vec<Vec<f64>>)>,
    health: f64,
    pose: Pose,
}

/// The master agent.
pub struct MasterAgent {
    knowledge: TeamKnowledge,
    rules: RuleBook,
    config: MasterConfig,
    benefit: Box<dyn BenefitModel>,
    fact_source: Option<Box<dyn FactSource>>,
    members: BTreeMap<RobotId, Member>,
    strategy: usize,
    last_change: Option<f64>,
    held_back: Option<usize>,
    problem: Problem,
    problem_robots: Vec<RobotId>,
    active: Vec<usize>,
    assigner: RoleAssigner,
    roles: Vec<(RobotId, String)>,
    dirty: bool,
    announce: bool,
    joins: Vec<JoinRequest>,
    facts: Facts,
    views: Vec<RobotView>,
}

impl MasterAgent {
    /// A master over `knowledge` with `rules`; fails when the rules name unknown tasks, a
    /// parameter is out of range or a founding member's matrices do not fit the tasks.
    pub fn new(
        knowledge: TeamKnowledge,
        rules: RuleBook,
        config: MasterConfig,
        benefit: Box<dyn BenefitModel>,
    ) -> Result<Self> {
        config.check()?;
        let names: Vec<&str> = knowledge.tasks.iter().map(Task::name).collect();
        rules.check(&names)?;
        let strategy = rules
            .strategy_index(&rules.initial_strategy)
            .unwrap_or_default();
        let members = knowledge
            .members
            .iter()
            .map(|(id, abilities)| {
                let member = Member {
                    abilities: abilities.clone(),
                    view: RobotView {
                        id: *id,
                        pose: Pose::default(),
                        health: 1.0,
                    },
                    last_heard: 0.0,
                    lost: None,
                    faulted: false,
                };
                (*id, member)
            })
            .collect();
        let mut master = Self {
            assigner: RoleAssigner::new(config.switching_bonus)?,
            problem: Problem::new(knowledge.abilities.clone(), Vec::new(), Vec::new())?,
            knowledge,
            rules,
            config,
            benefit,
            fact_source: None,
            members,
            strategy,
            last_change: None,
            held_back: None,
            problem_robots: Vec::new(),
            active: Vec::new(),
            roles: Vec::new(),
            dirty: true,
            announce: true,
            joins: Vec::new(),
            facts: Facts::new(),
            views: Vec::new(),
        };
        master.rebuild()?;
        Ok(master)
    }

    /// The same master with a source of team facts for the rules.
    pub fn with_fact_source(mut self, source: Box<dyn FactSource>) -> Self {
        self.fact_source = Some(source);
        self
    }

    /// The current roles, (robot, task) by robot.
    pub fn roles(&self) -> &[(RobotId, String)] {
        &self.roles
    }

    /// The strategy in force.
    pub fn strategy(&self) -> &str {
        &self.rules.strategies[self.strategy].name
    }

    /// The facts as last evaluated.
    pub fn facts(&self) -> &Facts {
        &self.facts
    }

    /// Rebuilds the assignment problem from the live members and the active tasks.
    fn rebuild(&mut self) -> Result<()> {
        let strategy = &self.rules.strategies[self.strategy];
        self.active = strategy
            .tasks
            .iter()
            .filter_map(|name| self.knowledge.tasks.iter().position(|t| t.name() == name))
            .collect();
        let tasks: Vec<Task> = self
            .active
            .iter()
            .map(|&t| self.knowledge.tasks[t].clone())
            .collect();
        self.problem_robots.clear();
        let mut robots = Vec::new();
        for (id, m) in &self.members {
            if m.lost.is_none() {
                self.problem_robots.push(*id);
                robots.push(self.robot_for(*id, &m.abilities));
            }
        }
        self.problem = Problem::new(self.knowledge.abilities.clone(), tasks, robots)?;
        self.dirty = true;
        Ok(())
    }

    fn robot_for(&self, id: RobotId, abilities: &[Matrix]) -> Robot {
        Robot::new(
            id.to_string(),
            self.active
                .iter()
                .map(|&t| abilities.get(t).cloned().unwrap_or_else(empty_matrix))
                .collect(),
        )
    }

    fn rebuild_or_report(&mut self, ctx: &mut Context<'_>) {
        if let Err(e) = self.rebuild() {
            ctx.decide(format!("cannot rebuild the assignment problem: {e}"));
        }
    }

    fn evaluate(
        &self,
        problem: &Problem,
        views: &[RobotView],
    ) -> hymas_roles::Result<hymas_roles::Evaluation> {
        let tasks = problem.tasks();
        let benefit = &self.benefit;
        problem.evaluate(
            &|r: usize, t: usize| benefit.reward(&views[r], &tasks[t]),
            &|r: usize, t: usize| benefit.cost(&views[r], &tasks[t]),
        )
    }

    fn reassign(&mut self, ctx: &mut Context<'_>) {
        self.dirty = false;
        let mut views = std::mem::take(&mut self.views);
        views.clear();
        views.extend(self.problem_robots.iter().map(|id| self.members[id].view));
        let result = self
            .evaluate(&self.problem, &views)
            .and_then(|e| self.assigner.reassign(&self.problem, &e));
        self.views = views;
        match result {
            Ok(assignment) => {
                let tasks = self.problem.tasks();
                let same = assignment.pairs().len() == self.roles.len()
                    && assignment
                        .pairs()
                        .iter()
                        .zip(&self.roles)
                        .all(|(p, (r, t))| {
                            self.problem_robots[p.robot] == *r && tasks[p.task].name() == t
                        });
                if !same {
                    self.roles = assignment
                        .pairs()
                        .iter()
                        .map(|p| {
                            (
                                self.problem_robots[p.robot],
                                tasks[p.task].name().to_owned(),
                            )
                        })
                        .collect();
                    self.roles.sort();
                    let text: Vec<String> =
                        self.roles.iter().map(|(r, t)| format!("{r}={t}")).collect();
                    ctx.decide(format!("roles: {}", text.join(" ")));
                    self.announce = true;
                }
            }
            Err(e) => ctx.decide(format!("role assignment failed: {e}")),
        }
    }

    fn mark_lost(&mut self, robot: RobotId, reason: String, ctx: &mut Context<'_>) {
        if let Some(m) = self.members.get_mut(&robot)
            && m.lost.is_none()
        {
            ctx.decide(format!("{robot} lost: {reason}"));
            m.lost = Some(reason);
            self.rebuild_or_report(ctx);
        }
    }

    fn reply(ctx: &mut Context<'_>, robot: RobotId, message: MasterToReasoning) {
        ctx.send(
            Recipient::One(AgentId::Reasoning(robot)),
            Message::MasterToReasoning(message),
        );
    }

    fn refuse(ctx: &mut Context<'_>, robot: RobotId, reason: String) {
        ctx.decide(format!("{robot} refused: {reason}"));
        Self::reply(ctx, robot, MasterToReasoning::Refused { reason });
    }

    fn handle_join(&mut self, request: JoinRequest, ctx: &mut Context<'_>) {
        let JoinRequest {
            robot,
            abilities,
            health,
            pose,
        } = request;
        if let Some(m) = self.members.get_mut(&robot) {
            // A member asking again (after a fault, say) is back.
            m.last_heard = ctx.time();
            m.view.pose = pose;
            m.view.health = health;
            if m.lost.take().is_some() {
                m.faulted = false;
                ctx.decide(format!("{robot} rejoins"));
                self.rebuild_or_report(ctx);
                self.reassign(ctx);
            }
            let role = self.role_of(robot);
            Self::reply(ctx, robot, MasterToReasoning::Admitted { role });
            return;
        }
        let alive = self.members.values().filter(|m| m.lost.is_none()).count();
        if alive >= self.config.max_team {
            return Self::refuse(ctx, robot, format!("the team is full ({alive} robots)"));
        }
        if !((0.0..=1.0).contains(&health) && pose.is_finite()) {
            return Self::refuse(ctx, robot, format!("health {health} or pose is not valid"));
        }
        let mut matrices = Vec::with_capacity(self.knowledge.tasks.len());
        for task in &self.knowledge.tasks {
            let Some((_, rows)) = abilities.iter().find(|(name, _)| name == task.name()) else {
                let reason = format!("no ability matrix for task \"{}\"", task.name());
                return Self::refuse(ctx, robot, reason);
            };
            match Matrix::from_rows(rows, &format!("abilities for task \"{}\"", task.name())) {
                Ok(m) => matrices.push(m),
                Err(e) => return Self::refuse(ctx, robot, e.to_string()),
            }
        }
        let mut trial = self.problem.clone();
        if let Err(e) = trial.add_robot(self.robot_for(robot, &matrices)) {
            return Self::refuse(ctx, robot, e.to_string());
        }
        let new_index = trial.robots().len() - 1;
        let strategy = self.strategy().to_owned();
        let mut shortfalls = Vec::new();
        for (t, task) in trial.tasks().iter().enumerate() {
            let have = trial.robots()[new_index].abilities(t);
            match trial
                .qualification()
                .check(trial.abilities(), task.requirements(), have)
            {
                None => shortfalls.clear(),
                Some(s) => {
                    let ability = s.ability.map_or("the weighted sum".to_owned(), |a| {
                        trial.abilities().names()[a].clone()
                    });
                    shortfalls.push(format!(
                        "{}: stage {} needs {ability} {}, has {}",
                        task.name(),
                        s.stage,
                        s.required,
                        s.available
                    ));
                }
            }
            if shortfalls.is_empty() {
                break;
            }
        }
        if !shortfalls.is_empty() {
            let reason = format!(
                "not qualified for any task of strategy \"{strategy}\" ({})",
                shortfalls.join("; ")
            );
            return Self::refuse(ctx, robot, reason);
        }
        let mut views = self.views.clone();
        views.clear();
        views.extend(self.problem_robots.iter().map(|id| self.members[id].view));
        views.push(RobotView {
            id: robot,
            pose,
            health,
        });
        let mut assigner = self.assigner.clone();
        let assignment = match self
            .evaluate(&trial, &views)
            .and_then(|e| assigner.reassign(&trial, &e))
        {
            Ok(a) => a,
            Err(e) => return Self::refuse(ctx, robot, e.to_string()),
        };
        let Some(task) = assignment.task_of(new_index) else {
            let reason = format!(
                "not needed: every task of strategy \"{strategy}\" is held by a robot with at \
                 least as much benefit"
            );
            return Self::refuse(ctx, robot, reason);
        };
        let role = trial.tasks()[task].name().to_owned();
        ctx.decide(format!("{robot} admitted as {role}"));
        self.members.insert(
            robot,
            Member {
                abilities: matrices,
                view: RobotView {
                    id: robot,
                    pose,
                    health,
                },
                last_heard: ctx.time(),
                lost: None,
                faulted: false,
            },
        );
        self.rebuild_or_report(ctx);
        self.reassign(ctx);
        let role = self.role_of(robot).or(Some(role));
        Self::reply(ctx, robot, MasterToReasoning::Admitted { role });
    }

    fn role_of(&self, robot: RobotId) -> Option<String> {
        self.roles
            .iter()
            .find(|(r, _)| *r == robot)
            .map(|(_, t)| t.clone())
    }

    fn apply_rules(&mut self, ctx: &mut Context<'_>) {
        let Some((_, rule)) = self.rules.evaluate(&self.facts) else {
            return;
        };
        match &rule.action {
            Action::Reassign => self.dirty = true,
            Action::Strategy(name) => {
                let Some(next) = self.rules.strategy_index(name) else {
                    return;
                };
                if next == self.strategy {
                    self.held_back = None;
                    return;
                }
                let ready = self
                    .last_change
                    .is_none_or(|t| ctx.time() - t >= self.rules.min_strategy_interval);
                let rule_name = rule.name.clone();
                if ready {
                    ctx.decide(format!(
                        "strategy {} -> {name} (rule \"{rule_name}\")",
                        self.rules.strategies[self.strategy].name
                    ));
                    self.strategy = next;
                    self.last_change = Some(ctx.time());
                    self.held_back = None;
                    self.rebuild_or_report(ctx);
                } else if self.held_back != Some(next) {
                    ctx.decide(format!(
                        "strategy change to {name} held back: less than {} s since the last",
                        self.rules.min_strategy_interval
                    ));
                    self.held_back = Some(next);
                }
            }
        }
    }
}

fn empty_matrix() -> Matrix {
    Matrix::from_rows::<[f64; 0]>(&[], "missing").expect("an empty matrix is valid")
}

impl Agent for MasterAgent {
    fn id(&self) -> AgentId {
        AgentId::Master
    }

    fn on_message(&mut self, envelope: &Envelope, ctx: &mut Context<'_>) {
        let (AgentId::Reasoning(robot), Message::ReasoningToMaster(message)) =
            (envelope.from, &envelope.message)
        else {
            return;
        };
        match message {
            ReasoningToMaster::Heartbeat { pose, health, .. } => {
                let Some(m) = self.members.get_mut(&robot) else {
                    return;
                };
                if m.faulted {
                    return;
                }
                m.last_heard = ctx.time();
                if pose.is_finite() {
                    m.view.pose = *pose;
                }
                if health.is_finite() {
                    m.view.health = health.clamp(0.0, 1.0);
                }
                if m.lost.take().is_some() {
                    ctx.decide(format!("{robot} back: rejoins and competes for roles"));
                    self.rebuild_or_report(ctx);
                    // Its own idea of its role is stale: tell it at once.
                    self.announce = true;
                }
            }
            ReasoningToMaster::Fault { reason } => {
                if let Some(m) = self.members.get_mut(&robot) {
                    m.faulted = true;
                }
                self.mark_lost(robot, format!("reported fault: {reason}"), ctx);
            }
            ReasoningToMaster::JoinRequest {
                abilities,
                health,
                pose,
            } => self.joins.push(JoinRequest {
                robot,
                abilities: abilities.clone(),
                health: *health,
                pose: *pose,
            }),
        }
    }

    fn on_tick(&mut self, ctx: &mut Context<'_>) {
        let now = ctx.time();
        let timeout = self.config.heartbeat_timeout;
        let late: Vec<(RobotId, f64)> = self
            .members
            .iter()
            .filter(|(_, m)| m.lost.is_none() && now - m.last_heard > timeout)
            .map(|(id, m)| (*id, now - m.last_heard))
            .collect();
        for (robot, silent) in late {
            self.mark_lost(robot, format!("no heartbeat for {silent:.3} s"), ctx);
        }
        for request in std::mem::take(&mut self.joins) {
            self.handle_join(request, ctx);
        }
        let alive = self.members.values().filter(|m| m.lost.is_none()).count();
        self.facts.set("robots_alive", alive as f64);
        self.facts
            .set("robots_lost", (self.members.len() - alive) as f64);
        self.facts.set(
            "tasks_unassigned",
            self.active.len().saturating_sub(self.roles.len()) as f64,
        );
        self.facts.set("time", now);
        self.facts.set("cycle", ctx.cycle() as f64);
        if let Some(source) = &mut self.fact_source {
            source.update(now, &mut self.facts);
        }
        self.apply_rules(ctx);
        let every = u64::from(self.config.reassign_every);
        if self.dirty || (every > 0 && ctx.cycle() % every == 0) {
            self.reassign(ctx);
        }
        let announce = u64::from(self.config.announce_every);
        if self.announce || (announce > 0 && ctx.cycle() % announce == 0) {
            self.announce = false;
            ctx.send(
                Recipient::Broadcast(AgentKind::Reasoning),
                Message::MasterToReasoning(MasterToReasoning::Roles {
                    strategy: self.strategy().to_owned(),
                    roles: self.roles.clone(),
                }),
            );
        }
    }

    fn record(&self, record: &mut AgentRecord) {
        record.strategy = Some(self.strategy().to_owned());
        record.assignment.clone_from(&self.roles);
        record.lost.extend(
            self.members
                .iter()
                .filter(|(_, m)| m.lost.is_some())
                .map(|(id, _)| *id),
        );
    }
}
