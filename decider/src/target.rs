//! Target detection: map evidence (enough cells in the target channel, each labelled the target
//! consistently over the frames that labelled it, not "any cell > 0"), double-checked by the
//! VLM with `C = beta*P_seg + (1-beta)*P_vlm >= threshold`.
//! A rejected detection's location is remembered so it does not retrigger; once confirmed the
//! goal stays (whether it was reached is the planner's call) unless the robot stops getting
//! nearer to it: an object with nowhere to stand beside it (a plant boxed in by furniture) is
//! otherwise chased until the episode ends, while another one of its kind may be a room away.

use serde::{Deserialize, Serialize};

use crate::geom::Point2;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TargetConfig {
    /// Minimum target-channel cells of one blob before it counts (5 cm cells: 20 = 0.05 m^2).
    /// PROVISIONAL.
    pub min_cells: u32,
    /// beta of C = beta*P_seg + (1-beta)*P_vlm. PROVISIONAL.
    pub beta: f32,
    pub threshold: f32,
    /// A new detection within this radius of a rejected one is ignored.
    pub suppress_radius_m: f32,
    /// Steps to wait for a VLM answer before deciding on P_seg alone.
    pub vlm_wait_steps: u32,
    /// Without any VLM answer, C = P_seg, and must reach this (stricter than `threshold`).
    pub seg_only_threshold: f32,
    /// A confirmed target the robot has not got `give_up_progress_m` nearer to (straight line)
    /// for this many steps is abandoned and suppressed within `give_up_radius_m`; 0: never.
    pub give_up_steps: u32,
    pub give_up_progress_m: f32,
    /// Wider than `suppress_radius_m`: the cells nearest the robot move round the object's
    /// outline as it walks, and one object must not be picked up again from its other side.
    pub give_up_radius_m: f32,
}

impl Default for TargetConfig {
    fn default() -> Self {
        Self {
            min_cells: 20,
            beta: 0.4,
            threshold: 0.6,
            suppress_radius_m: 1.0,
            vlm_wait_steps: 15,
            seg_only_threshold: 0.9,
            give_up_steps: 0,
            give_up_progress_m: 0.25,
            give_up_radius_m: 2.0,
        }
    }
}

/// The target blob the mapper sees this step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TargetEvidence {
    /// Cells of the target channel in the blob.
    pub cells: u32,
    /// Blob centroid (or nearest cell), world frame.
    pub point: Point2,
    /// Segmentation confidence in [0, 1]: the share of the cells' labelled frames that gave
    /// them the target class (ground-truth segmentation: 1, but for cells shared with another
    /// object).
    pub p_seg: f32,
}

/// C = beta*P_seg + (1-beta)*P_vlm, inputs clamped to [0, 1]; NaN counts as 0.
pub fn fuse(beta: f32, p_seg: f32, p_vlm: f32) -> f32 {
    let u = |x: f32| {
        if x.is_finite() {
            x.clamp(0.0, 1.0)
        } else {
            0.0
        }
    };
    let b = u(beta);
    b * u(p_seg) + (1.0 - b) * u(p_vlm)
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum TargetState {
    Searching,
    /// Waiting for the VLM; `check_id` tags the VLM request for this detection.
    Pending {
        point: Point2,
        p_seg: f32,
        since: u32,
        check_id: u64,
    },
    Confirmed {
        point: Point2,
        c: f32,
    },
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum TargetEvent {
    /// Ask the VLM about the current frame; answer with `vlm_answer(check_id, ..)`.
    RequestVlmCheck {
        step: u32,
        check_id: u64,
        point: Point2,
    },
    Confirmed {
        step: u32,
        point: Point2,
        c: f32,
        p_vlm: Option<f32>,
    },
    Rejected {
        step: u32,
        point: Point2,
        c: f32,
        p_vlm: Option<f32>,
    },
    /// The confirmed target was given up: no progress towards it for `give_up_steps`.
    Abandoned {
        step: u32,
        point: Point2,
        /// The robot's distance to it when it was given up.
        distance_m: f32,
    },
}

#[derive(Debug, Clone)]
pub struct TargetDetector {
    cfg: TargetConfig,
    state: TargetState,
    /// Points (and their radius) detections near which are ignored.
    suppressed: Vec<(Point2, f32)>,
    /// While confirmed: the robot's distance to the target when it last got
    /// `give_up_progress_m` nearer, and that step.
    progress: Option<(f32, u32)>,
    next_check: u64,
    events: Vec<TargetEvent>,
}

impl TargetDetector {
    pub fn new(cfg: TargetConfig) -> Self {
        Self {
            cfg,
            state: TargetState::Searching,
            suppressed: Vec::new(),
            progress: None,
            next_check: 1,
            events: Vec::new(),
        }
    }

    pub fn state(&self) -> TargetState {
        self.state
    }

    /// The confirmed target location: the planner's goal (it decides "reached" and stops).
    pub fn goal(&self) -> Option<Point2> {
        match self.state {
            TargetState::Confirmed { point, .. } => Some(point),
            _ => None,
        }
    }

    /// Detections within the radius of one of these points are ignored.
    pub fn suppressed(&self) -> &[(Point2, f32)] {
        &self.suppressed
    }

    pub fn drain_events(&mut self) -> Vec<TargetEvent> {
        std::mem::take(&mut self.events)
    }

    /// Forget a floor's detections (rejections are per floor: coordinates are per floor).
    pub fn reset_floor(&mut self) {
        self.suppressed.clear();
        if matches!(self.state, TargetState::Pending { .. }) {
            self.state = TargetState::Searching;
        }
    }

    pub fn is_suppressed(&self, p: Point2) -> bool {
        self.suppressed.iter().any(|&(s, r)| s.dist(p) < r)
    }

    /// While a target is confirmed, watch the robot's distance to it; give it up (back to
    /// searching, the target suppressed) once `give_up_steps` pass without progress.
    pub fn watch_progress(&mut self, step: u32, agent: Point2) {
        let TargetState::Confirmed { point, .. } = self.state else {
            self.progress = None;
            return;
        };
        if self.cfg.give_up_steps == 0 || !agent.is_finite() {
            return;
        }
        let d = point.dist(agent);
        match self.progress {
            Some((mark, since)) if d > mark - self.cfg.give_up_progress_m => {
                if step.saturating_sub(since) >= self.cfg.give_up_steps {
                    self.suppressed.push((point, self.cfg.give_up_radius_m));
                    self.state = TargetState::Searching;
                    self.progress = None;
                    self.events.push(TargetEvent::Abandoned {
                        step,
                        point,
                        distance_m: d,
                    });
                }
            }
            _ => self.progress = Some((d, step)),
        }
    }

    /// Feed this step's map evidence (None when the target channel is empty).
    pub fn update(&mut self, step: u32, evidence: Option<TargetEvidence>) {
        match self.state {
            TargetState::Confirmed { .. } => {}
            TargetState::Pending {
                point,
                p_seg,
                since,
                ..
            } => {
                if step.saturating_sub(since) >= self.cfg.vlm_wait_steps {
                    // No VLM answer in time: decide on the segmentation alone, stricter.
                    let ok = p_seg.is_finite() && p_seg >= self.cfg.seg_only_threshold;
                    self.decide(step, point, p_seg, None, ok);
                }
            }
            TargetState::Searching => {
                let Some(ev) = evidence else { return };
                if ev.cells < self.cfg.min_cells.max(1)
                    || !ev.point.is_finite()
                    || self.is_suppressed(ev.point)
                {
                    return;
                }
                let check_id = self.next_check;
                self.next_check += 1;
                let p_seg = if ev.p_seg.is_finite() {
                    ev.p_seg.clamp(0.0, 1.0)
                } else {
                    0.0
                };
                self.state = TargetState::Pending {
                    point: ev.point,
                    p_seg,
                    since: step,
                    check_id,
                };
                self.events.push(TargetEvent::RequestVlmCheck {
                    step,
                    check_id,
                    point: ev.point,
                });
            }
        }
    }

    /// A VLM answer P_vlm for `check_id`. Answers for another check are ignored (returns false).
    pub fn vlm_answer(&mut self, step: u32, check_id: u64, p_vlm: f32) -> bool {
        let TargetState::Pending {
            point,
            p_seg,
            check_id: want,
            ..
        } = self.state
        else {
            return false;
        };
        if want != check_id {
            return false;
        }
        let c = fuse(self.cfg.beta, p_seg, p_vlm);
        let ok = c >= self.cfg.threshold;
        self.decide(step, point, c, Some(p_vlm), ok);
        true
    }

    fn decide(&mut self, step: u32, point: Point2, c: f32, p_vlm: Option<f32>, ok: bool) {
        if ok {
            self.state = TargetState::Confirmed { point, c };
            self.events.push(TargetEvent::Confirmed {
                step,
                point,
                c,
                p_vlm,
            });
        } else {
            self.suppressed.push((point, self.cfg.suppress_radius_m));
            self.state = TargetState::Searching;
            self.events.push(TargetEvent::Rejected {
                step,
                point,
                c,
                p_vlm,
            });
        }
    }
}
