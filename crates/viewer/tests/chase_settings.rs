//! The chase's settings come from any page: an impossible team size is an error, found
//! before anything is allocated for it (10^14 robots used to abort the server).

use hymas_sim::{League, SimConfig};
use hymas_viewer::{ChaseMatch, MatchSettings};

fn settings(team_size: usize) -> MatchSettings {
    MatchSettings {
        league: League::Small,
        team_size,
        seed: 1,
        failures: String::new(),
        teams: "chase".into(),
    }
}

#[test]
fn a_team_size_outside_1_to_11_is_refused_not_allocated() {
    for size in [0, 12, 100_000_000_000_000, usize::MAX] {
        let Err(error) = ChaseMatch::new(&SimConfig::default(), &settings(size)) else {
            panic!("team size {size} accepted");
        };
        assert!(error.to_string().contains("team_size"), "{error}");
    }
    assert!(ChaseMatch::new(&SimConfig::default(), &settings(11)).is_ok());
}
