//! The team-over-zenoh commands in a `hymas` built without the `net` feature: they are
//! listed, so that `--help` shows them, and each says how to build the program that has
//! them rather than clap's "unrecognized subcommand". Without `net` the program does not
//! build zenoh and its 250 crates, about half of a first build's work.

use std::ffi::OsString;
use std::process::ExitCode;

use clap::Args;

/// Whatever follows the command; none of it is read.
#[derive(Debug, Args)]
#[cfg_attr(feature = "net", allow(dead_code))]
pub(crate) struct WithoutNet {
    #[arg(trailing_var_arg = true, allow_hyphen_values = true, hide = true)]
    _rest: Vec<OsString>,
}

/// The error of `hymas COMMAND` built without `net`.
#[cfg_attr(feature = "net", allow(dead_code))]
pub(crate) fn refuse(command: &str) -> anyhow::Result<ExitCode> {
    anyhow::bail!(
        "`hymas {command}` runs the team over zenoh, which this hymas was built without: \
         build it with the `net` feature (`cargo build --release --features net`, or \
         `cargo install --path crates/cli --features net`)"
    )
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_command_of_the_net_feature_names_itself_and_the_build_that_has_it() {
        let error = super::refuse("bench kill").unwrap_err().to_string();
        assert!(
            error.starts_with("`hymas bench kill` runs the team over zenoh"),
            "{error}"
        );
        assert!(error.contains("--features net"), "{error}");
    }
}
