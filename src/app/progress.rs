//! Terminal progress bars (indicatif) behind the library's [`Progress`] trait.

use crate::progress::Progress;

impl Progress for indicatif::ProgressBar {
    fn set_length(&self, len: u64) {
        indicatif::ProgressBar::set_length(self, len);
    }
    fn inc(&self, n: u64) {
        indicatif::ProgressBar::inc(self, n);
    }
    fn set_message(&self, message: &str) {
        indicatif::ProgressBar::set_message(self, message.to_string());
    }
    fn note(&self, line: &str) {
        note(line);
    }
}

/// Every bar of the process, drawn together on stderr (hidden when stderr is not a terminal), so that
/// computations running at the same time (the maneuvers of `flexrom run`) each keep their own line.
fn bars() -> &'static indicatif::MultiProgress {
    static BARS: std::sync::OnceLock<indicatif::MultiProgress> = std::sync::OnceLock::new();
    BARS.get_or_init(indicatif::MultiProgress::new)
}

/// A bar on stderr with `template` (indicatif syntax; `{prefix}` shows [`labelled_bar`]'s label), hidden when
/// stderr is not a terminal.
pub fn bar(template: &str) -> indicatif::ProgressBar {
    labelled_bar(template, "")
}

/// [`bar`] with a label in its `{prefix}` (the case a bar belongs to when several run at once).
pub fn labelled_bar(template: &str, label: &str) -> indicatif::ProgressBar {
    let pb = bars().add(indicatif::ProgressBar::new(0));
    pb.set_prefix(label.to_string());
    pb.set_style(
        indicatif::ProgressStyle::with_template(template)
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    pb
}

/// Print `line` on stderr without breaking the bars being drawn.
pub fn note(line: &str) {
    suspend(|| eprintln!("{line}"));
}

/// Run `print` (a block of terminal output) with the bars cleared, then draw them again.
pub fn suspend<R>(print: impl FnOnce() -> R) -> R {
    bars().suspend(print)
}
