//! A seeded random-wheel game: every robot drives with random wheel speeds, new ones every
//! half second, for a while. It exercises the whole simulator (walls, contacts, camera,
//! referee) with no team in the loop; `hymas sim run` prints it.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use crate::config::SimConfig;
use crate::error::Result;
use crate::field::League;
use crate::lineup::Lineup;
use crate::player::PlayerId;
use crate::referee::RefereeEvent;
use crate::robot::WheelCommand;
use crate::state::WorldState;
use crate::world::World;

/// How often each robot picks new random wheel speeds (s).
const WHEEL_PERIOD: f64 = 0.5;
/// Seed stream of the wheel speeds; the camera uses its own.
const WHEEL_STREAM: u64 = 2;

/// What a random-wheel game ends with.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RandomRun {
    /// The seed of the wheel speeds and the camera noise.
    pub seed: u64,
    /// Simulated seconds.
    pub seconds: f64,
    /// Camera frames the simulated camera dropped.
    pub frames_dropped: u64,
    /// The state at the end.
    pub final_state: WorldState,
    /// Every referee event, in order.
    pub events: Vec<RefereeEvent>,
}

impl RandomRun {
    /// Plays `team_size` robots a side in `league` for `seconds` of simulated time.
    pub fn play(
        config: &SimConfig,
        league: League,
        team_size: usize,
        seed: u64,
        seconds: f64,
    ) -> Result<Self> {
        let mut world = World::new(config, league, &Lineup::uniform(team_size), seed)?;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(WHEEL_STREAM);
        let control_hz = config.physics.control_hz;
        let steps = (seconds * control_hz).round() as u64;
        let period = (WHEEL_PERIOD * control_hz).round().max(1.0) as u64;
        let ids: Vec<PlayerId> = world.state().robots.iter().map(|r| r.id).collect();
        let mut commands: Vec<(PlayerId, WheelCommand)> = Vec::new();
        let mut events = Vec::new();
        let mut frames_dropped = 0;
        let mut state = world.state();
        for step in 0..steps {
            if step % period == 0 {
                commands.clear();
                for &id in &ids {
                    let top = world.robot_type(id)?.max_wheel_speed;
                    let left = rng.random_range(-top..=top);
                    let right = rng.random_range(-top..=top);
                    commands.push((id, WheelCommand::new(left, right)));
                }
            }
            let output = world.step(&commands)?;
            frames_dropped += u64::from(output.vision.is_none());
            events.extend(output.events);
            state = output.state;
        }
        Ok(Self {
            seed,
            seconds: state.time,
            frames_dropped,
            final_state: state,
            events,
        })
    }
}
