//! Candidate (frontier waypoint) selection: the >90 %-explored exclusion, ranking by the LLM
//! when it answered for this very candidate set, else by `S` plus the co-occurrence prior, and
//! repeated-selection detection that switches to free exploration for a while.
//!
//! Repeated selection (TriHelper's rule, fixed): the robot keeps picking a goal it is already
//! next to without ever clearing it. TriHelper compared against a fixed map cell standing in for
//! the robot and only against the previous goal; here the real robot position is passed in and
//! `repeat_count` consecutive picks within `repeat_radius_m` of the first pick of the run, each
//! made with the robot within `repeat_radius_m` of it, trigger free exploration for
//! `free_explore_steps`. Free exploration is deterministic (no random goal): the best eligible
//! candidate away from the stuck spot, or none (the planner explores on its own).

use serde::{Deserialize, Serialize};

use crate::geom::Point2;
use crate::prior;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Candidate {
    /// Caller's id, stable within one candidate set.
    pub id: u32,
    pub point: Point2,
    /// `S = B - alpha*D` from the planner (any scale; normalised over the set here).
    pub score: f32,
    /// Objects seen near it: (category id, cell count).
    pub objects: Vec<(u8, u32)>,
    /// Explored fraction of its surroundings in [0, 1].
    pub explored_fraction: f32,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SelectorConfig {
    /// Exclude candidates whose surroundings are explored more than this.
    pub max_explored_fraction: f32,
    pub repeat_radius_m: f32,
    /// Consecutive picks of the same spot that trigger free exploration (>= 2).
    pub repeat_count: u32,
    pub free_explore_steps: u32,
    /// Weight of the prior against normalised S, in [0, 1].
    pub prior_weight: f32,
    /// Prior of a candidate with no objects near it.
    pub prior_no_objects: f32,
}

impl Default for SelectorConfig {
    fn default() -> Self {
        Self {
            max_explored_fraction: 0.9,
            repeat_radius_m: 2.5,
            repeat_count: 3,
            free_explore_steps: 20,
            prior_weight: 0.5,
            prior_no_objects: 0.15,
        }
    }
}

/// The LLM's pick, tagged with the candidate set it was asked about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct LlmPick {
    pub set_id: u64,
    pub candidate_id: u32,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum RankSource {
    Llm,
    Prior,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Selection {
    Candidate {
        id: u32,
        point: Point2,
        source: RankSource,
    },
    /// Free exploration until `until_step`; `point` is a suggestion away from the stuck spot.
    FreeExplore {
        until_step: u32,
        point: Option<Point2>,
    },
    /// Nothing eligible.
    None,
}

#[derive(Debug, Clone, Default)]
pub struct CandidateSelector {
    cfg: SelectorConfig,
    run_anchor: Option<Point2>,
    run_len: u32,
    free_until: Option<u32>,
    stuck_at: Option<Point2>,
    /// Times free exploration was triggered (for logs and tests).
    pub free_explore_triggers: u32,
}

/// Candidates that pass the explored-fraction filter, in input order. Ask the LLM about these.
pub fn eligible<'a>(cfg: &SelectorConfig, cands: &'a [Candidate]) -> Vec<&'a Candidate> {
    cands
        .iter()
        .filter(|c| {
            c.point.is_finite()
                && c.explored_fraction.is_finite()
                && c.explored_fraction <= cfg.max_explored_fraction
        })
        .collect()
}

/// Prior ranking value of each eligible candidate: (1-w)*S_norm + w*prior, S_norm in [0, 1].
pub fn prior_values(cfg: &SelectorConfig, target: u8, cands: &[&Candidate]) -> Vec<f32> {
    let finite = |s: f32| if s.is_finite() { s } else { f32::MIN };
    let lo = cands
        .iter()
        .map(|c| finite(c.score))
        .fold(f32::MAX, f32::min);
    let hi = cands
        .iter()
        .map(|c| finite(c.score))
        .fold(f32::MIN, f32::max);
    let w = cfg.prior_weight.clamp(0.0, 1.0);
    cands
        .iter()
        .map(|c| {
            // S relative to the best S of the set (keeps ratios, unlike min-max, which would
            // put the second of two close candidates at 0); min-max only if no S is positive.
            let s = if hi > 0.0 {
                (finite(c.score) / hi).max(0.0)
            } else if hi > lo {
                (finite(c.score) - lo) / (hi - lo)
            } else {
                1.0
            };
            let p = prior::place_score(target, &c.objects, cfg.prior_no_objects);
            (1.0 - w) * s + w * p
        })
        .collect()
}

impl CandidateSelector {
    pub fn new(cfg: SelectorConfig) -> Self {
        Self {
            cfg,
            ..Self::default()
        }
    }

    /// The spot whose repeated selection started the free exploration under way.
    pub fn stuck_at(&self) -> Option<Point2> {
        self.stuck_at
    }

    pub fn config(&self) -> &SelectorConfig {
        &self.cfg
    }

    /// Forget the history (new floor, new episode).
    pub fn reset(&mut self) {
        let cfg = self.cfg.clone();
        *self = Self::new(cfg);
    }

    /// Pick a goal at `step`. `llm` is used only if its `set_id` equals `set_id` and it names an
    /// eligible candidate.
    pub fn select(
        &mut self,
        step: u32,
        agent: Point2,
        target: u8,
        set_id: u64,
        cands: &[Candidate],
        llm: Option<LlmPick>,
    ) -> Selection {
        let elig = eligible(&self.cfg, cands);
        let values = prior_values(&self.cfg, target, &elig);
        let best_prior = |exclude: Option<(Point2, f32)>| {
            elig.iter()
                .zip(&values)
                .filter(|(c, _)| {
                    // NaN distance counts as far.
                    exclude.is_none_or(|(p, r)| c.point.dist(p) >= r || c.point.dist(p).is_nan())
                })
                .max_by(|a, b| a.1.total_cmp(b.1))
                .map(|(c, _)| *c)
        };

        if let Some(until) = self.free_until {
            if step < until {
                let away = self.stuck_at.map(|p| (p, self.cfg.repeat_radius_m));
                return Selection::FreeExplore {
                    until_step: until,
                    point: best_prior(away).map(|c| c.point),
                };
            }
            self.free_until = None;
            self.stuck_at = None;
        }

        let by_llm = llm
            .filter(|p| p.set_id == set_id)
            .and_then(|p| elig.iter().find(|c| c.id == p.candidate_id).copied());
        let (chosen, source) = match by_llm {
            Some(c) => (c, RankSource::Llm),
            None => match best_prior(None) {
                Some(c) => (c, RankSource::Prior),
                None => return Selection::None,
            },
        };

        if self.is_repeat(agent, chosen.point) {
            self.free_explore_triggers += 1;
            let until = step.saturating_add(self.cfg.free_explore_steps);
            self.free_until = Some(until);
            self.stuck_at = Some(chosen.point);
            self.run_anchor = None;
            self.run_len = 0;
            let away = Some((chosen.point, self.cfg.repeat_radius_m));
            return Selection::FreeExplore {
                until_step: until,
                point: best_prior(away).map(|c| c.point),
            };
        }
        Selection::Candidate {
            id: chosen.id,
            point: chosen.point,
            source,
        }
    }

    /// Track the run of picks near one spot; true when it reaches `repeat_count`.
    fn is_repeat(&mut self, agent: Point2, pick: Point2) -> bool {
        let r = self.cfg.repeat_radius_m;
        let near_agent = agent.dist(pick) < r;
        match self.run_anchor {
            Some(a) if a.dist(pick) < r && near_agent => self.run_len += 1,
            _ => {
                self.run_anchor = Some(pick);
                self.run_len = u32::from(near_agent);
            }
        }
        self.run_len >= self.cfg.repeat_count.max(2)
    }
}
