//! `xcheck`: cross-check models of the reconfigurable free-floating space robot (the
//! registry's: rigid, bond graph, Rapier) and any outside simulator's run.
//!
//! Exit codes (src/exit.rs): 0 success, 1 a negative finding (the models disagree, a
//! contact, no plan), 2 bad input, 3 a runtime failure (a run diverged, an output could
//! not be written), 130 / 143 interrupted by SIGINT /
//! SIGTERM, 129 SIGHUP (with every temporary output file removed).

use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};

fn main() {
    // Die quietly on a closed pipe (`xcheck compare | head`), as command-line tools do,
    // instead of panicking in println!. Ignore SIGXFSZ: a write past `ulimit -f` then fails
    // as an I/O error (exit 3, temporary files removed) instead of killing the process with
    // its temporary file left behind.
    // SAFETY: setting two signals' dispositions before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
        libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
    }
    remove_temps_on_signals();
    std::process::exit(xcheck::run(std::env::args_os()));
}

/// On SIGINT, SIGTERM or SIGHUP (a closed terminal), a thread removes every live temporary output file and exits with
/// 128 + the signal's number. If the handler cannot be installed the signals keep their
/// default action (no cleanup), which is no reason to refuse to run.
fn remove_temps_on_signals() {
    match signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP]) {
        Ok(mut signals) => {
            std::thread::spawn(move || {
                if let Some(sig) = signals.forever().next() {
                    space_robot::exit_removing_temps(128 + sig);
                }
            });
        }
        Err(e) => eprintln!("warning: cannot handle SIGINT/SIGTERM ({e}); an interrupted run may leave temporary files"),
    }
}
