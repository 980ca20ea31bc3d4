//! `--league` and `--team-size`, which mean the same in every command.

use clap::{Args, ValueEnum};
use hymas_sim::{League, SimConfig};

/// The league flag's values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum LeagueName {
    /// FIRA MiroSot middle league, 2.20 x 1.80 m, 5 a side.
    Middle,
    /// Small league (IEEE Very Small Size), 1.50 x 1.30 m, 3 a side.
    Small,
}

/// Which field, and how many robots a side.
#[derive(Debug, Clone, Args)]
pub struct LeagueArgs {
    /// The league [default: the config's `sim.league`, middle].
    #[arg(long, value_enum)]
    pub league: Option<LeagueName>,
    /// Robots per team, 1 to 11 [default: the league's `team_size`].
    #[arg(long, value_parser = clap::value_parser!(u8).range(1..=11))]
    pub team_size: Option<u8>,
}

impl From<LeagueName> for League {
    fn from(name: LeagueName) -> Self {
        match name {
            LeagueName::Middle => League::Middle,
            LeagueName::Small => League::Small,
        }
    }
}

impl LeagueArgs {
    /// The league and team size these flags choose under `config`.
    pub fn resolve(&self, config: &SimConfig) -> (League, usize) {
        let league = self.league.map_or(config.league, League::from);
        let size = self
            .team_size
            .map_or(config.league_spec(league).team_size, usize::from);
        (league, size)
    }
}
