//! The one configuration file for the whole graph (TOML). Every key has a default, so an empty
//! file is a valid configuration; unknown keys and bad values are rejected with the key path and
//! the reason. `config/mfnp.example.toml` shows every key with its default.

mod decider;
mod driver;
mod graph;
mod launcher;
mod mapper;
mod perception;
mod planner;
mod profile;
mod record;
mod sim;
mod validate;

pub use decider::*;
pub use driver::*;
pub use graph::*;
pub use launcher::*;
pub use mapper::*;
pub use perception::*;
pub use planner::*;
pub use profile::*;
pub use record::*;
pub use sim::*;
pub use validate::Problems;

use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Config {
    pub graph: GraphConfig,
    pub task: TaskConfig,
    pub camera: CameraConfig,
    pub perception: PerceptionConfig,
    pub sim: SimConfig,
    pub mapper: MapperConfig,
    pub planner: PlannerConfig,
    pub decider: DeciderConfig,
    pub driver: DriverConfig,
    pub launcher: LauncherConfig,
    pub profile: ProfileConfig,
    pub record: RecordConfig,
    pub replay: ReplayConfig,
}

#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    #[error("cannot read config {path}: {source}")]
    Read {
        path: String,
        source: std::io::Error,
    },
    #[error("config {origin}: key `{key}`: {reason}")]
    Parse {
        origin: String,
        key: String,
        reason: String,
    },
    #[error("config {origin}: {0}", .problems)]
    Invalid { origin: String, problems: Problems },
}

impl Config {
    pub fn load(path: &std::path::Path) -> Result<Self, ConfigError> {
        let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Read {
            path: path.display().to_string(),
            source,
        })?;
        Self::parse(&text, &path.display().to_string())
    }

    /// Parses and validates; `origin` names the source in error messages.
    pub fn parse(text: &str, origin: &str) -> Result<Self, ConfigError> {
        let de = toml::Deserializer::new(text);
        let cfg: Config = serde_path_to_error::deserialize(de).map_err(|e| {
            let key = e.path().to_string();
            let inner = e.into_inner();
            ConfigError::Parse {
                origin: origin.to_string(),
                key,
                reason: inner.message().trim().to_string(),
            }
        })?;
        let problems = cfg.problems();
        if problems.is_empty() {
            Ok(cfg)
        } else {
            Err(ConfigError::Invalid {
                origin: origin.to_string(),
                problems,
            })
        }
    }

    /// Every bad value, each with its key path.
    pub fn problems(&self) -> Problems {
        let mut p = Problems::default();
        self.graph.check(&mut p);
        self.task.check(&mut p);
        self.camera.check(&mut p);
        self.perception.check(&mut p);
        self.sim.check(&mut p);
        self.mapper.check(&mut p);
        self.planner.check(&mut p);
        self.decider.check(&mut p);
        self.driver.check(&mut p);
        self.launcher.check(&mut p);
        self.record.check(&mut p);
        self.replay.check(&mut p);
        self.profile.check(&mut p);
        p
    }

    pub fn to_toml(&self) -> String {
        toml::to_string_pretty(self).unwrap_or_default()
    }
}

#[cfg(test)]
mod tests;
