//! What the league's tests share: an arena of the small field, 3 a side.

use hymas_league::{
    Arena, ArenaConfig, FIRASIM_WHEEL_RADIUS, FlowTimings, RefereeMode, Replacements,
};
use hymas_sim::{League, SimConfig};

/// A minute's match on the small field, seed 1, in lockstep's timings.
pub fn arena(referee: RefereeMode, replacements: Replacements) -> Arena {
    Arena::new(ArenaConfig {
        sim: SimConfig::default(),
        league: League::Small,
        team_size: 3,
        seed: 1,
        wheel_radius: FIRASIM_WHEEL_RADIUS,
        duration: 60.0,
        referee,
        timings: FlowTimings::LOCKSTEP,
        replacements,
    })
    .expect("the defaults make an arena")
}
