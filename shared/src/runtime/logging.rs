//! Tracing setup: an env filter (`RUST_LOG`, else the configured level), plain lines on stderr.
//! Under systemd (`JOURNAL_STREAM` set) stderr goes to the journal, so timestamps and colours,
//! which journald adds itself, are left out.

use tracing_subscriber::EnvFilter;

pub fn init_tracing(process: &str, default_level: &str) {
    let filter = EnvFilter::try_from_default_env()
        .or_else(|_| EnvFilter::try_new(default_level))
        .unwrap_or_else(|_| EnvFilter::new("info"));
    let under_journal = std::env::var_os("JOURNAL_STREAM").is_some();
    let builder = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .with_target(false)
        .with_ansi(false);
    let result = if under_journal {
        builder.without_time().try_init()
    } else {
        builder.try_init()
    };
    if result.is_ok() {
        tracing::debug!(process, "tracing initialised");
    }
}
