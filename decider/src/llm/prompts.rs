//! The MFNP prompts, built from plain inputs. Wording follows the paper's structure (what is
//! said), phrased here; each ends in a question the answer schema can constrain.

use mfnp_shared::category;

use super::query::{ImageData, Query};
use crate::candidates::Candidate;
use crate::stair_policy::CategorySet;

pub const SYSTEM: &str = "You are the navigation decider of a quadruped robot searching a \
multi-floor building for an object. Answer only with the requested JSON.";

/// Inputs of the floor question.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FloorContext {
    pub target: u8,
    pub step: u32,
    pub episode_steps: u32,
    pub objects_seen: u32,
    pub objects_total: u32,
    /// Which object categories were seen on this floor (the kind of floor they suggest matters).
    pub seen: CategorySet,
    /// E_t in [0, 1].
    pub explored_growth: f32,
    pub dt: u32,
}

/// "Should the robot search another floor now?" -> P_LLM.
pub fn floor_query(c: &FloorContext) -> Query {
    let names: Vec<&str> = (0..category::NUM_OBJECTS as u8)
        .map(|k| category::OBJECT_BASE + k)
        .filter(|&id| c.seen.contains(id))
        .map(category::name)
        .collect();
    let list = if names.is_empty() {
        "nothing recognised yet".to_owned()
    } else {
        names.join(", ")
    };
    let p = format!(
        "The robot looks for a {target}. It has at most {t_max} steps and is at step {t}. \
On this floor it has found {seen} of the {total} object types expected in the building \
({list}), and the explored area grew by {grow:.0}% in the last {dt} steps. The {target} has \
not been found on this floor. Stairs to another floor are known. Should the robot search \
another floor now? Answer yes or no.",
        target = category::name(c.target),
        t_max = c.episode_steps,
        t = c.step,
        seen = c.objects_seen,
        total = c.objects_total,
        grow = c.explored_growth * 100.0,
        dt = c.dt,
    );
    Query::yes_no(p).with_system(SYSTEM)
}

/// Pick one candidate; options are the candidate ids. Lists nearby objects per candidate.
pub fn frontier_query(target: u8, cands: &[&Candidate]) -> Query {
    let mut p = format!(
        "The robot looks for a {}. Candidate places to explore next, with the objects seen \
near each:\n",
        category::name(target)
    );
    for c in cands {
        let objs: Vec<&str> = c
            .objects
            .iter()
            .filter(|o| o.1 > 0)
            .map(|o| category::name(o.0))
            .collect();
        let list = if objs.is_empty() {
            "nothing recognised yet".to_owned()
        } else {
            objs.join(", ")
        };
        p.push_str(&format!("- {}: {list}\n", c.id));
    }
    p.push_str("Which candidate is most likely to lead to the target? Answer with its number.");
    let options = cands.iter().map(|c| i64::from(c.id)).collect();
    Query::choice(p, options).with_system(SYSTEM)
}

/// The VLM double-check of a detection -> P_vlm.
pub fn target_check_query(target: u8, image: ImageData) -> Query {
    let name = match target {
        category::PLANT => "plant or vase".to_owned(),
        t => category::name(t).replace('_', " "),
    };
    Query::yes_no(format!(
        "Is there a {name} in this image? Answer yes or no."
    ))
    .with_system(SYSTEM)
    .with_image(image)
}
