//! The hymas side: the paper's architecture. A master agent and, per robot, a reasoning
//! and an actuator agent run under a [`Lockstep`] runtime of the side's own, whose world is
//! a port the side fills with percepts and empties of wheel commands each cycle.

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, PoisonError};

use hymas_agents::{
    AgentId, AgentRecord, InProcess, Learning, LinkFaults, Lockstep, Percept, WheelSpeeds,
};
use hymas_sim::{PlannedPath, PlayerId, Pose, RobotType, RoleLabel, Team, WheelCommand, World};

use crate::convert::{agent_id, player_id};
use crate::decision::SoccerPolicy;
use crate::error::Result;
use crate::learning::{
    AttackLearner, AttackMeter, AttackRecord, LearningTally, ShotLearner, ShotLog, TeamLearning,
};
use crate::master::{Role, master_agent, robot_agents_with, team_percepts};
use crate::matches::report::SideTally;
use crate::matches::setup::TeamConfig;
use crate::matches::side::{LearningStart, MatchSide, SideContext, SideInput, SideOutput};
use crate::perception::SharedView;
use crate::shooting::{ShotDecision, ShotPhysics};

/// The port between the side's runtime and the match: percepts in, wheels out.
#[derive(Default)]
struct Port {
    percepts: BTreeMap<u32, Percept>,
    wheels: BTreeMap<u32, WheelSpeeds>,
}

impl hymas_agents::World for Port {
    fn sense(&mut self, robot: hymas_agents::RobotId, percept: &mut Percept) -> bool {
        match self.percepts.get(&robot.0) {
            Some(p) => {
                percept.clone_from(p);
                true
            }
            None => false,
        }
    }
    fn actuate(&mut self, robot: hymas_agents::RobotId, wheels: WheelSpeeds) {
        self.wheels.insert(robot.0, wheels);
    }
    fn step(&mut self, _dt: f64) {}
}

/// The architecture playing one side.
pub struct HymasSide {
    team: Team,
    view: SharedView,
    shot: Arc<dyn ShotDecision>,
    shot_log: ShotLog,
    runtime: Lockstep<Port>,
    roles: RoleWatch,
    failed: Vec<u8>,
    /// When the side learns: the master learner's half-time flag and its tally.
    learning: Option<(Arc<AtomicBool>, Arc<Mutex<LearningTally>>)>,
    /// Whether its robots learn to shoot, and the attacks its master learns from.
    shots_learned: bool,
    attacks: Option<Arc<Mutex<Vec<AttackRecord>>>>,
    /// How near the goal (m) its attackers shoot.
    shooting_range: f64,
}

/// What the side reads from its agents' records: roles, the assignment, and the counts.
struct RoleWatch {
    team: Team,
    /// Each reasoning agent's role, as last recorded while it lived.
    roles: BTreeMap<u8, Option<Role>>,
    assignment: Vec<(u8, Role)>,
    /// Failed robots that held a role, and when they failed, until the master drops them.
    pending: Vec<(u8, f64)>,
    tally: SideTally,
}

impl HymasSide {
    /// The side of `colour` in `world`: a master with the soccer knowledge and the agents
    /// of every robot, talking over links with the setup's loss and latency.
    pub fn new(context: &SideContext<'_>) -> Result<Self> {
        let SideContext {
            world,
            setup,
            colour,
            dt,
            ..
        } = *context;
        // Latency in whole control cycles, as the runtime delivers at cycle starts.
        let cycles = (setup.latency / dt).round() as u32;
        let salt = if colour == Team::Blue { 1 } else { 2 };
        let faults = LinkFaults {
            latency_cycles: [cycles, cycles],
            ..LinkFaults::lossy(setup.loss, setup.seed.wrapping_mul(31).wrapping_add(salt))
        };
        let transport = InProcess::with_faults(faults)?;
        let runtime = Lockstep::new(
            Port::default(),
            Box::new(transport),
            dt,
            setup.threads.max(1),
        )?;
        let mut side = Self {
            team: colour,
            view: context.view.clone(),
            shot: context.shot.clone(),
            shot_log: context.shot_log.clone(),
            runtime,
            roles: RoleWatch {
                team: colour,
                roles: BTreeMap::new(),
                assignment: Vec::new(),
                pending: Vec::new(),
                tally: SideTally::default(),
            },
            failed: Vec::new(),
            learning: None,
            shots_learned: false,
            attacks: None,
            shooting_range: context.team.attacker_range(),
        };
        side.add_master(context)?;
        for k in 0..setup.team_size {
            let robot_type = world.robot_type(PlayerId::new(colour, k as u8))?.clone();
            side.add_robot_agents(k as u8, &robot_type, false)?;
        }
        Ok(side)
    }

    fn add_master(&mut self, context: &SideContext<'_>) -> Result<()> {
        let SideContext {
            world, team, setup, ..
        } = *context;
        let mut members = Vec::new();
        for k in 0..setup.team_size {
            let robot_type = world.robot_type(PlayerId::new(self.team, k as u8))?;
            members.push((k as u8, robot_type.clone()));
        }
        let config = team.master_config(setup, self.team);
        let mut master = master_agent(&members, config, team, &self.view)?;
        if let Some(start) = context.learning {
            let learning = self.team_learning(context, &members, start)?;
            master = master.with_learning(Box::new(learning));
        }
        self.runtime.add(Box::new(master))?;
        Ok(())
    }

    /// The master's learning: the shot learner, the attack learner, or both, as
    /// `[team.learning]` says; both count in one tally.
    fn team_learning(
        &mut self,
        context: &SideContext<'_>,
        members: &[(u8, RobotType)],
        start: &LearningStart,
    ) -> Result<TeamLearning> {
        let SideContext { world, team, .. } = *context;
        let (half_time, tally, shots): (_, _, Option<Box<dyn Learning>>) = if team.learning.shots {
            let learner = Self::learner(world, team, self.team, start)?;
            (
                learner.half_time_flag(),
                learner.tally(),
                Some(Box::new(learner)),
            )
        } else {
            (Arc::default(), Arc::default(), None)
        };
        self.shots_learned = shots.is_some();
        let attackers = team.learning.attackers.then(|| {
            let learner =
                AttackLearner::for_team(team, members, start.attacks.clone(), tally.clone());
            self.attacks = Some(learner.seen());
            learner
        });
        self.learning = Some((half_time, tally));
        Ok(TeamLearning { shots, attackers })
    }

    /// The master's learner, for shots against the opponents' robots on this field.
    fn learner(
        world: &World,
        team: &TeamConfig,
        colour: Team,
        start: &LearningStart,
    ) -> Result<ShotLearner> {
        let opponent = world.robot_type(PlayerId::new(colour.opponent(), 0))?;
        let physics = ShotPhysics::for_match(
            world.field(),
            &world.config().ball,
            opponent,
            team.learning.shot_speed,
        );
        let experience = start.experience.clone();
        Ok(match &start.ahead {
            Some((ahead, next_seed)) => ShotLearner::in_series(
                team.learning,
                physics,
                (start.seed, *next_seed),
                experience,
                ahead,
            ),
            None => ShotLearner::new(team.learning, physics, start.seed, experience),
        })
    }

    /// A robot's reasoning and actuator agents; a `candidate` asks the master to join.
    fn add_robot_agents(
        &mut self,
        number: u8,
        robot_type: &RobotType,
        candidate: bool,
    ) -> Result<()> {
        let shots = self.shot_log.robot(self.shot.clone(), number);
        let mut policy = if self.shots_learned {
            SoccerPolicy::learning(self.view.clone(), number, shots)
        } else {
            SoccerPolicy::new(self.view.clone(), number, shots.decision())
        }
        .with_shooting_range(self.shooting_range);
        if self.attacks.is_some() {
            policy = policy.with_attack_meter(AttackMeter::new(number));
        }
        let (reasoning, actuator) =
            robot_agents_with(number, robot_type, &self.view, policy, candidate)?;
        self.runtime.add(Box::new(reasoning))?;
        self.runtime.add(Box::new(actuator))?;
        Ok(())
    }

    /// Each teammate's pose, and the teammates within 0.3 m of it as contacts.
    fn sense(&mut self, input: &SideInput<'_>) {
        let percepts = team_percepts(input.model, self.team);
        let port = self.runtime.world_mut();
        port.percepts.clear();
        for (k, percept) in percepts {
            port.percepts.insert(u32::from(k), percept);
        }
    }
}

impl RoleWatch {
    /// Takes in one agent's record: the master's assignment, a living robot's role (a
    /// change counted), and when recorded, decisions and targets.
    fn read_record(
        &mut self,
        agent: &AgentRecord,
        output: &mut SideOutput,
        want_frame: bool,
    ) -> Result<()> {
        if want_frame {
            for d in &agent.decisions {
                output
                    .notes
                    .push(format!("{} {}: {d}", self.team, agent.id));
            }
        }
        match agent.id {
            AgentId::Master => {
                self.assignment = agent
                    .assignment()
                    .iter()
                    .map(|(r, name)| Ok((r.0 as u8, name.parse::<Role>()?)))
                    .collect::<Result<_>>()?;
            }
            AgentId::Reasoning(r) if agent.alive => {
                let role = agent.role().map(str::parse::<Role>).transpose()?;
                let number = r.0 as u8;
                let old = self.roles.get(&number).copied().flatten();
                if old != role {
                    if old.is_some() && role.is_some() {
                        self.tally.role_changes += 1;
                    }
                    self.roles.insert(number, role);
                }
                if want_frame && let Some(t) = agent.target() {
                    output.paths.push(PlannedPath {
                        robot: player_id(self.team, r),
                        points: vec![[t.x, t.y]],
                    });
                }
            }
            _ => {}
        }
        Ok(())
    }

    /// Joined robots' first roles, and how long until the master went on without each
    /// failed robot: its role then held by another robot, or left empty when the
    /// strategy's first tasks for the fewer robots left do not include it.
    fn follow_assignment(&mut self, time: f64) {
        let assignment = &self.assignment;
        for (number, role) in &mut self.tally.joined {
            if role.is_none() {
                *role = assignment
                    .iter()
                    .find(|(r, _)| r == number)
                    .map(|&(_, t)| t);
            }
        }
        let latencies = &mut self.tally.reassignment_latencies;
        self.pending.retain(|(number, at)| {
            let refilled = !assignment.is_empty() && assignment.iter().all(|(r, _)| r != number);
            if refilled {
                latencies.push(time - at);
            }
            !refilled
        });
    }
}

impl MatchSide for HymasSide {
    fn play(&mut self, input: &SideInput<'_>) -> Result<SideOutput> {
        self.sense(input);
        let mut output = SideOutput::default();
        let record = self.runtime.step();
        for agent in &record.agents {
            self.roles
                .read_record(agent, &mut output, input.want_frame)?;
        }
        self.roles.follow_assignment(input.time);
        if input.want_frame {
            for (&number, role) in &self.roles.roles {
                if let Some(role) = role {
                    output.roles.push(RoleLabel {
                        robot: PlayerId::new(self.team, number),
                        role: role.to_string(),
                    });
                }
            }
        }
        let team = self.team;
        let failed = &self.failed;
        output.commands = std::mem::take(&mut self.runtime.world_mut().wheels)
            .into_iter()
            .filter(|(k, _)| !failed.contains(&(*k as u8)))
            .map(|(k, w)| {
                (
                    PlayerId::new(team, k as u8),
                    WheelCommand::new(w.left, w.right),
                )
            })
            .collect();
        Ok(output)
    }

    fn robot_failed(&mut self, number: u8, time: f64) {
        self.failed.push(number);
        self.runtime.kill_robot(agent_id(number));
        if self.roles.assignment.iter().any(|(r, _)| *r == number) {
            self.roles.pending.push((number, time));
        }
    }

    fn robot_joined(&mut self, number: u8, robot_type: &RobotType, _pose: Pose) -> Result<()> {
        self.add_robot_agents(number, robot_type, true)?;
        self.roles.tally.joined.push((number, None));
        Ok(())
    }

    fn ends_changed(&mut self) {
        if let Some((half_time, _)) = &self.learning {
            half_time.store(true, Ordering::Relaxed);
        }
    }

    fn learning(&self) -> Option<LearningTally> {
        let (_, tally) = self.learning.as_ref()?;
        Some(tally.lock().unwrap_or_else(PoisonError::into_inner).clone())
    }

    fn attacks(&self) -> Vec<AttackRecord> {
        self.attacks.as_ref().map_or_else(Vec::new, |seen| {
            seen.lock().unwrap_or_else(PoisonError::into_inner).clone()
        })
    }

    fn roles(&self) -> Vec<(u8, Role)> {
        self.roles
            .roles
            .iter()
            .filter_map(|(&k, r)| r.map(|r| (k, r)))
            .collect()
    }

    fn assignment(&self) -> Vec<(u8, Role)> {
        self.roles.assignment.clone()
    }

    fn tally(&self) -> SideTally {
        self.roles.tally.clone()
    }
}
