//! Frame sources behind one trait.

use mfnp_shared::msg::{CameraFrame, NavCmd, RobotState};

use crate::segment::GroundTruth;

/// What a source did when asked for a frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Poll {
    /// A frame was written.
    Frame,
    /// Nothing new yet (real-time sources between frames).
    NotYet,
    /// The source has nothing more (end of a recording or of an episode set).
    EndOfStream,
}

pub trait FrameSource {
    /// Writes the next frame in place into `frame` (a loaned shared-memory sample: never build a
    /// frame on the stack). Header fields and the first `width * height` pixels of every plane
    /// must be written.
    fn next_frame(&mut self, now_ns: u64, frame: &mut CameraFrame) -> Result<Poll, String>;

    /// Lockstep sources advance only when the planner has answered the current frame.
    fn is_lockstep(&self) -> bool {
        false
    }

    /// The planner's answer to the frame last produced (lockstep), or each command it sends
    /// (real time).
    fn on_command(&mut self, _cmd: &NavCmd) {}

    /// Robot state the source knows itself (a lockstep simulator has no driver to report it).
    fn robot_state(&self, _now_ns: u64) -> Option<RobotState> {
        None
    }

    /// What the source knows about the frame last produced beyond the image (a simulator's
    /// instance ids), for the ground-truth segmentation backend and its noise.
    fn ground_truth(&self) -> Option<GroundTruth<'_>> {
        None
    }

    fn name(&self) -> &'static str;
}
