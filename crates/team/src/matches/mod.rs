//! A match between two teams on the simulator, one concept a file: the text forms of
//! scheduled events (`spec`), the setup and the team's parameters (`setup`), the timetable
//! (`schedule`), the report (`report`), a series of matches (`series`) and a learning
//! series' comparison with frozen arms (`comparison`), the loop (`game`),
//! and the sides: the [`MatchSide`] trait (`side`) with the hymas side (master + agents
//! under the lockstep runtime) and the simple side. Both sides read one world model,
//! filtered from the camera and the commanded wheel speeds.

mod comparison;
mod game;
mod hymas_side;
mod remote;
mod report;
mod schedule;
mod series;
mod setup;
mod side;
mod simple_side;
mod spec;

pub use comparison::{ArmComparison, EndComparison, LearningSeriesReport};
pub use game::Match;
pub use hymas_side::HymasSide;
pub use remote::{FrameFeed, RemoteTeam};
pub use report::{MatchReport, SideReport, SideTally};
pub use series::{
    LearningMatch, LearningSummary, LearningWatch, MatchLine, MeanInterval, SeriesReport,
    ShotTally, play_learning_series, play_learning_series_from, play_series, play_series_of_blue,
    play_series_watched,
};
pub(crate) use setup::match_lineup;
pub use setup::match_sim_config;
pub use setup::{MatchSetup, TeamConfig, TeamKind, ValidTeamConfig};
pub use side::BlueKnowledge;
pub use side::{
    ExternalSide, LearningStart, MatchSide, SideContext, SideInput, SideOutput, external_refused,
};
pub use simple_side::SimpleSide;
pub use spec::{Failure, IndexRange, Join, Part, SpecError, format_duration, parse_duration};
