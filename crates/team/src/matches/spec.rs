//! The text forms of a match's scheduled events, times and seed ranges, as the CLI's flags
//! and the viewer's fields give them and every report prints them: `blue:2@30s`,
//! `yellow@1.5m`, `20ms`, `1..50`. Each is read by one parser and written by one printer
//! that reads back to the same value. Errors quote the text and say what was expected; the
//! caller names the flag or field.

use std::fmt;
use std::str::FromStr;

use hymas_sim::{PlayerId, PlayerParseError, Team};
use serde::{Deserialize, Serialize};

use crate::check::in_range;

/// Why a spec does not parse.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SpecError {
    /// Not `TEAM:ROBOT@TIME`.
    #[error("\"{0}\" is not TEAM:ROBOT@TIME, for example blue:2@30s")]
    NotFailure(String),
    /// Not `TEAM@TIME`.
    #[error("\"{0}\" is not TEAM@TIME, for example blue@60s")]
    NotJoin(String),
    /// A colour other than blue or yellow.
    #[error("unknown team colour \"{0}\"; expected blue or yellow")]
    UnknownColour(String),
    /// Not a number with an optional unit.
    #[error("\"{0}\" is not a time such as 30s, 1.5m or 20ms")]
    NotTime(String),
    /// A negative, infinite or NaN time.
    #[error("\"{0}\" must be a finite time >= 0")]
    BadTime(String),
    /// A team other than the ones a side can be.
    #[error("unknown team \"{0}\"; the teams are hymas and simple")]
    UnknownTeam(String),
    /// Not `FIRST..LAST` or one number.
    #[error("\"{0}\" is not a range such as 1..50, or one number")]
    NotRange(String),
    /// Not `I/K` with `1 <= I <= K`.
    #[error("\"{0}\" is not a part I/K with I from 1 to K, such as 2/5")]
    NotPart(String),
}

fn parse_colour(s: &str) -> Result<Team, SpecError> {
    s.parse()
        .map_err(|_| SpecError::UnknownColour(s.to_owned()))
}

/// Seconds from `30s`, `1.5m`, `250ms` or a bare number of seconds; finite and >= 0.
pub fn parse_duration(s: &str) -> Result<f64, SpecError> {
    let s = s.trim();
    let (number, scale) = if let Some(n) = s.strip_suffix("ms") {
        (n, 1e-3)
    } else if let Some(n) = s.strip_suffix('s') {
        (n, 1.0)
    } else if let Some(n) = s.strip_suffix('m') {
        (n, 60.0)
    } else {
        (s, 1.0)
    };
    let value: f64 = number
        .parse()
        .map_err(|_| SpecError::NotTime(s.to_owned()))?;
    if !in_range(value, 0.0..) {
        return Err(SpecError::BadTime(s.to_owned()));
    }
    Ok(value * scale)
}

/// `seconds` as [`parse_duration`] reads it back exactly: `30s`, `1.5s`, `0.25s`.
pub fn format_duration(seconds: f64) -> String {
    format!("{seconds}s")
}

/// `who@time` split at the `@`, or `not` of the text when it has none.
fn split_time(s: &str, not: fn(String) -> SpecError) -> Result<(&str, &str), SpecError> {
    s.split_once('@').ok_or_else(|| not(s.to_owned()))
}

/// `blue:2@30s`: robot 2 of blue switches off 30 s into the match.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Failure {
    /// The robot's team.
    pub team: Team,
    /// Its number, from 0.
    pub number: u8,
    /// When (s).
    pub at: f64,
}

impl FromStr for Failure {
    type Err = SpecError;
    fn from_str(s: &str) -> Result<Self, SpecError> {
        let (who, at) = split_time(s, SpecError::NotFailure)?;
        let player: PlayerId = who.parse().map_err(|e| match e {
            PlayerParseError::UnknownColour(colour) => SpecError::UnknownColour(colour),
            PlayerParseError::NotPlayer(_) => SpecError::NotFailure(s.to_owned()),
        })?;
        Ok(Failure {
            team: player.team,
            number: player.number,
            at: parse_duration(at)?,
        })
    }
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let player = PlayerId::new(self.team, self.number);
        write!(f, "{player}@{}", format_duration(self.at))
    }
}

/// `blue@60s`: a new robot joins blue 60 s into the match.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Join {
    /// The team it joins.
    pub team: Team,
    /// When (s).
    pub at: f64,
}

impl FromStr for Join {
    type Err = SpecError;
    fn from_str(s: &str) -> Result<Self, SpecError> {
        let (team, at) = split_time(s, SpecError::NotJoin)?;
        Ok(Join {
            team: parse_colour(team)?,
            at: parse_duration(at)?,
        })
    }
}

impl fmt::Display for Join {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}@{}", self.team, format_duration(self.at))
    }
}

/// The two numbers of a pair of texts, or `bad` when either is not one.
fn numbers<T: FromStr>(
    (first, second): (&str, &str),
    bad: impl Fn() -> SpecError,
) -> Result<(T, T), SpecError> {
    Ok((
        first.parse().map_err(|_| bad())?,
        second.parse().map_err(|_| bad())?,
    ))
}

/// `1..50`: numbered things, the first and the last included (the seeds of a series, a run
/// of matches, shots or trials), as every series report has printed its seeds; `7..7` for
/// one, which `7` also reads as.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct IndexRange {
    /// The first.
    pub first: u64,
    /// The last, at least the first.
    pub last: u64,
}

impl IndexRange {
    /// The `count` numbers from `first` on; at least one.
    pub fn starting_at(first: u64, count: u64) -> Self {
        Self {
            first,
            last: first.saturating_add(count.max(1) - 1),
        }
    }

    /// The numbers `start + 1` to `end` of things counted from 1, for the half-open
    /// `start..end` of the same things counted from 0; at least one.
    pub fn counted_from_one(start: u64, end: u64) -> Self {
        Self::starting_at(start + 1, end.saturating_sub(start))
    }

    /// How many it holds.
    pub fn count(self) -> u64 {
        self.last - self.first + 1
    }
}

impl fmt::Display for IndexRange {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}..{}", self.first, self.last)
    }
}

impl FromStr for IndexRange {
    type Err = SpecError;
    fn from_str(s: &str) -> Result<Self, SpecError> {
        let bad = || SpecError::NotRange(s.to_owned());
        let (first, last): (u64, u64) = numbers(s.split_once("..").unwrap_or((s, s)), bad)?;
        if last < first {
            return Err(bad());
        }
        Ok(Self { first, last })
    }
}

/// `2/5`: the second of five parts of a piece of work split over machines; parts count from
/// 1, and part `I` of `K` of `n` things is always the same block of them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Part {
    index: u32,
    count: u32,
}

impl Part {
    /// The whole work as one part.
    pub const WHOLE: Part = Part { index: 1, count: 1 };

    /// Part `index` of `count`, if `1 <= index <= count`.
    pub fn new(index: u32, count: u32) -> Option<Self> {
        (1..=count)
            .contains(&index)
            .then_some(Self { index, count })
    }

    /// Which part, 1 to [`Part::count`].
    pub fn index(self) -> u32 {
        self.index
    }

    /// How many parts the work is split into.
    pub fn count(self) -> u32 {
        self.count
    }

    /// The indices (from 0) of this part's things among `n`: consecutive, the parts of a
    /// split in order covering `0..n` once, their sizes differing by at most one.
    pub fn of(self, n: u64) -> std::ops::Range<u64> {
        let bound = |i: u32| (u128::from(n) * u128::from(i) / u128::from(self.count)) as u64;
        bound(self.index - 1)..bound(self.index)
    }
}

impl fmt::Display for Part {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Part {
    type Err = SpecError;
    fn from_str(s: &str) -> Result<Self, SpecError> {
        let bad = || SpecError::NotPart(s.to_owned());
        let (index, count) = numbers(s.split_once('/').ok_or_else(bad)?, bad)?;
        Self::new(index, count).ok_or_else(bad)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::matches::setup::TeamKind;

    #[test]
    fn specs_parse_and_bad_ones_say_what_was_expected() {
        let f: Failure = "blue:2@30s".parse().unwrap();
        assert_eq!((f.team, f.number, f.at), (Team::Blue, 2, 30.0));
        let j: Join = "yellow@1.5m".parse().unwrap();
        assert_eq!((j.team, j.at), (Team::Yellow, 90.0));
        for bad in [
            "blue2@30s",
            "red:1@3s",
            "blue:1@NaN",
            "blue:x@1s",
            "blue:1@-3s",
        ] {
            let e = bad.parse::<Failure>().unwrap_err().to_string();
            assert!(e.contains('"'), "{e}");
            assert!(!e.contains("--"), "a library error names no flag: {e}");
        }
        assert!("hymas".parse::<TeamKind>().is_ok());
        assert!(
            "robots"
                .parse::<TeamKind>()
                .unwrap_err()
                .to_string()
                .contains("hymas and simple")
        );
        assert_eq!(parse_duration("20ms").unwrap(), 0.02);
    }

    #[test]
    fn every_form_reads_back_what_it_prints() {
        for text in ["blue:2@30s", "yellow:0@1.5s", "blue:10@0.1s"] {
            assert_eq!(text.parse::<Failure>().unwrap().to_string(), text);
        }
        let failure: Failure = "blue:2@1m".parse().unwrap();
        assert_eq!(failure.to_string(), "blue:2@60s");
        let join: Join = "yellow@250ms".parse().unwrap();
        assert_eq!(join.to_string().parse::<Join>().unwrap(), join);
        for seconds in [0.0, 0.02, 1.0 / 3.0, 90.0, 1e-9] {
            assert_eq!(parse_duration(&format_duration(seconds)).unwrap(), seconds);
        }
        let seeds = IndexRange::starting_at(1, 50);
        assert_eq!((seeds.to_string(), seeds.count()), ("1..50".to_owned(), 50));
        assert_eq!("1..50".parse::<IndexRange>().unwrap(), seeds);
        assert_eq!(IndexRange::starting_at(7, 1).to_string(), "7..7");
        assert_eq!("7".parse::<IndexRange>().unwrap().count(), 1);
        for bad in ["", "5..2", "a..b", "1-50", "..3", "1...3"] {
            assert!(bad.parse::<IndexRange>().is_err(), "{bad}");
        }
        assert_eq!(IndexRange::counted_from_one(0, 100).to_string(), "1..100");
        assert_eq!(
            IndexRange::counted_from_one(100, 150).to_string(),
            "101..150"
        );
    }

    #[test]
    fn the_parts_of_a_split_cover_the_work_once_in_order_in_near_equal_blocks() {
        for (n, count) in [(0, 1), (1, 3), (50, 1), (50, 7), (200, 8), (7, 7), (3, 5)] {
            let parts: Vec<_> = (1..=count)
                .map(|index| Part::new(index, count).unwrap().of(n))
                .collect();
            assert_eq!(parts.first().unwrap().start, 0);
            assert_eq!(parts.last().unwrap().end, n);
            assert!(parts.windows(2).all(|w| w[0].end == w[1].start));
            let sizes: Vec<u64> = parts.iter().map(|p| p.end - p.start).collect();
            assert!(
                sizes.iter().max().unwrap() - sizes.iter().min().unwrap() <= 1,
                "{sizes:?}"
            );
        }
        assert_eq!(Part::WHOLE.of(u64::MAX), 0..u64::MAX);
        let part: Part = "2/5".parse().unwrap();
        assert_eq!(
            (part.index(), part.count(), part.to_string()),
            (2, 5, "2/5".to_owned())
        );
        assert_eq!(Part::new(0, 3), None);
        for bad in ["0/5", "6/5", "1/0", "2", "a/b", "-1/3", "1/3/4", ""] {
            assert!(bad.parse::<Part>().is_err(), "{bad}");
        }
        assert!(
            "0/5"
                .parse::<Part>()
                .unwrap_err()
                .to_string()
                .contains("I/K"),
            "the error names the form"
        );
    }
}
