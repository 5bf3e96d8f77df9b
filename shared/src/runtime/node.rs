//! iceoryx2 node creation under the configured prefix and root path.

use iceoryx2::config::Config;
use iceoryx2::prelude::*;

use crate::config::GraphConfig;

pub type IpcNode = Node<ipc::Service>;

#[derive(Debug, thiserror::Error)]
pub enum RuntimeError {
    #[error("invalid iceoryx2 setting {what} = {value:?}")]
    BadName { what: &'static str, value: String },
    #[error("iceoryx2 node creation failed: {0}")]
    Node(String),
    #[error("service {service}: {detail}")]
    Service {
        service: &'static str,
        detail: String,
    },
}

/// The iceoryx2 configuration for a graph: its prefix and root path isolate it from any other
/// graph (parallel tests, a second stack) on the same machine.
pub fn iceoryx_config(graph: &GraphConfig) -> Result<Config, RuntimeError> {
    let mut cfg = Config::default();
    cfg.global.prefix =
        FileName::new(graph.prefix.as_bytes()).map_err(|_| RuntimeError::BadName {
            what: "graph.prefix",
            value: graph.prefix.clone(),
        })?;
    let root = Path::new(graph.root_path.as_bytes()).map_err(|_| RuntimeError::BadName {
        what: "graph.root_path",
        value: graph.root_path.clone(),
    })?;
    cfg.global.set_root_path(&root);
    Ok(cfg)
}

/// Creates the process's node. Creating it also removes the resources of dead nodes (a crashed
/// earlier instance), so a restart needs no manual step. Signals are ours ([`crate::runtime::Shutdown`]).
pub fn create_node(graph: &GraphConfig, name: &str) -> Result<IpcNode, RuntimeError> {
    let cfg = iceoryx_config(graph)?;
    let node_name = NodeName::new(name).map_err(|_| RuntimeError::BadName {
        what: "node name",
        value: name.to_string(),
    })?;
    NodeBuilder::new()
        .name(&node_name)
        .config(&cfg)
        .signal_handling_mode(SignalHandlingMode::Disabled)
        .create::<ipc::Service>()
        .map_err(|e| RuntimeError::Node(format!("{e:?}")))
}
