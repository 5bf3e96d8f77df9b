//! Tracing setup: an env filter (`RUST_LOG`, else the configured level), plain lines on stderr.
//! Under systemd (`JOURNAL_STREAM` set) stderr goes to the journal, so timestamps and colours,
//! which journald adds itself, are left out.

use tracing_subscriber::fmt::format::FmtSpan;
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
        .with_ansi(false)
        // MFNP_TRACE_SPANS=1: one line per closed span with its busy time (map_update, fmm,
        // frontier_candidates, planner_tick, frame_publish at debug level). The histograms of
        // `runtime::profile` are the measurement; these are for reading one run's log.
        .with_span_events(if std::env::var_os("MFNP_TRACE_SPANS").is_some() {
            FmtSpan::CLOSE
        } else {
            FmtSpan::NONE
        });
    let result = if under_journal {
        builder.without_time().try_init()
    } else {
        builder.try_init()
    };
    if result.is_ok() {
        tracing::debug!(process, "tracing initialised");
    }
}
