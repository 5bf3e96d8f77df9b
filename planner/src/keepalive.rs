//! The command sent again before a re-plan. A re-plan (inflation and up to three fast-marching
//! solves when the goal is cut off) can take longer than a control period; the command it yields
//! then went out more than `planner.cmd_valid_ms` after the one before, the driver's deadman
//! stopped the dog in between (val-mini 00016 in real time: 62 stops, re-plans up to 27 ms at
//! 50 Hz with commands valid for 40 ms). The last motion command, re-stamped, covers the re-plan:
//! the dog keeps the motion it was given a period ago for the few milliseconds the re-plan takes,
//! which the deadman would have allowed it anyway.

use mfnp_shared::msg::{NavCmd, CMD_VELOCITY};

/// The last command again, stamped `now` and valid for `valid_ns`, if it asked for motion and
/// is still valid (a stand needs no cover: the deadman's stop is a stand; an expired command
/// is not renewed, so a stalled loop still ends in the deadman's stop).
pub fn renewed(last: Option<&NavCmd>, seq: u64, now_ns: u64, valid_ns: u64) -> Option<NavCmd> {
    last.filter(|c| c.kind == CMD_VELOCITY && now_ns < c.valid_until_ns)
        .map(|c| NavCmd {
            seq,
            stamp_ns: now_ns,
            valid_until_ns: now_ns + valid_ns,
            ..*c
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use mfnp_shared::msg::{CMD_STAND, GAIT_STAIRS};

    fn walking(valid_until_ns: u64) -> NavCmd {
        NavCmd {
            seq: 7,
            stamp_ns: 100,
            valid_until_ns,
            kind: CMD_VELOCITY,
            gait: GAIT_STAIRS,
            vx: 0.25,
            yaw_rate: -0.1,
            ..NavCmd::default()
        }
    }

    #[test]
    fn a_motion_command_still_valid_is_renewed_unchanged_but_for_seq_and_stamps() {
        let last = walking(140);
        let c = renewed(Some(&last), 8, 120, 40).expect("renewed");
        assert_eq!((c.seq, c.stamp_ns, c.valid_until_ns), (8, 120, 160));
        assert_eq!(
            NavCmd {
                seq: 7,
                stamp_ns: 100,
                valid_until_ns: 140,
                ..c
            },
            last
        );
    }

    #[test]
    fn a_stand_an_expired_command_or_none_is_not_renewed() {
        let stand = NavCmd {
            kind: CMD_STAND,
            valid_until_ns: 140,
            ..NavCmd::default()
        };
        assert_eq!(renewed(Some(&stand), 8, 120, 40), None);
        assert_eq!(renewed(Some(&walking(140)), 8, 140, 40), None);
        assert_eq!(renewed(None, 8, 120, 40), None);
    }
}
