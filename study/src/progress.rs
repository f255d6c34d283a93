//! Progress bars of a study and a sweep, without a terminal library: a
//! [`Progress`] counts towards a length. The bars are made by one maker
//! per process ([`install`]): the command line installs its own
//! (indicatif, in the crate gearpair-cli); the default, [`TextBar`], draws
//! one line on stderr with the standard library alone (the Python
//! package's). A bar that is not shown is [`Hidden`].

use std::io::{IsTerminal, Write};
use std::sync::{Mutex, OnceLock, PoisonError};

/// A count of work done towards a length, shown or not.
pub trait Progress: Send + Sync {
    /// `n` more done.
    fn inc(&self, n: u64);
    /// The length changed (a study adds batches as it goes).
    fn set_length(&self, len: u64);
    /// A note after the count ("worst CI +-1.20%").
    fn set_message(&self, msg: String);
    /// Done: the bar stays as it is.
    fn finish(&self);
}

/// A count of finished items whose report sees 1, 2, 3, ... in order,
/// whichever threads finish them: the count and the report are one
/// critical section. (A count taken before the report could overtake
/// another thread's, and a bar fed by it would see the count go back.)
#[derive(Debug, Default)]
pub struct Ordered {
    done: Mutex<usize>,
}

impl Ordered {
    /// One more done: `report` gets the new count.
    pub fn tick<R>(&self, report: impl FnOnce(usize) -> R) -> R {
        self.add(1, report)
    }

    /// `k` more done (a batch of them): `report` gets the new count.
    pub fn add<R>(&self, k: usize, report: impl FnOnce(usize) -> R) -> R {
        let mut n = self.done.lock().unwrap_or_else(PoisonError::into_inner);
        *n += k;
        report(*n)
    }
}

/// Makes a bar: `prefix` ("case A", "sweep") before it, `len` items of
/// `unit` ("realisations", "speeds").
pub type MakeBar = fn(prefix: &str, unit: &'static str, len: u64) -> Box<dyn Progress>;

static MAKER: OnceLock<MakeBar> = OnceLock::new();

/// Makes every shown bar of this process with `make` from now on; false
/// when a maker was installed before (it stays).
pub fn install(make: MakeBar) -> bool {
    MAKER.set(make).is_ok()
}

/// A bar of `len` items of `unit` after `prefix`: the installed maker's
/// ([`TextBar`] by default) when `shown`, else [`Hidden`].
pub fn bar(shown: bool, prefix: &str, unit: &'static str, len: u64) -> Box<dyn Progress> {
    if shown {
        MAKER.get().copied().unwrap_or(TextBar::make)(prefix, unit, len)
    } else {
        Box::new(Hidden)
    }
}

/// A bar that shows nothing.
#[derive(Clone, Copy, Debug, Default)]
pub struct Hidden;

impl Progress for Hidden {
    fn inc(&self, _: u64) {}
    fn set_length(&self, _: u64) {}
    fn set_message(&self, _: String) {}
    fn finish(&self) {}
}

/// One line on stderr, redrawn in place (`prefix pos/len unit msg`), and
/// only when stderr is a terminal.
#[derive(Debug)]
pub struct TextBar {
    prefix: String,
    unit: &'static str,
    tty: bool,
    state: Mutex<TextState>,
}

#[derive(Debug, Default)]
struct TextState {
    pos: u64,
    len: u64,
    msg: String,
}

impl TextBar {
    /// The [`MakeBar`] of text bars.
    pub fn make(prefix: &str, unit: &'static str, len: u64) -> Box<dyn Progress> {
        let tty = std::io::stderr().is_terminal();
        Box::new(TextBar { prefix: prefix.to_string(), unit, tty, state: Mutex::new(TextState { len, ..TextState::default() }) })
    }

    /// The bar's line as it stands.
    pub fn line(&self) -> String {
        let s = self.state.lock().unwrap_or_else(|e| e.into_inner());
        format!("{:>8} {}/{} {} {}", self.prefix, s.pos, s.len, self.unit, s.msg).trim_end().to_string()
    }

    fn update(&self, f: impl FnOnce(&mut TextState)) {
        f(&mut self.state.lock().unwrap_or_else(|e| e.into_inner()));
        self.draw("\r");
    }

    fn draw(&self, end: &str) {
        if self.tty {
            let _ = write!(std::io::stderr().lock(), "\r{}\x1b[K{end}", self.line());
        }
    }
}

impl Progress for TextBar {
    fn inc(&self, n: u64) {
        self.update(|s| s.pos += n);
    }
    fn set_length(&self, len: u64) {
        self.update(|s| s.len = len);
    }
    fn set_message(&self, msg: String) {
        self.update(|s| s.msg = msg);
    }
    fn finish(&self) {
        self.draw("\n");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_text_bar_counts_its_items_and_a_hidden_one_nothing() {
        let b = TextBar {
            prefix: "case A".into(),
            unit: "realisations",
            tty: false,
            state: Mutex::new(TextState { len: 12, ..TextState::default() }),
        };
        b.inc(3);
        b.set_length(20);
        b.set_message("worst CI +-2.10%".into());
        assert_eq!(b.line(), "  case A 3/20 realisations worst CI +-2.10%");
        b.finish();
        // Not shown: the hidden bar, whichever maker is installed.
        bar(false, "sweep", "speeds", 5).inc(1);
    }

    #[test]
    fn an_ordered_count_reports_one_two_three_across_threads() {
        use rayon::prelude::*;
        let count = Ordered::default();
        let seen = Mutex::new(Vec::new());
        (0..2000).into_par_iter().for_each(|_| count.tick(|n| seen.lock().unwrap().push(n)));
        assert_eq!(seen.into_inner().unwrap(), (1..=2000).collect::<Vec<_>>());
        // In batches of 1 to 4: increasing, ending at the total.
        let count = Ordered::default();
        let seen = Mutex::new(Vec::new());
        (0..2000).into_par_iter().for_each(|i| count.add(i % 4 + 1, |n| seen.lock().unwrap().push(n)));
        let seen = seen.into_inner().unwrap();
        assert!(seen.windows(2).all(|w| w[0] < w[1]), "{seen:?}");
        assert_eq!(seen.last(), Some(&(0..2000).map(|i| i % 4 + 1).sum()));
    }
}
