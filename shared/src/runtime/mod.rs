//! Runtime helpers every process uses: iceoryx2 nodes and ports under the configured prefix,
//! tracing, signals, systemd notification and the monotonic clock.

mod clock;
mod histogram;
mod logging;
mod node;
mod ports;
mod process;
mod profile;
mod shutdown;
mod systemd;
mod wake;

pub use clock::*;
pub use histogram::*;
pub use logging::*;
pub use node::*;
pub use ports::*;
pub use process::*;
pub use profile::*;
pub use shutdown::*;
pub use systemd::*;
pub use wake::*;
