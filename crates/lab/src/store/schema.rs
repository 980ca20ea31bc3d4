//! The database's schema: its version, the tables, and how an older file is brought up to
//! date when it is opened for writing.

/// The program that runs the experiments, as stored with each one.
pub const PROGRAM_VERSION: &str = concat!("hymas ", env!("CARGO_PKG_VERSION"));

/// The schema this build writes; a newer file is refused rather than misread. Schema 2
/// added what the camera saw at Step 1 (`seen_*`); a schema 1 file gains those columns,
/// empty for its trials, when it is opened for writing. Schema 3 added the `shots` table
/// (the team's shots in matches), which an older file gains the same way. Schema 4 added
/// whether a shot explored (`shots.explored`, 0 for older shots) and the
/// `series_matches` table (the matches of learning series, for resuming them). Schema 5
/// added the `matches` table (plain matches stored whole, once per seed and settings).
pub(super) const SCHEMA_VERSION: i64 = 5;
/// The Step 1 columns of schema 2: ball, defender 1, defender 2.
pub(super) const SEEN_COLUMNS: &str = "seen_ball_x, seen_ball_y, seen_d1_x, seen_d1_y, seen_d1_theta, \
                            seen_d2_x, seen_d2_y, seen_d2_theta";

/// What brings a file at schema `version` up to the tables [`CREATE_SHOTS`],
/// [`CREATE_SERIES_MATCHES`] and [`CREATE_MATCHES`] complete: the whole schema for a new
/// file.
pub(super) fn upgrade_from(version: i64) -> &'static str {
    match version {
        4 => "",
        3 => "ALTER TABLE shots ADD COLUMN explored INTEGER NOT NULL DEFAULT 0;",
        2 => "",
        1 => {
            "ALTER TABLE trials ADD COLUMN seen_ball_x REAL;
             ALTER TABLE trials ADD COLUMN seen_ball_y REAL;
             ALTER TABLE trials ADD COLUMN seen_d1_x REAL;
             ALTER TABLE trials ADD COLUMN seen_d1_y REAL;
             ALTER TABLE trials ADD COLUMN seen_d1_theta REAL;
             ALTER TABLE trials ADD COLUMN seen_d2_x REAL;
             ALTER TABLE trials ADD COLUMN seen_d2_y REAL;
             ALTER TABLE trials ADD COLUMN seen_d2_theta REAL;"
        }
        _ => {
            "CREATE TABLE IF NOT EXISTS experiments (
                 id INTEGER PRIMARY KEY,
                 kind TEXT NOT NULL,
                 policy TEXT NOT NULL,
                 seed INTEGER NOT NULL,
                 split TEXT NOT NULL,
                 config TEXT NOT NULL,
                 program_version TEXT NOT NULL,
                 model TEXT
             );
             CREATE TABLE IF NOT EXISTS trials (
                 experiment_id INTEGER NOT NULL REFERENCES experiments(id),
                 trial_index INTEGER NOT NULL,
                 seed INTEGER NOT NULL,
                 split TEXT NOT NULL,
                 theta_s REAL NOT NULL,
                 d1 REAL NOT NULL, theta_d1 REAL NOT NULL,
                 d2 REAL NOT NULL, theta_d2 REAL NOT NULL,
                 mouth_low REAL NOT NULL, mouth_high REAL NOT NULL,
                 step3_d1 REAL, step3_theta_d1 REAL,
                 step3_d2 REAL, step3_theta_d2 REAL,
                 turn_a1 REAL NOT NULL, turn_a2 REAL NOT NULL,
                 success INTEGER NOT NULL,
                 reason TEXT NOT NULL,
                 duration REAL NOT NULL,
                 seen_ball_x REAL, seen_ball_y REAL,
                 seen_d1_x REAL, seen_d1_y REAL, seen_d1_theta REAL,
                 seen_d2_x REAL, seen_d2_y REAL, seen_d2_theta REAL,
                 PRIMARY KEY (experiment_id, trial_index)
             );"
        }
    }
}

/// The table, as schema 5 made it.
pub(super) const CREATE_MATCHES: &str = "CREATE TABLE IF NOT EXISTS matches (
    settings TEXT NOT NULL,
    match_seed INTEGER NOT NULL,
    report TEXT NOT NULL,
    program_version TEXT NOT NULL,
    PRIMARY KEY (settings, match_seed)
);";

/// The table, as schema 4 made it.
pub(super) const CREATE_SERIES_MATCHES: &str = "CREATE TABLE IF NOT EXISTS series_matches (
    series TEXT NOT NULL,
    match_index INTEGER NOT NULL,
    match_seed INTEGER NOT NULL,
    report TEXT NOT NULL,
    program_version TEXT NOT NULL,
    PRIMARY KEY (series, match_index)
);";

/// The table, as schema 4 makes it (schema 3 had no `explored`).
pub(super) const CREATE_SHOTS: &str = "CREATE TABLE IF NOT EXISTS shots (
    id INTEGER PRIMARY KEY,
    match_seed INTEGER NOT NULL,
    side TEXT NOT NULL,
    team TEXT NOT NULL,
    shooter INTEGER NOT NULL,
    time REAL NOT NULL,
    ball_x REAL NOT NULL, ball_y REAL NOT NULL,
    d1_x REAL NOT NULL, d1_y REAL NOT NULL, d1_theta REAL NOT NULL,
    d2_x REAL NOT NULL, d2_y REAL NOT NULL, d2_theta REAL NOT NULL,
    d1 REAL NOT NULL, theta_d1 REAL NOT NULL, d2 REAL NOT NULL, theta_d2 REAL NOT NULL,
    mouth_low REAL NOT NULL, mouth_high REAL NOT NULL,
    theta_s REAL NOT NULL,
    model TEXT NOT NULL,
    model_version INTEGER NOT NULL,
    outcome TEXT NOT NULL,
    ended REAL NOT NULL,
    program_version TEXT NOT NULL,
    explored INTEGER NOT NULL DEFAULT 0
);";
