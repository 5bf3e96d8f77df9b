//! The agent's marks: current position (cleared and rewritten each update), past positions, and
//! explored under the agent (it stands there). Also the "agent is on stairs" probe.

use crate::channels;
use crate::floor::FloorMap;
use crate::project::CellBox;

/// Agent block around a continuous (row, col), clipped to the map.
fn agent_block(n: usize, rc: (f32, f32), r: usize) -> Option<CellBox> {
    let (ar, ac) = (rc.0.floor() as i64, rc.1.floor() as i64);
    let (lo, hi) = (-(r as i64), r as i64);
    let clip = |v: i64| v.clamp(0, n as i64 - 1) as u32;
    if ar + hi < 0 || ac + hi < 0 || ar + lo >= n as i64 || ac + lo >= n as i64 {
        return None;
    }
    Some(CellBox {
        r0: clip(ar + lo),
        r1: clip(ar + hi),
        c0: clip(ac + lo),
        c1: clip(ac + hi),
    })
}

fn fill_box(plane: &mut [u8], n: usize, b: CellBox, v: u8) -> u32 {
    let mut newly = 0;
    for r in b.r0..=b.r1 {
        for cell in &mut plane[r as usize * n + b.c0 as usize..=r as usize * n + b.c1 as usize] {
            newly += (*cell == 0 && v != 0) as u32;
            *cell = v;
        }
    }
    newly
}

pub(crate) fn clear_agent(f: &mut FloorMap) {
    if let Some(b) = f.agent_box.take() {
        let n = f.n;
        fill_box(f.plane_mut(channels::CURRENT_POSITION), n, b, 0);
    }
}

/// Current position (cleared, then written), past positions and explored (the agent stands there).
pub(crate) fn mark_agent(f: &mut FloorMap, rc: (f32, f32), radius: usize) {
    clear_agent(f);
    let n = f.n;
    let Some(b) = agent_block(n, rc, radius) else {
        return;
    };
    fill_box(f.plane_mut(channels::CURRENT_POSITION), n, b, 255);
    fill_box(f.plane_mut(channels::PAST_POSITIONS), n, b, 255);
    f.explored_cells += fill_box(f.plane_mut(channels::EXPLORED), n, b, 255);
    f.agent_box = Some(b);
}

/// True if stair evidence lies within 5 cells of the agent.
pub(crate) fn near_stairs(f: &FloorMap, stairs_ch: usize, rc: (f32, f32), thr: u8) -> bool {
    let n = f.n;
    let plane = f.plane(stairs_ch);
    agent_block(n, rc, 5).is_some_and(|b| {
        (b.r0..=b.r1).any(|r| {
            plane[r as usize * n + b.c0 as usize..=r as usize * n + b.c1 as usize]
                .iter()
                .any(|&v| v >= thr)
        })
    })
}
