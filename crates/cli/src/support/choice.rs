//! Flags whose value is one of a library type's values, written in the type's own text form
//! (`FromStr` and `Display`, defined beside the type) and listed with a line of help each
//! in `--help`. The help is the command line's; the spelling is the library's.

use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use hymas_lab::policies::PolicyKind;
use hymas_lab::protocol::Split;
use hymas_league::{Mode, RefereeMode, Replacements};
use hymas_sim::{League, Team};
use hymas_team::matches::TeamKind;
use hymas_team::shooting::PaperVariant;

/// A library type a flag can take by name.
pub(crate) trait Choice: Copy + Send + Sync + std::str::FromStr + 'static {
    /// Every value, in the order `--help` lists them.
    fn all() -> &'static [Self];
    /// The value's text form, which `FromStr` reads back.
    fn name(self) -> &'static str;
    /// What the value means, for `--help`.
    fn help(self) -> &'static str;
}

/// The parser of a flag written in `T`'s text form (`blue:2@30s`), for clap's
/// `value_parser`: `T`'s own parser, whose error clap reports as the flag's.
pub(crate) fn text_form<T: std::str::FromStr>(text: &str) -> Result<T, T::Err> {
    text.parse()
}

/// The parser of a flag taking any value of `T`.
pub(crate) fn choice<T: Choice>() -> impl TypedValueParser<Value = T> {
    choice_of(T::all())
}

/// The parser of a flag taking one of `values`.
pub(crate) fn choice_of<T: Choice>(values: &'static [T]) -> impl TypedValueParser<Value = T> {
    let possible = values
        .iter()
        .map(|value| PossibleValue::new(value.name()).help(value.help()));
    PossibleValuesParser::new(possible).map(|name| {
        name.parse::<T>()
            .unwrap_or_else(|_| unreachable!("a possible value is the text form of a value"))
    })
}

/// The sides the command line can play: an external one is played from Python.
pub(crate) const PLAYED_BY_HYMAS: [TeamKind; 2] = [TeamKind::Hymas, TeamKind::Simple];

/// `Choice` for each type, its `--help` line by value.
macro_rules! choices {
    ($($type:ident: $help:expr;)+) => {
        $(impl Choice for $type {
            fn all() -> &'static [Self] {
                &$type::ALL
            }
            fn name(self) -> &'static str {
                $type::name(self)
            }
            fn help(self) -> &'static str {
                let help: fn($type) -> &'static str = $help;
                help(self)
            }
        })+
    };
}

choices! {
    League: |league| match league {
        League::Middle => "FIRA MiroSot middle league, 2.20 x 1.80 m, 5 a side",
        League::Small => "Small league (IEEE Very Small Size), 1.50 x 1.30 m, 3 a side",
    };
    Team: |team| match team {
        Team::Blue => "Blue: defends the left goal (negative x), as in FIRASim",
        Team::Yellow => "Yellow: defends the right goal",
    };
    TeamKind: |kind| match kind {
        TeamKind::Hymas => "The paper's architecture: master, reasoning and actuator agents",
        TeamKind::Simple => "Every robot chases the ball",
        TeamKind::External => "Played from Python (hymas.match), not from the command line",
    };
    Mode: |mode| match mode {
        Mode::Realtime => "60 steps a second of wall time (times --speed), as FIRASim",
        Mode::Sync => "A step waits for a command, up to ten ticks (FIRASim's SyncWithPython)",
        Mode::Lockstep => {
            "A step runs as soon as every connected team has sent its commands: full speed"
        }
    };
    RefereeMode: |referee| match referee {
        RefereeMode::Internal => "hymas's referee, speaking VSSReferee's protocol",
        RefereeMode::External => {
            "An external referee (VSSReferee) sends replacements; goals are still counted"
        }
        RefereeMode::Off => "No set pieces at all",
    };
    Replacements: |replacements| match replacements {
        Replacements::Referee => "The referee's: a team's are refused while hymas's referee runs",
        Replacements::Any => "Anyone's, even while hymas's referee runs",
    };
    PolicyKind: PolicyKind::description;
    PaperVariant: PaperVariant::description;
    Split: |split| match split {
        Split::Collection => "The collection's scenarios, which the models learned from",
        Split::Evaluation => "Fresh scenarios no model has seen",
        Split::Calibration => "The scenarios that tuned the defenders' speed",
    };
}
