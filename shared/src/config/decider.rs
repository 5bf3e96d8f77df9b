//! `[decider]`: the MFNP policy and its LLM/VLM servers.

use serde::{Deserialize, Serialize};

use super::Problems;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DeciderConfig {
    /// Turn the stair (floor change) policy off for the single-floor baseline.
    pub stair_policy: bool,
    pub stair: StairPolicyConfig,
    /// Weight of the frontier size against its distance, S = B - alpha * D (cells per metre).
    /// 5 was best of 0, 2.5, 5, 10 and 20 in the sweep on tuning buildings (docs/evaluation.md).
    pub alpha: f32,
    /// Unexplored pockets up to this area enclosed by explored cells and obstacles (behind
    /// furniture, under a table) are no frontier: the camera cannot see into them from
    /// anywhere, and going to look costs a walk. 0 keeps every pocket.
    pub frontier_pocket_m2: f32,
    /// A frontier's B counts its length up to this many metres (0: no cap), so a wide
    /// opening does not outrank a door much nearer. Off: 2.5 m won 7 episodes on tuning
    /// buildings 0..32 but lost 2 on 32..64 and 3 on val (docs/evaluation.md), so noise.
    pub frontier_size_cap_m: f32,
    /// Metres of way one radian of turning counts as in a frontier's score: the turn from the
    /// robot's heading to the way to the frontier (its bearing 1 m along), charged at alpha
    /// like D. 0: turns not counted (the default: 0.25, 0.477 and 1 m/rad were noise on tuning
    /// buildings, stop 41). A lockstep turn of 30 degrees takes one step, as long as a 0.25 m
    /// step forward: 0.477 m/rad.
    pub frontier_turn_m_per_rad: f32,
    /// Turn this far on the spot before exploring, at the start of an episode (360 minus the
    /// camera's field of view sees all around); 0: set off at once.
    pub look_around_deg: f32,
    /// Turn on the spot again on arriving on a new floor.
    pub look_on_new_floor: bool,
    /// Camera tilt while the way wanted is down (to the target's usual floor or to floors not
    /// visited), degrees in whole 30-degree tilts, negative down; level otherwise. A level
    /// camera at 0.88 m never sees a flight going down from near its head (the flight falls
    /// about as steeply as the view's lower edge), a tilted one cannot see a flight going up.
    /// For a target mounted high (a TV) only while a flight down is walked to, or looked for
    /// when `tilt_seeking_mounted_high` is on.
    pub down_tilt_deg: f32,
    /// For a target mounted high, tilt while a flight down is looked for (seeking stairs), not
    /// only while one is walked to. On (default): flights down are found sooner. Off: the
    /// camera stays level while the floor is still explored, so a TV on it can be seen; off
    /// won val 00113 but lost three other-floor TV searches (`out/val44`), and changed nothing
    /// on tuning buildings 0..32 (`out/sweep44`).
    pub tilt_seeking_mounted_high: bool,
    /// With `tilt_seeking_mounted_high` on, level the camera for `seek_glance_steps` of every
    /// this many steps while seeking stairs for a target mounted high, so a TV on the floor
    /// being left can still be seen (two LOOK actions a glance); 0: never.
    pub seek_glance_every_steps: u32,
    /// Steps of each glance (at the start of its period), < `seek_glance_every_steps`.
    pub seek_glance_steps: u32,
    /// The floor prior's usual floors (`decider/src/floor_prior.rs`): targets usually found on
    /// the ground floor (living room, kitchen) and on an upper floor (bedrooms), by category
    /// name. A target in neither list is found on any floor. A building laid out otherwise (an
    /// office, a house with the living room upstairs) sets its own.
    pub ground_floor_targets: Vec<String>,
    pub upper_floor_targets: Vec<String>,
    /// Re-select the exploration goal every N steps.
    pub replan_every: u32,
    /// Drop frontier goals that going there did not clear: reached twice, or held for a
    /// re-plan window without a forward step (`decider/src/spent.rs`).
    pub spent_goals: bool,
    /// When the stair decision would fire but no flight is mapped on this floor, rank frontiers
    /// for finding stairs (near stair evidence first, rooms last) instead of for the target.
    pub seek_stairs: bool,
    /// While seeking stairs, walk to the nearest stair cells seen that are not told apart as a
    /// flight (the top of a flight glimpsed through a door) and look, before ranking frontiers.
    pub stair_leads: bool,
    /// A lead whose stair cells all stand high above the floor (a flight's top seen from below)
    /// is walked to at the flight's guessed foot first: down the cells' height gradient, the
    /// top's height over a 0.6 slope away (`decider/src/process/stair_foot.rs`).
    pub stair_foot_leads: bool,
    /// Weight of the segmentation in C = beta * P_seg + (1 - beta) * P_vlm.
    pub beta: f32,
    /// Accept a detection when C reaches this.
    pub confirm_threshold: f32,
    /// Minimum target cells in the map before a detection counts.
    pub min_target_cells: u32,
    /// A target cell counts once the frames that labelled it with the target are this share of
    /// the frames that labelled it with any object class, plus `label_prior_frames`: a detector
    /// that reads a chair as a sofa now and then does not make it a sofa. The mapper's summary
    /// ("seen on this floor", which feeds the floor-change prior) counts object cells by the
    /// same rule.
    pub label_share: f32,
    /// Frames added to a cell's object frames before the share is taken (0.6 with 2: a cell
    /// labelled the target in each of its first 3 frames counts).
    pub label_prior_frames: f32,
    /// Without a VLM, a detection is confirmed if its cells' share (labelled target over
    /// labelled any object) reaches this.
    pub seg_only_threshold: f32,
    /// Give a confirmed target up after this many steps without getting 0.25 m nearer to it
    /// (an object with nowhere to stand beside it); 0: chase it to the end.
    pub target_give_up_steps: u32,
    pub llm: LlmConfig,
    pub vlm: LlmConfig,
}

impl Default for DeciderConfig {
    fn default() -> Self {
        Self {
            stair_policy: true,
            stair: StairPolicyConfig::default(),
            alpha: 5.0,
            frontier_pocket_m2: 1.0,
            frontier_size_cap_m: 0.0,
            frontier_turn_m_per_rad: 0.0,
            look_around_deg: 300.0,
            look_on_new_floor: true,
            down_tilt_deg: -30.0,
            tilt_seeking_mounted_high: true,
            seek_glance_every_steps: 0,
            seek_glance_steps: 8,
            ground_floor_targets: vec!["sofa".into(), "tv_monitor".into()],
            upper_floor_targets: vec!["bed".into()],
            replan_every: 10,
            spent_goals: true,
            seek_stairs: true,
            stair_leads: true,
            stair_foot_leads: true,
            beta: 0.5,
            confirm_threshold: 0.6,
            min_target_cells: 4,
            label_share: crate::label_share::LabelShare::DEFAULT.min,
            label_prior_frames: crate::label_share::LabelShare::DEFAULT.prior_frames,
            seg_only_threshold: 0.6,
            target_give_up_steps: 150,
            llm: LlmConfig::default(),
            vlm: LlmConfig {
                timeout_ms: 5000,
                ..LlmConfig::default()
            },
        }
    }
}

/// N = w1 f(t) + w2 O_explored/O_total + w3 (1 - E_t) + w4 P_LLM, compared with `threshold`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StairPolicyConfig {
    pub w_time: f32,
    pub w_objects: f32,
    pub w_explored: f32,
    pub w_llm: f32,
    pub threshold: f32,
    /// No floor change in the first / last steps of an episode.
    pub min_step: u32,
    pub margin_end: u32,
    /// A P_LLM of at least `sure_p` (an answer, or the floor prior knowing that the target's
    /// usual floor is another one) opens the window at `sure_min_step` instead of `min_step`,
    /// and closes it `sure_margin_end` steps before the end instead of `margin_end`.
    pub sure_p: f32,
    pub sure_min_step: u32,
    pub sure_margin_end: u32,
    /// Give up a floor change after this many steps and cool down ...
    pub timeout_steps: u32,
    /// ... unless the walk to the flight came 0.3 m nearer its entrance in the last this many
    /// steps (0 = a fixed budget); never past twice `timeout_steps`.
    pub progress_steps: u32,
    /// ... or after this many steps on the flight (counted from stepping onto it).
    pub climb_timeout_steps: u32,
    pub cooldown_steps: u32,
}

impl Default for StairPolicyConfig {
    fn default() -> Self {
        Self {
            w_time: 0.25,
            w_objects: 0.25,
            w_explored: 0.25,
            w_llm: 0.25,
            threshold: 0.6,
            min_step: 150,
            margin_end: 200,
            sure_p: 0.8,
            sure_min_step: 50,
            sure_margin_end: 100,
            timeout_steps: 200,
            progress_steps: 50,
            climb_timeout_steps: 100,
            cooldown_steps: 50,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ServerKind {
    LlamaCpp,
    Vllm,
    Ollama,
}

/// An OpenAI-compatible chat-completions server. An empty `url` means none: the decider uses its
/// embedded co-occurrence prior instead (and says so).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LlmConfig {
    pub url: String,
    pub model: String,
    pub kind: ServerKind,
    /// Environment variable that holds the API key (never logged).
    pub api_key_env: String,
    /// File that holds the API key, if the variable is unset.
    pub api_key_file: String,
    pub connect_timeout_ms: u64,
    pub timeout_ms: u64,
    pub retries: u32,
    /// Consecutive failures that open the circuit breaker.
    pub breaker_failures: u32,
    pub breaker_cooldown_ms: u64,
}

impl Default for LlmConfig {
    fn default() -> Self {
        Self {
            url: String::new(),
            model: "qwen2".into(),
            kind: ServerKind::LlamaCpp,
            api_key_env: "MFNP_LLM_API_KEY".into(),
            api_key_file: String::new(),
            connect_timeout_ms: 1000,
            timeout_ms: 10_000,
            retries: 1,
            breaker_failures: 3,
            breaker_cooldown_ms: 30_000,
        }
    }
}

impl LlmConfig {
    fn check(&self, key: &str, p: &mut Problems) {
        if !self.url.is_empty()
            && !self.url.starts_with("http://")
            && !self.url.starts_with("https://")
        {
            p.add(
                &format!("{key}.url"),
                "must start with http:// or https:// (or be empty)",
            );
        }
        if self.connect_timeout_ms == 0 || self.connect_timeout_ms > self.timeout_ms {
            p.add(
                &format!("{key}.connect_timeout_ms"),
                "must be > 0 and <= timeout_ms",
            );
        }
        if self.timeout_ms > 120_000 {
            p.add(&format!("{key}.timeout_ms"), "must be <= 120000");
        }
        if self.retries > 10 {
            p.add(&format!("{key}.retries"), "must be <= 10");
        }
        if self.breaker_failures == 0 {
            p.add(&format!("{key}.breaker_failures"), "must be >= 1");
        }
    }
}

impl DeciderConfig {
    pub(super) fn check(&self, p: &mut Problems) {
        let s = &self.stair;
        for (k, v) in [
            ("decider.stair.w_time", s.w_time),
            ("decider.stair.w_objects", s.w_objects),
            ("decider.stair.w_explored", s.w_explored),
            ("decider.stair.w_llm", s.w_llm),
        ] {
            p.range(k, v as f64, 0.0, 10.0);
        }
        p.range("decider.stair.threshold", s.threshold as f64, 0.0, 40.0);
        p.range("decider.stair.sure_p", s.sure_p as f64, 0.0, 1.0);
        if s.climb_timeout_steps == 0 {
            p.add("decider.stair.climb_timeout_steps", "must be >= 1");
        }
        if s.timeout_steps == 0 {
            p.add("decider.stair.timeout_steps", "must be >= 1");
        }
        if self.seek_glance_every_steps > 0
            && self.seek_glance_steps >= self.seek_glance_every_steps
        {
            p.add(
                "decider.seek_glance_steps",
                "must be < seek_glance_every_steps (or that 0)",
            );
        }
        for (key, names) in [
            ("decider.ground_floor_targets", &self.ground_floor_targets),
            ("decider.upper_floor_targets", &self.upper_floor_targets),
        ] {
            for n in names {
                if crate::category::id_of(n)
                    .and_then(crate::category::object_index)
                    .is_none()
                {
                    p.add(key, format!("{n:?} is not an object category"));
                }
            }
        }
        if let Some(n) = self
            .ground_floor_targets
            .iter()
            .find(|n| self.upper_floor_targets.contains(n))
        {
            p.add(
                "decider.upper_floor_targets",
                format!("{n:?} is in ground_floor_targets too"),
            );
        }
        p.range("decider.alpha", self.alpha as f64, 0.0, 1000.0);
        p.range(
            "decider.frontier_pocket_m2",
            self.frontier_pocket_m2 as f64,
            0.0,
            10.0,
        );
        p.range(
            "decider.frontier_size_cap_m",
            self.frontier_size_cap_m as f64,
            0.0,
            100.0,
        );
        p.range(
            "decider.frontier_turn_m_per_rad",
            self.frontier_turn_m_per_rad as f64,
            0.0,
            100.0,
        );
        p.range(
            "decider.look_around_deg",
            self.look_around_deg as f64,
            0.0,
            720.0,
        );
        if self.replan_every == 0 {
            p.add("decider.replan_every", "must be >= 1");
        }
        p.range("decider.beta", self.beta as f64, 0.0, 1.0);
        p.range(
            "decider.confirm_threshold",
            self.confirm_threshold as f64,
            0.0,
            1.0,
        );
        p.range("decider.label_share", self.label_share as f64, 0.0, 1.0);
        p.range(
            "decider.label_prior_frames",
            self.label_prior_frames as f64,
            0.0,
            255.0,
        );
        p.range(
            "decider.seg_only_threshold",
            self.seg_only_threshold as f64,
            0.0,
            1.0,
        );
        self.llm.check("decider.llm", p);
        self.vlm.check("decider.vlm", p);
    }
}
