//! What the command says on stderr: its lines, with control characters escaped, and a spinner for
//! work that takes over a second, only when stderr is a terminal, so that pipes, files and other
//! programs see nothing of it.

use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::sync::mpsc;
use std::time::Duration;

/// Runs `work`; if it is still running after a second and stderr is a terminal, shows `label` with a
/// spinner and the elapsed time until it ends.
pub fn with_spinner<T>(label: &str, work: impl FnOnce() -> T) -> T {
    if !std::io::stderr().is_terminal() {
        return work();
    }
    let (done, wait) = mpsc::channel::<()>();
    let label = label.to_string();
    let shown = std::thread::spawn(move || {
        if wait.recv_timeout(Duration::from_secs(1)).is_ok() {
            return;
        }
        let bar = ProgressBar::new_spinner();
        if let Ok(style) = ProgressStyle::with_template("{spinner} {msg} ({elapsed})") {
            bar.set_style(style);
        }
        bar.set_message(label);
        bar.enable_steady_tick(Duration::from_millis(100));
        let _ = wait.recv();
        bar.finish_and_clear();
    });
    let out = work();
    let _ = done.send(());
    let _ = shown.join();
    out
}

/// Prints a line on stderr with the control characters of anything it quotes from the input
/// escaped, so that a file name or a cell can't drive the terminal.
pub(crate) fn say(message: std::fmt::Arguments<'_>) {
    eprintln!("{}", handeye_io::printable(&message.to_string()));
}
