//! Printing to standard output that ends the program quietly when the reader has gone:
//! `hymas shoot show ... | head` is the reader's choice, not a crash; and to standard error
//! that never panics (`eprintln!` does when it is closed or full: `2>/dev/full`).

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
            tell_line(format_args!("error: writing to standard output: {error}"));
            std::process::exit(2)
        }
    }
}

/// `eprintln!` that goes on when standard error cannot take the line: the exit code still
/// tells the outcome.
macro_rules! tell {
    ($($arg:tt)*) => {
        $crate::support::say::tell_line(format_args!($($arg)*))
    };
}
pub(crate) use tell;

/// Writes one line to standard error, if it can.
pub fn tell_line(args: std::fmt::Arguments<'_>) {
    let mut err = std::io::stderr().lock();
    let _ = err.write_fmt(args).and_then(|()| err.write_all(b"\n"));
}

/// `eprint!` that goes on when standard error cannot take the text (a status line).
macro_rules! tell_partial {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = write!(std::io::stderr(), $($arg)*);
    }};
}
pub(crate) use tell_partial;
