//! Progress on standard error: a bar per long step, which also passes on Ctrl-C.

use hymas_lab::experiments::Progress;
use hymas_watch::Watch;
use indicatif::{ProgressBar, ProgressStyle};

use crate::support::interrupt;

/// A progress bar that also passes on Ctrl-C.
pub(super) struct BarWatch<'a>(pub(super) &'a ProgressBar);

impl Watch for BarWatch<'_> {
    fn done(&self, _: &()) {
        self.0.inc(1);
    }
    fn stopped(&self) -> bool {
        interrupt::requested()
    }
}

/// Progress bars on stderr for `reproduce`'s steps.
#[derive(Default)]
pub(super) struct Bars {
    current: std::sync::Mutex<Option<ProgressBar>>,
}

impl Watch for Bars {
    fn done(&self, _: &()) {
        if let Some(bar) = &*self.current.lock().unwrap_or_else(|e| e.into_inner()) {
            bar.inc(1);
        }
    }

    fn stopped(&self) -> bool {
        interrupt::requested()
    }
}

impl Progress for Bars {
    fn start(&self, step: &str, total: u64) {
        let bar = progress_bar(total, step);
        *self.current.lock().unwrap_or_else(|e| e.into_inner()) = Some(bar);
    }

    fn finish(&self) {
        if let Some(bar) = self
            .current
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .take()
        {
            bar.finish_and_clear();
        }
    }
}

pub(super) fn progress_bar(total: u64, what: &str) -> ProgressBar {
    let bar = ProgressBar::new(total);
    bar.set_style(
        ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} trials, {eta} left")
            .expect("the template is valid")
            .progress_chars("=> "),
    );
    bar.set_message(what.to_owned());
    bar
}
