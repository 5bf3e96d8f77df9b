//! Real-time re-planning off the control tick, in the "anytime" shape: a tick that needs a new
//! field (a new map or goal) hands the re-plan to the thread and answers at once with what it
//! has: the field of the same goal from an older map, the field of the previous point along a
//! flight, or, for a goal with no field yet, standing still. The loop sleeps on the re-plan in
//! flight (no newer map can be handed over meanwhile) and ticks as soon as it is done, when
//! the field is installed.

use std::time::Duration;

use crate::navigate::{GoalSpec, MapView, NavParams, Navigator};
use crate::replan_thread::{Built, JobTag, ReplanThread, ThreadGone};

/// What the navigator's field can do for the goal of a tick.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FieldFor {
    /// Built for this goal (from this map or an older one).
    ThisGoal,
    /// Built for the point just before this one along the same flight: walked on, as the
    /// points are.
    EarlierPoint,
    /// Nothing to pursue yet.
    Nothing,
}

pub struct BackgroundPlanner {
    thread: ReplanThread,
    /// What the navigator's field was built for, if it can be pursued.
    front: Option<JobTag>,
    /// A field that came in while the loop slept, installed by the next step.
    finished: Option<Built>,
    /// Re-plans handed over.
    pub submitted: u64,
}

impl BackgroundPlanner {
    pub fn spawn(params: NavParams) -> std::io::Result<Self> {
        Ok(Self {
            thread: ReplanThread::spawn(params)?,
            front: None,
            finished: None,
            submitted: 0,
        })
    }

    /// Install a finished field; if the navigator's field is not for `tag.key()` and no re-plan
    /// is in flight, hand one over. Never waits.
    pub fn step(
        &mut self,
        nav: &mut Navigator,
        tag: JobTag,
        map: &MapView,
        goal: &GoalSpec,
        agent: (f32, f32, f32),
    ) -> Result<FieldFor, ThreadGone> {
        let done = match self.finished.take() {
            Some(built) => Some(built),
            None => self.thread.try_take()?,
        };
        if let Some(built) = done {
            self.install(nav, built);
        }
        if nav.field_key() != Some(tag.key()) && !self.thread.busy() {
            let marks = nav.marks_of(map.floor);
            if self.thread.submit(tag, map, goal, agent, marks)? {
                self.submitted += 1;
            }
        }
        Ok(self.field_for(&tag, goal))
    }

    /// A re-plan is in flight.
    pub fn busy(&self) -> bool {
        self.thread.busy()
    }

    /// Sleep until the re-plan in flight is done, at most `timeout`; true when it is (the
    /// loop then ticks at once, as for a new map, and the step installs it).
    pub fn wait_finished(&mut self, timeout: Duration) -> Result<bool, ThreadGone> {
        Ok(match self.thread.wait(timeout)? {
            Some(built) => {
                self.finished = Some(built);
                true
            }
            None => false,
        })
    }

    fn install(&mut self, nav: &mut Navigator, built: Built) {
        let tag = built.tag;
        let old = nav.install_field(built.field, tag.key(), tag.marks_version);
        self.thread.give_back(old);
        self.front = built.ok.then_some(tag);
    }

    /// Whether the field in hand serves the goal of `tag`: only a field of the same episode
    /// and floor does, and of another goal only the point just before along a flight.
    pub fn field_for(&self, tag: &JobTag, goal: &GoalSpec) -> FieldFor {
        let Some(f) = self
            .front
            .filter(|f| f.episode == tag.episode && f.floor == tag.floor)
        else {
            return FieldFor::Nothing;
        };
        if f.goal == tag.goal {
            FieldFor::ThisGoal
        } else if goal.pass_through && tag.follows(&f) {
            FieldFor::EarlierPoint
        } else {
            FieldFor::Nothing
        }
    }

    /// What the field in hand was built from (its map's sequence number and frame stamps).
    pub fn front(&self) -> Option<JobTag> {
        self.front
    }
}
