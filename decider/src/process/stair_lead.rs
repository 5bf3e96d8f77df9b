//! Stair cells seen but not told apart as a flight, walked to while the stair decision wants
//! another floor and no flight is mapped here.
//!
//! The top of a flight glimpsed through a door, or the edge of one seen past a wall, is a line of
//! stair cells all well above the floor with no level end: no flight, so the decision's gate
//! stays shut, and ranking frontiers for stairs only favours a frontier whose surroundings happen
//! to hold those cells, one re-plan window at a time (tuning 00006: 23 such cells 1.8-2.35 m up,
//! seen from the stair room's door at step 60; the goal switched every 10 steps among frontiers
//! and the robot never went in). The robot walks to the nearest such evidence instead and looks;
//! a lead it reached, or could not get nearer, is not taken again (the frontiers ranked for
//! stairs take over), but the foot guessed from its cells, once they show a slope, still is.

use mfnp_shared::category;
use mfnp_shared::msg::{stair_height_m, CH_TAG_STAIR_HEIGHT};

use super::flights::Flight;
use super::map_features::MapWindow;
use crate::Point2;

/// A lead needs this many stair cells within [`CLUSTER_M`] of it (a few stray cells of a noisy
/// segmentation are no lead).
const MIN_CELLS: usize = 8;
const CLUSTER_M: f32 = 1.0;
/// Stair cells this near a flight already told apart (the one just taken, one going the wrong
/// way) belong to it.
const FLIGHT_MARGIN_M: f32 = 1.0;
/// A lead is reached this near (from there the camera sees what there is to see of it).
const REACHED_M: f32 = 1.0;
/// Less movement than this over a re-plan window spends the lead (it cannot be got nearer).
const MIN_MOVE_M: f32 = 0.15;
/// Stair cells this near a spent lead are not taken again (a lead is one cell of a line or
/// patch up to a couple of metres long).
const SPENT_RADIUS_M: f32 = 2.0;
/// Sorted by distance, this many nearest cells are tried as the lead.
const TRIED: usize = 64;
/// The stair cells this near a lead are the part of a flight its foot is guessed from.
const FOOT_CLUSTER_M: f32 = 2.0;

#[derive(Debug, Clone, Default)]
pub(super) struct StairLeads {
    /// Walk to the guessed foot of a flight whose upper part alone is seen (`stair_foot.rs`)
    /// before its cells themselves.
    feet: bool,
    /// (floor, lead).
    spent: Vec<(i32, Point2)>,
    /// The lead in force: floor, lead, the agent where it was picked.
    held: Option<(i32, Point2, Point2)>,
}

impl StairLeads {
    pub fn new(feet: bool) -> Self {
        Self {
            feet,
            ..Self::default()
        }
    }

    /// True when the lead in force is reached (a re-pick is due at once).
    pub fn reached(&self, floor: i32, agent: Point2) -> bool {
        self.held
            .is_some_and(|(f, p, _)| f == floor && p.dist(agent) < REACHED_M)
    }

    /// Before a re-pick: spend the lead in force if it was reached or the agent did not move.
    /// Returns the lead spent.
    pub fn review(&mut self, floor: i32, agent: Point2) -> Option<Point2> {
        let (f, lead, at_pick) = self.held.take()?;
        if f != floor || !agent.is_finite() {
            return None;
        }
        let spend = lead.dist(agent) < REACHED_M || agent.dist(at_pick) < MIN_MOVE_M;
        if spend {
            self.spent.push((floor, lead));
        }
        spend.then_some(lead)
    }

    /// The nearest stair evidence not part of a flight in `found` and not near a spent lead,
    /// with at least [`MIN_CELLS`] stair cells around it; it becomes the lead in force.
    pub fn pick(
        &mut self,
        w: &MapWindow,
        found: &[Flight],
        min_points: u8,
        floor: i32,
        agent: Point2,
    ) -> Option<Point2> {
        self.held = None;
        let plane = w.plane(w.channel_of(category::STAIRS)?);
        if !agent.is_finite() || plane.len() != w.rows * w.cols {
            return None;
        }
        let heights = w
            .channel_of(CH_TAG_STAIR_HEIGHT)
            .map(|ch| w.plane(ch))
            .filter(|h| h.len() == plane.len());
        // Each cell with its height above this floor, where the map has one.
        let seen: Vec<(Point2, Option<f32>)> = plane
            .iter()
            .enumerate()
            .filter(|&(_, &v)| v >= min_points)
            .map(|(i, _)| {
                let h = heights.and_then(|h| stair_height_m(h[i]));
                (w.world(i / w.cols, i % w.cols), h)
            })
            .filter(|(p, _)| !found.iter().any(|f| near_flight(f, *p)))
            .collect();
        let free: Vec<Point2> = seen
            .iter()
            .map(|c| c.0)
            .filter(|p| !self.is_spent(floor, *p))
            .collect();
        let lead = self.nearest_cluster(&free, agent).map(|lead| {
            if self.feet {
                self.foot_of(&seen, lead, floor).unwrap_or(lead)
            } else {
                lead
            }
        });
        // An upper part spent before may show its slope only now, from more of its cells: its
        // foot is another place (val 00054: 27 cells 1.25-1.55 m up gave no slope and were spent
        // at step 80; by step 139, 74 cells up to 2.3 m pointed 3.8 m along the corridor to the
        // foot, and nothing walked there).
        let lead = lead.or_else(|| self.foot_of_spent(&seen, floor, agent))?;
        self.held = Some((floor, lead, agent));
        Some(lead)
    }

    /// The stair cell nearest the agent with at least [`MIN_CELLS`] of `cells` around it.
    fn nearest_cluster(&self, cells: &[Point2], agent: Point2) -> Option<Point2> {
        if cells.len() < MIN_CELLS {
            return None;
        }
        let mut order: Vec<(f32, Point2)> = cells.iter().map(|p| (p.dist(agent), *p)).collect();
        order.sort_by(|a, b| a.0.total_cmp(&b.0));
        order
            .iter()
            .take(TRIED)
            .map(|o| o.1)
            .find(|p| cells.iter().filter(|q| q.dist(*p) < CLUSTER_M).count() >= MIN_CELLS)
    }

    /// The guessed foot, nearest the agent and not spent, of the cells around a lead spent on
    /// this floor.
    fn foot_of_spent(
        &self,
        seen: &[(Point2, Option<f32>)],
        floor: i32,
        agent: Point2,
    ) -> Option<Point2> {
        if !self.feet {
            return None;
        }
        self.spent
            .iter()
            .filter(|&&(f, _)| f == floor)
            .filter_map(|&(_, s)| self.foot_of(seen, s, floor))
            .min_by(|a, b| a.dist(agent).total_cmp(&b.dist(agent)))
    }

    fn is_spent(&self, floor: i32, p: Point2) -> bool {
        self.spent
            .iter()
            .any(|&(fl, s)| fl == floor && s.dist(p) < SPENT_RADIUS_M)
    }

    /// The guessed foot of the flight `lead` is the upper part of, unless already spent.
    fn foot_of(&self, seen: &[(Point2, Option<f32>)], lead: Point2, floor: i32) -> Option<Point2> {
        let part: Vec<(Point2, f32)> = seen
            .iter()
            .filter(|(q, _)| q.dist(lead) < FOOT_CLUSTER_M)
            .map(|&(q, h)| h.map(|h| (q, h)))
            .collect::<Option<_>>()?;
        if part.len() < MIN_CELLS {
            return None;
        }
        let foot = super::stair_foot::foot_estimate(&part)?;
        (!self.is_spent(floor, foot)).then_some(foot)
    }
}

/// True when `p` lies within [`FLIGHT_MARGIN_M`] of the flight's axis segment.
fn near_flight(f: &Flight, p: Point2) -> bool {
    let a = &f.axis;
    let t = a.proj(&p).clamp(a.tmin, a.tmax);
    a.at(t).dist(p) < FLIGHT_MARGIN_M
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::inter_floor::Direction;
    use crate::process::flights::Axis;

    const N: usize = 100;
    const RES: f32 = 0.05;

    /// A 5 m square map with one stair channel (channel 4) holding the given cells.
    fn map(stairs: &[(usize, usize)]) -> (Vec<u8>, Vec<u8>) {
        let ids = vec![0, 0, 0, 0, category::STAIRS];
        let mut cells = vec![0u8; ids.len() * N * N];
        for &(r, c) in stairs {
            cells[4 * N * N + r * N + c] = 5;
        }
        (cells, ids)
    }

    fn window<'a>(cells: &'a [u8], ids: &'a [u8]) -> MapWindow<'a> {
        MapWindow {
            cells,
            rows: N,
            cols: N,
            channel_ids: ids,
            channels: ids.len(),
            origin_x: 0.0,
            origin_y: 0.0,
            resolution_m: RES,
        }
    }

    /// A 2 x 10 cell patch with its top-left corner at (r, c).
    fn patch(r: usize, c: usize) -> Vec<(usize, usize)> {
        (r..r + 2)
            .flat_map(|rr| (c..c + 10).map(move |cc| (rr, cc)))
            .collect()
    }

    const AGENT: Point2 = Point2::new(0.5, 0.5);

    #[test]
    fn the_nearest_patch_of_stair_cells_is_the_lead_and_a_few_stray_cells_are_not() {
        let mut cells = patch(80, 80);
        cells.extend([(20, 20), (20, 22), (22, 20)]);
        let (c, ids) = map(&cells);
        let w = window(&c, &ids);
        let mut leads = StairLeads::default();
        let lead = leads.pick(&w, &[], 1, 0, AGENT).expect("a lead");
        assert!(
            (lead.x - 80.5 * RES).abs() < 0.01 && (lead.y - 80.5 * RES).abs() < 0.01,
            "the patch's corner nearest the agent, not the stray cells: {lead:?}"
        );
        let (c, ids) = map(&[(20, 20), (20, 22), (22, 20)]);
        assert_eq!(
            StairLeads::default().pick(&window(&c, &ids), &[], 1, 0, AGENT),
            None
        );
    }

    #[test]
    fn stair_cells_of_a_flight_told_apart_are_no_lead() {
        let (c, ids) = map(&patch(80, 80));
        let w = window(&c, &ids);
        let flight = Flight {
            axis: Axis {
                centroid: Point2::new(4.25, 4.05),
                ux: 1.0,
                uy: 0.0,
                tmin: -0.25,
                tmax: 0.25,
            },
            entry_sign: 1.0,
            direction: Direction::Down,
        };
        let mut leads = StairLeads::default();
        assert_eq!(leads.pick(&w, &[flight], 1, 0, AGENT), None);
    }

    #[test]
    fn a_lead_reached_is_spent_on_its_floor_only() {
        let (c, ids) = map(&patch(80, 80));
        let w = window(&c, &ids);
        let mut leads = StairLeads::default();
        let lead = leads.pick(&w, &[], 1, 0, AGENT).unwrap();
        // On the way: not reached, moving, kept.
        let halfway = Point2::new(2.0, 2.0);
        assert!(!leads.reached(0, halfway));
        assert_eq!(leads.review(0, halfway), None);
        assert_eq!(leads.pick(&w, &[], 1, 0, halfway), Some(lead));
        // Near it: reached, spent, not taken again on this floor (the whole patch is near it).
        let near = Point2::new(lead.x - 0.5, lead.y - 0.5);
        assert!(leads.reached(0, near));
        assert_eq!(leads.review(0, near), Some(lead));
        assert_eq!(leads.pick(&w, &[], 1, 0, near), None);
        // Another floor's map with stairs at the same place: a lead there.
        assert!(leads.pick(&w, &[], 1, 1, near).is_some());
    }

    /// The top 1 m of a flight rising along +x (0.6 m per m) whose foot is at x = 1.0 m: cells
    /// from x = 4.0 to 4.5 m, 1 m wide, with their heights.
    fn flight_top() -> (Vec<u8>, Vec<u8>) {
        let ids = vec![0, 0, 0, 0, category::STAIRS, CH_TAG_STAIR_HEIGHT];
        let mut cells = vec![0u8; ids.len() * N * N];
        for r in 60..80 {
            for c in 80..=90 {
                let x = (c as f32 + 0.5) * RES;
                cells[4 * N * N + r * N + c] = 5;
                cells[5 * N * N + r * N + c] = mfnp_shared::msg::stair_height_code((x - 1.0) * 0.6);
            }
        }
        (cells, ids)
    }

    #[test]
    fn the_top_of_a_flight_leads_to_its_guessed_foot_first_then_to_itself() {
        let (c, ids) = flight_top();
        let w = window(&c, &ids);
        let mut leads = StairLeads::new(true);
        let foot = leads.pick(&w, &[], 1, 0, AGENT).expect("a lead");
        assert!(
            (foot.x - 1.0).abs() < 0.15 && (foot.y - 3.5).abs() < 0.1,
            "{foot:?}"
        );
        // The foot reached and spent: the top's own cells are the lead.
        let at_foot = Point2::new(foot.x + 0.2, foot.y);
        assert_eq!(leads.review(0, at_foot), Some(foot));
        let top = leads.pick(&w, &[], 1, 0, at_foot).expect("the top");
        assert!(top.x >= 4.0, "{top:?}");
        // Switched off: the cells at once.
        let cell = StairLeads::new(false)
            .pick(&w, &[], 1, 0, AGENT)
            .expect("a lead");
        assert!(cell.x >= 4.0, "{cell:?}");
    }

    /// The cells of [`flight_top`] in columns `cols` only.
    fn flight_top_columns(cols: std::ops::RangeInclusive<usize>) -> (Vec<u8>, Vec<u8>) {
        let (mut cells, ids) = flight_top();
        for r in 0..N {
            for c in (0..N).filter(|c| !cols.contains(c)) {
                cells[4 * N * N + r * N + c] = 0;
                cells[5 * N * N + r * N + c] = 0;
            }
        }
        (cells, ids)
    }

    #[test]
    fn an_upper_part_spent_before_its_slope_showed_leads_to_its_foot_once_it_does() {
        // First one column of the top (a line: no slope across it), walked to and spent.
        let (c, ids) = flight_top_columns(90..=90);
        let mut leads = StairLeads::new(true);
        let line = leads
            .pick(&window(&c, &ids), &[], 1, 0, AGENT)
            .expect("a lead");
        assert!(line.x >= 4.5, "the line itself: {line:?}");
        assert_eq!(leads.review(0, line), Some(line));
        // Then the whole top, every cell within the spent radius of the line: its foot.
        let (c, ids) = flight_top();
        let w = window(&c, &ids);
        let foot = leads.pick(&w, &[], 1, 0, line).expect("the foot");
        assert!(
            (foot.x - 1.0).abs() < 0.15 && (foot.y - 3.5).abs() < 0.1,
            "{foot:?}"
        );
        // The foot reached and spent: nothing is left to walk to.
        assert_eq!(leads.review(0, foot), Some(foot));
        assert_eq!(leads.pick(&w, &[], 1, 0, foot), None);
        // Without feet the spent top is no lead at all.
        let mut cells_only = StairLeads::new(false);
        let line = cells_only.pick(
            &window(&flight_top_columns(90..=90).0, &ids),
            &[],
            1,
            0,
            AGENT,
        );
        assert_eq!(cells_only.review(0, line.expect("a lead")), line);
        assert_eq!(cells_only.pick(&w, &[], 1, 0, line.unwrap()), None);
    }

    #[test]
    fn a_lead_the_agent_cannot_get_nearer_is_spent() {
        let (c, ids) = map(&patch(80, 80));
        let w = window(&c, &ids);
        let mut leads = StairLeads::default();
        leads.pick(&w, &[], 1, 0, AGENT).unwrap();
        let stuck = Point2::new(AGENT.x + 0.05, AGENT.y);
        assert!(leads.review(0, stuck).is_some());
        assert_eq!(leads.pick(&w, &[], 1, 0, stuck), None);
    }
}
