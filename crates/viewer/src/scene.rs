//! What the page draws: a header with the field's walls, and frames. Replays and shooting
//! trials become a [`Scene`]; live matches send the same header and one frame at a time.

use hymas_lab::protocol::{DefenderPhase, Reason, TraceFrame, TrialRecord};
use hymas_lab::store::Store;
use hymas_sim::{
    Annotations, FieldGeometry, League, Lineup, PlayerId, REPLAY_FORMAT_VERSION, RefereeEvent,
    Replay, ReplayFrame, ReplayHeader, RobotState, RoleLabel, Side, Team, WallShape, WorldState,
};
use serde::Serialize;

use crate::error::Result;

/// A header as the page takes it: the replay header and the walls to draw.
#[derive(Debug, Clone, Serialize)]
pub struct SceneHeader {
    /// The replay header.
    pub header: ReplayHeader,
    /// The field's solid boundary ([`FieldGeometry::walls`]).
    pub walls: Vec<WallShape>,
}

impl SceneHeader {
    /// The header with its field's walls.
    pub fn new(header: ReplayHeader) -> Self {
        let walls = header.field.walls();
        Self { header, walls }
    }
}

/// A whole recording for the page: header, frames and, for a shooting trial, the trial.
#[derive(Debug, Clone, Serialize)]
pub struct Scene {
    /// Header and walls.
    #[serde(flatten)]
    pub header: SceneHeader,
    /// Every frame, in order.
    pub frames: Vec<ReplayFrame>,
    /// Set when the scene is a re-simulated shooting trial.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trial: Option<TrialSummary>,
}

impl From<Replay> for Scene {
    fn from(replay: Replay) -> Self {
        Self {
            header: SceneHeader::new(replay.header),
            frames: replay.frames,
            trial: None,
        }
    }
}

/// A shooting trial as stored and as re-simulated, and the shot to draw.
#[derive(Debug, Clone, Serialize)]
pub struct TrialSummary {
    /// The experiment's id.
    pub experiment: i64,
    /// The trial's index.
    pub index: u64,
    /// The chosen shot angle theta_s (rad), relative to the line to the goal centre.
    pub theta_s: f64,
    /// The shot's heading in the field frame (rad).
    pub heading: f64,
    /// The predicted ball path: a straight line from the ball along the heading to the
    /// goal line or a wall, ignoring defenders.
    pub predicted: Vec<[f64; 2]>,
    /// Stored outcome: goal or not, and why.
    pub stored_success: bool,
    /// Stored reason.
    pub stored_reason: Reason,
    /// Re-run outcome.
    pub rerun_success: bool,
    /// Re-run reason.
    pub rerun_reason: Reason,
    /// Whether the re-run reached the stored outcome (same success and reason).
    pub reproduced: bool,
}

/// Re-simulates trial `index` of `experiment` from `store` and builds its scene.
pub fn trial_scene(store: &Store, experiment: i64, index: u64) -> Result<Scene> {
    let (stored, rerun) = hymas_lab::experiments::replay_trial(store, experiment, index)?;
    let meta = store.experiment(experiment)?.meta;
    let config = hymas_lab::experiments::ExperimentConfig::from_json(&meta.config)?;
    let arena = config.arena()?;
    let field = arena.field().clone();
    let trace = rerun.trace.clone().unwrap_or_default();
    let events = rerun.events.clone().unwrap_or_default();
    let start = trace.first().map_or([0.0, 0.0], |f| f.ball);
    let heading = hymas_team::shooting::shot_heading(&field, start, rerun.theta_s);
    let lineup = Lineup {
        blue: vec!["attacker".to_owned()],
        yellow: vec!["defender".to_owned(); 2],
    };
    let header = ReplayHeader {
        format_version: REPLAY_FORMAT_VERSION,
        program: format!("hymas-viewer {}", env!("CARGO_PKG_VERSION")),
        title: format!("shooting trial {index} of experiment {experiment} (re-simulated)"),
        league: League::Middle,
        field: field.clone(),
        lineup,
        blue_defends: Side::Left,
        control_hz: arena.sim_config().physics.control_hz,
        seed: meta.seed,
    };
    let frames = trace_frames(&trace, &events);
    let summary = TrialSummary {
        experiment,
        index,
        theta_s: rerun.theta_s,
        heading,
        predicted: predicted_path(&field, start, heading),
        stored_success: stored.success,
        stored_reason: stored.reason,
        rerun_success: rerun.success,
        rerun_reason: rerun.reason,
        reproduced: same_outcome(&stored, &rerun),
    };
    Ok(Scene {
        header: SceneHeader::new(header),
        frames,
        trial: Some(summary),
    })
}

fn same_outcome(stored: &TrialRecord, rerun: &TrialRecord) -> bool {
    stored.success == rerun.success && stored.reason == rerun.reason
}

/// The straight line from `from` along `heading` until it leaves the field's rectangle
/// (or reaches the goal line at the right end).
fn predicted_path(field: &FieldGeometry, from: [f64; 2], heading: f64) -> Vec<[f64; 2]> {
    let (dx, dy) = (heading.cos(), heading.sin());
    let (hx, hy) = (field.length / 2.0, field.width / 2.0);
    let mut t = f64::INFINITY;
    if dx.abs() > 1e-12 {
        t = t.min(((if dx > 0.0 { hx } else { -hx }) - from[0]) / dx);
    }
    if dy.abs() > 1e-12 {
        t = t.min(((if dy > 0.0 { hy } else { -hy }) - from[1]) / dy);
    }
    let t = if t.is_finite() { t.max(0.0) } else { 0.0 };
    vec![from, [from[0] + t * dx, from[1] + t * dy]]
}

fn phase_name(phase: DefenderPhase) -> &'static str {
    match phase {
        DefenderPhase::Facing => "defender: facing",
        DefenderPhase::Turning => "defender: turning",
        DefenderPhase::Intercepting => "defender: intercepting",
    }
}

fn robot(id: PlayerId, robot_type: &str, pose: hymas_sim::Pose) -> RobotState {
    RobotState {
        id,
        robot_type: robot_type.to_owned(),
        pose,
        velocity: [0.0, 0.0],
        angular_velocity: 0.0,
        command: Default::default(),
        wheel_speeds: Default::default(),
        condition: Default::default(),
    }
}

/// Turns a trial's trace into replay frames: roles from the defenders' stages, a note at
/// each stage change, each referee event on the first frame at or after its time.
fn trace_frames(trace: &[TraceFrame], events: &[RefereeEvent]) -> Vec<ReplayFrame> {
    let attacker = PlayerId::new(Team::Blue, 0);
    let defenders = [
        PlayerId::new(Team::Yellow, 0),
        PlayerId::new(Team::Yellow, 1),
    ];
    let mut pending: Vec<RefereeEvent> = events.to_vec();
    let mut previous: Option<[DefenderPhase; 2]> = None;
    let mut frames = Vec::with_capacity(trace.len());
    for (step, frame) in trace.iter().enumerate() {
        let last = step + 1 == trace.len();
        let (due, later): (Vec<_>, Vec<_>) = pending
            .into_iter()
            .partition(|e| e.time() <= frame.time + 1e-9 || last);
        pending = later;
        let mut notes = Vec::new();
        for (i, phase) in frame.phases.iter().enumerate() {
            if previous.is_none_or(|p| p[i] != *phase) {
                notes.push(format!("{}: {}", defenders[i], phase_name(*phase)));
            }
        }
        previous = Some(frame.phases);
        let mut roles = vec![RoleLabel {
            robot: attacker,
            role: "attacker".to_owned(),
        }];
        for (i, id) in defenders.into_iter().enumerate() {
            roles.push(RoleLabel {
                robot: id,
                role: phase_name(frame.phases[i]).to_owned(),
            });
        }
        let robots = vec![
            robot(attacker, "attacker", frame.attacker),
            robot(defenders[0], "defender", frame.defenders[0]),
            robot(defenders[1], "defender", frame.defenders[1]),
        ];
        frames.push(ReplayFrame {
            state: WorldState {
                step: step as u64,
                time: frame.time,
                ball: hymas_sim::BallState {
                    position: frame.ball,
                    velocity: [0.0, 0.0],
                },
                robots,
            },
            vision: None,
            events: due,
            annotations: Annotations {
                roles,
                paths: Vec::new(),
                notes,
            },
        });
    }
    frames
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_predicted_path_ends_on_the_goal_line_for_a_straight_shot() {
        let field = FieldGeometry::middle_league();
        let path = predicted_path(&field, [0.5, 0.0], 0.0);
        assert_eq!(path[1], [field.length / 2.0, 0.0]);
        let up = predicted_path(&field, [0.0, 0.0], std::f64::consts::FRAC_PI_2);
        assert!((up[1][1] - field.width / 2.0).abs() < 1e-12);
    }

    #[test]
    fn trace_frames_carry_roles_stage_notes_and_every_event() {
        let pose = hymas_sim::Pose::new(0.0, 0.0, 0.0);
        let frame = |time, phase| TraceFrame {
            time,
            ball: [time, 0.0],
            attacker: pose,
            defenders: [pose, pose],
            phases: [phase, DefenderPhase::Facing],
        };
        let trace = [
            frame(0.0, DefenderPhase::Facing),
            frame(0.1, DefenderPhase::Turning),
            frame(0.2, DefenderPhase::Turning),
        ];
        let events = [
            RefereeEvent::Timeout { time: 0.15 },
            RefereeEvent::Timeout { time: 9.0 },
        ];
        let frames = trace_frames(&trace, &events);
        assert_eq!(frames.len(), 3);
        assert_eq!(frames[0].annotations.notes.len(), 2);
        assert_eq!(
            frames[1].annotations.notes,
            vec!["yellow:0: defender: turning"]
        );
        assert_eq!(
            frames[2].events.len(),
            2,
            "late events land on the last frame"
        );
        assert_eq!(frames[1].annotations.roles[1].role, "defender: turning");
    }
}
