//! The master agent: the team's global knowledge base (static knowledge, strategies,
//! rational rules), role assignment through `hymas-roles`, heartbeat monitoring and the
//! join protocol, and learning from the team's experience.

mod benefit;
mod config;
mod join;
mod knowledge;
mod learning;

pub use benefit::{BenefitModel, RobotView};
pub use config::MasterConfig;
pub use knowledge::TeamKnowledge;
pub use learning::Learning;

use std::collections::BTreeMap;

use hymas_geom::Pose;
use hymas_roles::{Matrix, Problem, Robot, RoleAssigner, Task};

use crate::agent::Agent;
use crate::check::in_range;
use crate::context::Context;
use crate::error::Result;
use crate::id::{AgentId, AgentKind, Recipient, RobotId};
use crate::message::{Envelope, MasterToReasoning, Message, ModelUpdate, ReasoningToMaster};
use crate::rules::{Action, FactSource, Facts, RuleBook};
use crate::trace::{KindRecord, MasterRecord};
use crate::transport::Presence;
use join::{JoinRequest, ability_matrices, qualification_shortfalls};

#[derive(Debug, Clone)]
struct Member {
    abilities: Vec<Matrix>,
    view: RobotView,
    last_heard: f64,
    lost: Option<String>,
    faulted: bool,
    /// Its agents whose processes the network saw vanish; heartbeats are ignored until
    /// they are back (an actuator's death leaves its reasoning agent beating).
    gone: Vec<AgentKind>,
}

/// The master agent.
pub struct MasterAgent {
    knowledge: TeamKnowledge,
    rules: RuleBook,
    config: MasterConfig,
    benefit: Box<dyn BenefitModel>,
    fact_source: Option<Box<dyn FactSource>>,
    learning: Option<Box<dyn Learning>>,
    /// The last model shared, sent again to each robot admitted after it.
    model: Option<ModelUpdate>,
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
    /// Whether a tick has run: the founders count as heard at the first one, so a master
    /// started late (a restart, another process) gives them a full heartbeat timeout.
    ticked: bool,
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
                    gone: Vec::new(),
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
            learning: None,
            model: None,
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
            ticked: false,
        };
        master.rebuild()?;
        Ok(master)
    }

    /// The same master with a source of team facts for the rules.
    pub fn with_fact_source(mut self, source: Box<dyn FactSource>) -> Self {
        self.fact_source = Some(source);
        self
    }

    /// The same master learning with `learning` from its reasoning agents' reports.
    pub fn with_learning(mut self, learning: Box<dyn Learning>) -> Self {
        self.learning = Some(learning);
        self
    }

    /// The version of the last model shared, if any.
    pub fn model_version(&self) -> Option<u32> {
        self.model.as_ref().map(|m| m.version)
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
        if self.members.contains_key(&request.robot) {
            return self.rejoin(&request, ctx);
        }
        let JoinRequest {
            robot,
            health,
            pose,
            ..
        } = request;
        let (matrices, role) = match self.trial_admission(&request) {
            Ok(admission) => admission,
            Err(reason) => return Self::refuse(ctx, robot, reason),
        };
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
                gone: Vec::new(),
            },
        );
        self.rebuild_or_report(ctx);
        self.reassign(ctx);
        let role = self.role_of(robot).or(Some(role));
        Self::reply(ctx, robot, MasterToReasoning::Admitted { role });
        if let Some(model) = &self.model {
            Self::reply(ctx, robot, MasterToReasoning::Model(model.clone()));
        }
    }

    /// A member asking again (after a fault, say) is back.
    fn rejoin(&mut self, request: &JoinRequest, ctx: &mut Context<'_>) {
        let robot = request.robot;
        let Some(m) = self.members.get_mut(&robot) else {
            return;
        };
        m.last_heard = ctx.time();
        m.view.pose = request.pose;
        m.view.health = request.health;
        // Asking proves its process is there (its token may be announced after).
        m.gone.clear();
        if m.lost.take().is_some() {
            m.faulted = false;
            ctx.decide(format!("{robot} rejoins"));
            self.rebuild_or_report(ctx);
            self.reassign(ctx);
        }
        let role = self.role_of(robot);
        Self::reply(ctx, robot, MasterToReasoning::Admitted { role });
    }

    /// A newcomer's ability matrices and the role a trial assignment with it gives it, or
    /// why it is refused: the team is full, its report is not valid, it qualifies for no
    /// task of the strategy, or every task is held by a robot with at least its benefit.
    fn trial_admission(
        &self,
        request: &JoinRequest,
    ) -> std::result::Result<(Vec<Matrix>, String), String> {
        let JoinRequest {
            robot,
            ref abilities,
            health,
            pose,
        } = *request;
        let alive = self.members.values().filter(|m| m.lost.is_none()).count();
        if alive >= self.config.max_team {
            return Err(format!("the team is full ({alive} robots)"));
        }
        if !(in_range(health, 0.0, 1.0) && pose.is_finite()) {
            return Err(format!("health {health} or pose is not valid"));
        }
        let matrices = ability_matrices(&self.knowledge.tasks, abilities)?;
        let mut trial = self.problem.clone();
        trial
            .add_robot(self.robot_for(robot, &matrices))
            .map_err(|e| e.to_string())?;
        let new_index = trial.robots().len() - 1;
        let strategy = self.strategy().to_owned();
        let shortfalls = qualification_shortfalls(&trial, new_index);
        if !shortfalls.is_empty() {
            return Err(format!(
                "not qualified for any task of strategy \"{strategy}\" ({})",
                shortfalls.join("; ")
            ));
        }
        let mut views: Vec<RobotView> = self
            .problem_robots
            .iter()
            .map(|id| self.members[id].view)
            .collect();
        views.push(RobotView {
            id: robot,
            pose,
            health,
        });
        let mut assigner = self.assigner.clone();
        let assignment = self
            .evaluate(&trial, &views)
            .and_then(|e| assigner.reassign(&trial, &e))
            .map_err(|e| e.to_string())?;
        let Some(task) = assignment.task_of(new_index) else {
            return Err(format!(
                "not needed: every task of strategy \"{strategy}\" is held by a robot with at \
                 least as much benefit"
            ));
        };
        Ok((matrices, trial.tasks()[task].name().to_owned()))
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

    /// Shares the model the learning has ready, if any, with every reasoning agent.
    fn share_model(&mut self, ctx: &mut Context<'_>) {
        let Some(learning) = &mut self.learning else {
            return;
        };
        let Some(model) = learning.poll(ctx.cycle(), ctx.time()) else {
            return;
        };
        ctx.decide(format!("model {} shared", model.version));
        ctx.send(
            Recipient::Broadcast(AgentKind::Reasoning),
            Message::MasterToReasoning(MasterToReasoning::Model(model.clone())),
        );
        self.model = Some(model);
    }
}

impl MasterAgent {
    /// Takes the ability matrices the learning revised; a member's that do not fit the
    /// tasks are refused, and its old ones kept.
    fn revise_abilities(&mut self, ctx: &mut Context<'_>) {
        let Some(learning) = &mut self.learning else {
            return;
        };
        let revised = learning.revised_abilities();
        if revised.is_empty() {
            return;
        }
        let tasks = self.knowledge.tasks.len();
        for (robot, matrices) in revised {
            let Some(member) = self.members.get_mut(&robot) else {
                continue;
            };
            if matrices.len() != tasks {
                ctx.decide(format!(
                    "abilities of {robot} not revised: {} matrices for {tasks} tasks",
                    matrices.len()
                ));
                continue;
            }
            member.abilities = matrices;
            ctx.decide(format!("abilities of {robot} revised from experience"));
        }
        self.rebuild_or_report(ctx);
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
                if m.faulted || !m.gone.is_empty() {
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
            ReasoningToMaster::Experience(experience) => {
                if let Some(learning) = &mut self.learning {
                    learning.observe(robot, experience);
                }
            }
        }
    }

    /// A member's agent vanished from the network: lost at once, without waiting for the
    /// heartbeat timeout; back, it competes again from its next heartbeat.
    fn on_presence(&mut self, presence: &Presence, ctx: &mut Context<'_>) {
        let agent = presence.agent;
        let Some(robot) = agent.robot() else {
            return;
        };
        let Some(m) = self.members.get_mut(&robot) else {
            return;
        };
        let kind = agent.kind();
        if presence.alive {
            m.gone.retain(|k| *k != kind);
            return;
        }
        if !m.gone.contains(&kind) {
            m.gone.push(kind);
        }
        self.mark_lost(robot, format!("{agent} process gone"), ctx);
    }

    fn on_tick(&mut self, ctx: &mut Context<'_>) {
        let now = ctx.time();
        if !self.ticked {
            self.ticked = true;
            for m in self.members.values_mut() {
                m.last_heard = m.last_heard.max(now);
            }
        }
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
        self.share_model(ctx);
        self.revise_abilities(ctx);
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

    fn record(&self) -> KindRecord {
        KindRecord::Master(MasterRecord {
            strategy: self.strategy().to_owned(),
            assignment: self.roles.clone(),
            lost: self
                .members
                .iter()
                .filter(|(_, m)| m.lost.is_some())
                .map(|(id, _)| *id)
                .collect(),
            model_version: self.model_version(),
        })
    }
}
