//! hymas-cli's integration tests in one binary, a module a file: one link instead of
//! one a file, and the tests of every file run side by side. Cargo.toml turns off
//! `autotests`, so a file left out here would never run; `.ci/test-targets` fails when one is.

mod support;

mod attackers;
mod careless_user;
mod knowledge;
mod launch;
mod league_match;
mod match_command;
mod netns;
mod parts;
mod rbf_csv_cells;
mod roles_solve;
mod rsoccer_client;
mod second_round;
mod serve_command;
mod shoot_commands;
mod sim_commands;
mod slurm;
mod trust;
