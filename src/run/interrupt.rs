//! Ctrl-C and SIGTERM: the first asks the run to stop after the frame it is on (it writes its
//! restart file and says how to resume); a second stops the process at once, removing the
//! files still being written, so only complete files and the last restart file remain. And
//! SIGXFSZ is ignored, so a file-size limit fails a write with an error instead of killing the
//! process.

use std::sync::atomic::{AtomicI32, AtomicU32, Ordering};
use std::time::Duration;

static SIGNALS: AtomicU32 = AtomicU32::new(0);
static LAST_SIGNAL: AtomicI32 = AtomicI32::new(0);

extern "C" fn on_signal(signal: libc::c_int) {
    // Atomics only: nothing else is safe in a signal handler.
    LAST_SIGNAL.store(signal, Ordering::SeqCst);
    SIGNALS.fetch_add(1, Ordering::SeqCst);
}

fn name(signal: i32) -> &'static str {
    match signal {
        libc::SIGTERM => "SIGTERM",
        _ => "SIGINT",
    }
}

/// Installs the handlers and the thread that acts on a second signal. Call once, from the CLI.
pub fn install() {
    let handler: extern "C" fn(libc::c_int) = on_signal;
    // SAFETY: the handler only stores to atomics; SIG_IGN for SIGXFSZ turns an exceeded file
    // size into a write error (EFBIG).
    unsafe {
        libc::signal(libc::SIGINT, handler as libc::sighandler_t);
        libc::signal(libc::SIGTERM, handler as libc::sighandler_t);
        libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
    }
    std::thread::spawn(|| loop {
        std::thread::sleep(Duration::from_millis(50));
        if SIGNALS.load(Ordering::SeqCst) >= 2 {
            let signal = LAST_SIGNAL.load(Ordering::SeqCst);
            eprintln!(
                "\nwgsph: second {}: stopped at once; complete files and the last restart file are kept",
                name(signal)
            );
            crate::export::exit_removing_unfinished_files(128 + signal);
        }
    });
}

/// The signal that asked the run to stop, if one has.
pub fn requested() -> Option<&'static str> {
    stop_requested().then(|| name(LAST_SIGNAL.load(Ordering::SeqCst)))
}

/// Whether a stop was asked for, for the simulation to ask between submissions.
pub fn stop_requested() -> bool {
    SIGNALS.load(Ordering::SeqCst) > 0
}

/// The exit status for a run stopped by `signal`: 128 + its number (130 for SIGINT, 143 for
/// SIGTERM), as shells report it.
pub fn exit_status(signal: &str) -> u8 {
    128 + match signal {
        "SIGTERM" => libc::SIGTERM,
        _ => libc::SIGINT,
    } as u8
}
