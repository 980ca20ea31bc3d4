//! Ctrl-C for long commands: the first asks the work to stop after the unit under way (a
//! trial, a match, a training step), keeping what is complete; a second stops the program at once. Either way the
//! exit code is 130, as a shell reports an interrupted program.

use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};

use crate::support::say::tell;

static REQUESTED: AtomicBool = AtomicBool::new(false);

/// The exit code of an interrupted command.
pub const EXIT_CODE: u8 = 130;

/// Catches Ctrl-C from now on. A handler that cannot be installed leaves Ctrl-C as it is
/// (it then stops the program at once, losing only the experiment under way).
/// `unit` names what is finished before stopping.
pub fn catch(unit: &'static str) {
    let _ = ctrlc::set_handler(move || {
        if REQUESTED.swap(true, Ordering::SeqCst) {
            std::process::exit(i32::from(EXIT_CODE));
        }
        tell!("interrupted: finishing the {unit} under way (Ctrl-C again to stop at once)");
    });
}

/// The flag Ctrl-C sets, for work that polls it.
pub fn flag() -> &'static AtomicBool {
    &REQUESTED
}

/// Whether Ctrl-C was pressed.
pub fn requested() -> bool {
    REQUESTED.load(Ordering::SeqCst)
}

/// The exit code for an interrupted command.
pub fn exit_code() -> ExitCode {
    ExitCode::from(EXIT_CODE)
}

/// Exits the program once `parent` is no longer its parent: the launcher that started it
/// died without stopping it (the program was handed to another parent).
pub fn exit_with_parent(parent: u32) {
    std::thread::spawn(move || {
        loop {
            if std::os::unix::process::parent_id() != parent {
                tell!("the launcher ({parent}) is gone: stopping");
                std::process::exit(1);
            }
            std::thread::sleep(std::time::Duration::from_millis(100));
        }
    });
}
