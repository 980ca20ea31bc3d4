//! `--league` and `--team-size`, which mean the same in every command.

use clap::Args;
use hymas_sim::{League, SimConfig};

use crate::support::choice::choice;

/// Which field, and how many robots a side.
#[derive(Debug, Clone, Args)]
pub struct LeagueArgs {
    /// The league [default: the config's `sim.league`, middle].
    #[arg(long, value_parser = choice::<League>())]
    pub league: Option<League>,
    /// Robots per team, 1 to 11 [default: the league's `team_size`].
    #[arg(long, value_parser = clap::value_parser!(u8).range(1..=11))]
    pub team_size: Option<u8>,
}

impl LeagueArgs {
    /// The league and team size these flags choose under `config`.
    pub fn resolve(&self, config: &SimConfig) -> (League, usize) {
        let league = self.league.unwrap_or(config.league);
        (league, team_size(config, league, self.team_size))
    }
}

/// The robots a side: `--team-size` when given, else the league's `team_size` in `config`.
pub fn team_size(config: &SimConfig, league: League, flag: Option<u8>) -> usize {
    flag.map_or(config.league_spec(league).team_size, usize::from)
}
