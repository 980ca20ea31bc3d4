//! Printing to standard output that ends the program quietly when the reader has gone:
//! `hymas shoot show ... | head` is the reader's choice, not a crash.

use std::io::Write;

/// `println!` that stops the program (exit 0) on a closed pipe, and on any other write
/// error says so and exits 2.
macro_rules! say {
    () => {
        $crate::support::say::line(format_args!(""))
    };
    ($($arg:tt)*) => {
        $crate::support::say::line(format_args!($($arg)*))
    };
}
pub(crate) use say;

/// Writes one line to standard output.
pub fn line(args: std::fmt::Arguments<'_>) {
    let mut out = std::io::stdout().lock();
    let written = out
        .write_fmt(args)
        .and_then(|()| out.write_all(b"\n"))
        .and_then(|()| out.flush());
    match written {
        Ok(()) => {}
        Err(error) if error.kind() == std::io::ErrorKind::BrokenPipe => std::process::exit(0),
        Err(error) => {
            eprintln!("error: writing to standard output: {error}");
            std::process::exit(2)
        }
    }
}
