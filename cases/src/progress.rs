//! Progress of one long run (time steps, stress solves) for a progress bar.
//!
//! The runners report stages through a process-wide sink that only `brakefe run` installs
//! (and only when its stderr is a terminal); without one, every report is a no-op, so
//! batches (many cases in parallel) and tests are unaffected. The sink sees
//! [`Progress::Start`] with the stage's name and its number of units, then
//! [`Progress::Done`] with the units finished so far, then [`Progress::Finish`].

use std::sync::OnceLock;

/// One progress report.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Progress<'a> {
    /// A stage begins: its name (e.g. "time steps") and number of units.
    Start { stage: &'a str, total: usize },
    /// Units of the current stage finished so far.
    Done(usize),
    /// The current stage is over.
    Finish,
}

type Sink = Box<dyn Fn(Progress) + Send + Sync>;

static SINK: OnceLock<Sink> = OnceLock::new();

/// Install the process-wide sink (once; later calls are ignored).
pub fn set_sink(sink: impl Fn(Progress) + Send + Sync + 'static) {
    let _ = SINK.set(Box::new(sink));
}

/// Report to the sink, if one is installed.
pub fn report(p: Progress) {
    if let Some(s) = SINK.get() {
        s(p);
    }
}

/// Whether a sink is installed (to skip work done only for the reports).
pub fn active() -> bool {
    SINK.get().is_some()
}
