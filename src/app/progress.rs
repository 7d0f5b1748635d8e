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
}

/// A bar on stderr with `template` (indicatif syntax), hidden when stderr is not a terminal.
pub fn bar(template: &str) -> indicatif::ProgressBar {
    let pb = indicatif::ProgressBar::new(0);
    pb.set_style(
        indicatif::ProgressStyle::with_template(template)
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    pb
}
