//! The command line's progress bars: indicatif's, on stderr, installed as
//! the study library's bar maker ([`gearpair_study::progress::install`]).

use gearpair_study::progress::Progress;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// An indicatif bar as a [`Progress`].
struct Bar(ProgressBar);

impl Progress for Bar {
    fn inc(&self, n: u64) {
        self.0.inc(n);
    }
    fn set_length(&self, len: u64) {
        self.0.set_length(len);
    }
    fn set_message(&self, msg: String) {
        self.0.set_message(msg);
    }
    fn finish(&self) {
        self.0.finish();
    }
}

/// The template of a bar of `unit`: `  case A [00:00:12] ####... 12/64 realisations msg`.
pub fn template(unit: &str) -> String {
    format!("{{prefix:>8}} [{{elapsed_precise}}] {{bar:40}} {{pos}}/{{len}} {unit} {{msg}}")
}

/// A bar on stderr (drawn only when stderr is a terminal, as indicatif does).
pub fn make(prefix: &str, unit: &'static str, len: u64) -> Box<dyn Progress> {
    let pb = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::stderr());
    if let Ok(style) = ProgressStyle::with_template(&template(unit)) {
        pb.set_style(style);
    }
    pb.set_prefix(prefix.to_string());
    Box::new(Bar(pb))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_templates_are_indicatifs_and_name_the_unit() {
        for unit in ["realisations", "speeds"] {
            assert!(ProgressStyle::with_template(&template(unit)).is_ok());
            assert!(template(unit).ends_with(&format!("{{len}} {unit} {{msg}}")));
        }
    }
}
