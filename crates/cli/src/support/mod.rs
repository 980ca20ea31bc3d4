//! What every command shares: reading numbers and leagues from flags, printing to a pipe
//! that may close, the output files it must not overwrite, and Ctrl-C.

pub(crate) mod choice;
pub(crate) mod flag_error;
pub(crate) mod interrupt;
pub(crate) mod league_args;
pub(crate) mod number_arg;
pub(crate) mod output;
pub(crate) mod say;
