//! The progress bar every long subcommand shows on a terminal; in a log (CI)
//! the subcommand prints lines instead.

use std::io::IsTerminal;

/// A bar of `len` steps drawn with `template`, or `None` when standard error
/// is not a terminal.
pub fn bar(len: u64, template: &str) -> Option<indicatif::ProgressBar> {
    std::io::stderr().is_terminal().then(|| {
        let bar = indicatif::ProgressBar::new(len);
        bar.set_style(
            indicatif::ProgressStyle::with_template(template)
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar
    })
}
