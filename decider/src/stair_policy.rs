//! The MFNP floor-change decision `N = w1*f(t) + w2*O_explored/O_total + w3*(1 - E_t) + w4*P_LLM`.
//!
//! Pure: every input (step, categories seen, E_t, P_LLM, whether stairs are mapped) is passed in,
//! and the output carries every term so the log shows why it decided.
//!
//! Definitions used here (the paper names the terms, not how to measure them):
//! * `f(t) = (T - t) / T`: more remaining time favours trying another floor.
//! * `O_explored / O_total`: of the object categories *expected in the building*
//!   (`expected`, default all object classes of `mfnp_shared::category`), the fraction that the
//!   mapper has observed on the current floor (a category counts once its map channel holds at
//!   least the mapper's minimum cell count). Many kinds of room seen here means this floor has
//!   probably shown what it holds.
//! * `E_t`: proportional growth of the explored area over the last dt steps, in [0, 1], as the
//!   mapper's summary reports it (dt = `mapper.growth_window`). A floor that stopped growing
//!   favours leaving.
//! * `P_LLM`: the LLM's probability that the robot should search another floor now. Without an
//!   answer the caller passes the co-occurrence prior ([`crate::prior::floor_change_prior`]).

use serde::{Deserialize, Serialize};

/// Set of object categories as a bit mask over object *indices* (`category::object_index`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct CategorySet(pub u32);

impl CategorySet {
    /// Every object class of the shared category table.
    pub fn all_objects() -> Self {
        let n = mfnp_shared::category::NUM_OBJECTS.min(32);
        Self(if n == 32 { u32::MAX } else { (1u32 << n) - 1 })
    }

    /// Build from category *ids* (`category::CHAIR`, ...); structure ids are ignored.
    pub fn from_ids(ids: impl IntoIterator<Item = u8>) -> Self {
        let mut s = Self::default();
        for id in ids {
            s.insert(id);
        }
        s
    }

    /// Add a category by id; ids that are not objects are ignored.
    pub fn insert(&mut self, id: u8) {
        if let Some(k) = mfnp_shared::category::object_index(id).filter(|&k| k < 32) {
            self.0 |= 1 << k;
        }
    }

    pub fn contains(self, id: u8) -> bool {
        mfnp_shared::category::object_index(id).is_some_and(|k| k < 32 && self.0 & (1 << k) != 0)
    }

    pub fn len(self) -> u32 {
        self.0.count_ones()
    }

    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    pub fn intersect(self, o: Self) -> Self {
        Self(self.0 & o.0)
    }
}

/// Which terms take part (ablations). A disabled term contributes nothing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TermSwitches {
    pub time: bool,
    pub objects: bool,
    pub stagnation: bool,
    pub llm: bool,
}

impl Default for TermSwitches {
    fn default() -> Self {
        Self {
            time: true,
            objects: true,
            stagnation: true,
            llm: true,
        }
    }
}

/// Configuration. Defaults are PROVISIONAL (equal weights, threshold picked so a floor that is
/// mostly seen and no longer growing crosses it around mid-episode); tune them on episodes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StairPolicyConfig {
    /// Episode length T in steps.
    pub episode_steps: u32,
    /// No floor change while `t < no_change_first`.
    pub no_change_first: u32,
    /// ... unless P_LLM is at least `sure_p` (and the LLM term is on): then the window opens at
    /// `sure_first`. An answer that sure (or a prior that knows the target's floor is another
    /// one) need not wait for the floor to be half explored.
    pub sure_p: f32,
    pub sure_first: u32,
    /// No floor change while `t >= T - no_change_last`.
    pub no_change_last: u32,
    /// ... or, with a sure P_LLM, while `t >= T - sure_last`: staying on a floor the target is
    /// surely not on wastes the rest of the episode, so a second change (the target two floors
    /// away) may still start.
    pub sure_last: u32,
    /// w1..w4: time, objects, stagnation (1 - E_t), LLM.
    pub weights: [f32; 4],
    /// Change floor when N >= threshold.
    pub threshold: f32,
    pub terms: TermSwitches,
    /// Divide N by the sum of the enabled weights, so N stays in [0, 1] and one threshold
    /// still means the same thing when a term is switched off for an ablation.
    pub normalize: bool,
    /// O_total: object categories expected in the building.
    pub expected: CategorySet,
}

impl Default for StairPolicyConfig {
    fn default() -> Self {
        Self {
            episode_steps: 500,
            no_change_first: 150,
            sure_p: 0.8,
            sure_first: 50,
            no_change_last: 200,
            sure_last: 100,
            weights: [0.25; 4],
            threshold: 0.6,
            terms: TermSwitches::default(),
            normalize: true,
            expected: CategorySet::all_objects(),
        }
    }
}

/// Where P_LLM came from, for the log.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum PSource {
    Llm,
    Prior,
}

/// Inputs for one evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StairInputs {
    /// Episode step t.
    pub step: u32,
    /// E_stair: stairs are mapped on this floor (and usable: not the ones just came down/up).
    pub stairs_mapped: bool,
    /// Stair policy not in its cool-down (see [`crate::inter_floor::InterFloor::stair_policy_enabled`]).
    pub enabled: bool,
    /// Object categories observed on this floor.
    pub seen_on_floor: CategorySet,
    /// E_t in [0, 1]; `None` (no history yet) counts as 1: still growing, no push to leave.
    pub explored_growth: Option<f32>,
    /// P_LLM in [0, 1] and its source.
    pub p_llm: f32,
    pub p_source: PSource,
}

/// Why no floor change is allowed right now.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Gate {
    Open,
    NoStairs,
    TooEarly,
    TooLate,
    CoolDown,
}

/// Every term at the moment of decision.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StairTerms {
    pub step: u32,
    pub f_t: f32,
    pub objects_seen: u32,
    pub objects_total: u32,
    pub object_ratio: f32,
    pub e_t: f32,
    pub p_llm: f32,
    pub p_source: PSource,
    /// w_i * term_i for each enabled term (0 for disabled ones), before normalisation.
    pub contributions: [f32; 4],
    pub n: f32,
    pub threshold: f32,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StairDecision {
    /// True only when the gate is open and N >= threshold.
    pub change_floor: bool,
    pub gate: Gate,
    pub terms: StairTerms,
}

fn unit(x: f32) -> f32 {
    if x.is_finite() {
        x.clamp(0.0, 1.0)
    } else {
        0.0
    }
}

impl StairPolicyConfig {
    /// True when the step lies in the window where a floor change may happen.
    pub fn in_window(&self, step: u32) -> Gate {
        self.in_window_with(step, None)
    }

    /// [`Self::in_window`] given P_LLM (`None`: the LLM term is off).
    pub fn in_window_with(&self, step: u32, p_llm: Option<f32>) -> Gate {
        let (first, last) = if p_llm.is_some_and(|p| p >= self.sure_p) {
            (
                self.sure_first.min(self.no_change_first),
                self.sure_last.min(self.no_change_last),
            )
        } else {
            (self.no_change_first, self.no_change_last)
        };
        if step < first {
            Gate::TooEarly
        } else if step >= self.episode_steps.saturating_sub(last) {
            Gate::TooLate
        } else {
            Gate::Open
        }
    }

    /// Evaluate N. Terms are computed even when the gate is closed, for logging.
    pub fn evaluate(&self, inp: &StairInputs) -> StairDecision {
        let t_max = self.episode_steps.max(1) as f32;
        let f_t = unit((t_max - inp.step as f32) / t_max);
        let expected = self.expected;
        let seen = inp.seen_on_floor.intersect(expected);
        let object_ratio = if expected.is_empty() {
            0.0
        } else {
            seen.len() as f32 / expected.len() as f32
        };
        let e_t = inp.explored_growth.map_or(1.0, unit);
        let p_llm = unit(inp.p_llm);
        let values = [f_t, object_ratio, 1.0 - e_t, p_llm];
        let on = [
            self.terms.time,
            self.terms.objects,
            self.terms.stagnation,
            self.terms.llm,
        ];
        let mut contributions = [0.0f32; 4];
        let mut wsum = 0.0f32;
        for i in 0..4 {
            let w = if self.weights[i].is_finite() {
                self.weights[i].max(0.0)
            } else {
                0.0
            };
            if on[i] {
                contributions[i] = w * values[i];
                wsum += w;
            }
        }
        let raw: f32 = contributions.iter().sum();
        let n = if self.normalize {
            if wsum > 0.0 {
                raw / wsum
            } else {
                0.0
            }
        } else {
            raw
        };
        let gate = if !inp.stairs_mapped {
            Gate::NoStairs
        } else if !inp.enabled {
            Gate::CoolDown
        } else {
            let llm_on = self.terms.llm && self.weights[3] > 0.0;
            self.in_window_with(inp.step, llm_on.then_some(p_llm))
        };
        // A threshold of NaN never fires.
        let change_floor = gate == Gate::Open && wsum > 0.0 && n >= self.threshold;
        StairDecision {
            change_floor,
            gate,
            terms: StairTerms {
                step: inp.step,
                f_t,
                objects_seen: seen.len(),
                objects_total: expected.len(),
                object_ratio,
                e_t,
                p_llm,
                p_source: inp.p_source,
                contributions,
                n,
                threshold: self.threshold,
            },
        }
    }
}
