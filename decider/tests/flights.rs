//! The stair region read off the stair and stair height channels: which end of a flight is its
//! entrance, and whether it goes up or down, seen from either floor.

use mfnp_decider::inter_floor::Direction;
use mfnp_decider::process::map_features::{stair_region, MapWindow};
use mfnp_decider::process::way::Way;
use mfnp_decider::Point2;
use mfnp_shared::category::STAIRS;
use mfnp_shared::msg::{stair_height_code, CH_TAG_STAIR_HEIGHT};

const N: usize = 80;
const RES: f32 = 0.05;

/// Channels: obstacle, explored, current, past, stairs, stair height.
struct Map {
    cells: Vec<u8>,
    ids: [u8; 6],
}

impl Map {
    fn new() -> Self {
        Map {
            cells: vec![0; 6 * N * N],
            ids: [0xF0, 0xF1, 0xF2, 0xF3, STAIRS, CH_TAG_STAIR_HEIGHT],
        }
    }

    /// Stair cells over rows r0..r1 and cols c0..c1 with height `h(col)` metres.
    fn flight(&mut self, rows: (usize, usize), cols: (usize, usize), h: impl Fn(usize) -> f32) {
        for r in rows.0..rows.1 {
            for c in cols.0..cols.1 {
                self.cells[4 * N * N + r * N + c] = 5;
                self.cells[5 * N * N + r * N + c] = stair_height_code(h(c));
            }
        }
    }

    /// A flight falling west from its head at column 60 over rows 20..44 as it is mapped from
    /// near the head: level cells at the head, then one stripe of two cells per 0.28 m tread
    /// (the nosing of each tread hides the back of the tread below), each at one height.
    fn stripes_down_from_head(&mut self) {
        let falls = falling_from(60);
        for tread in 0..9 {
            let c = 60 - 6 * tread - 2;
            self.flight((20, 44), (c, c + 2), |_| falls(c + 2));
        }
        self.flight((20, 44), (60, 64), |_| 0.0);
    }

    /// Explored free floor everywhere (what the fallback without heights looks at).
    fn explored(&mut self) {
        self.cells[N * N..2 * N * N].fill(255);
    }

    fn window(&self, channels: usize) -> MapWindow<'_> {
        MapWindow {
            cells: &self.cells,
            rows: N,
            cols: N,
            channel_ids: &self.ids,
            channels,
            origin_x: 0.0,
            origin_y: 0.0,
            resolution_m: RES,
        }
    }
}

fn x_of(c: usize) -> f32 {
    c as f32 * RES
}

/// Rise of a flight of 0.6 m per metre from `foot` (column), 0 at the foot.
fn rising_from(foot: usize) -> impl Fn(usize) -> f32 {
    move |c| 0.6 * (c as f32 - foot as f32) * RES
}

/// A flight falling 0.6 m per metre westwards from its head at column `head` (0 there).
fn falling_from(head: usize) -> impl Fn(usize) -> f32 {
    move |c| -0.6 * (head as f32 - c as f32) * RES
}

#[test]
fn flight_seen_from_below_half_way_is_entered_at_its_foot() {
    // Only the lower 1.4 m of a 1.4 m wide flight rising east is seen: the stair cells form a
    // square, so the shape alone cannot tell the flight's axis.
    let mut m = Map::new();
    m.explored();
    m.flight((20, 48), (30, 58), rising_from(30));
    let agent = Point2::new(x_of(70), x_of(34));
    let r = stair_region(&m.window(6), 2, agent, 0, Way::Any).expect("a flight");
    assert_eq!(r.direction, Direction::Up);
    assert!(r.entrance.x < x_of(30), "entrance {:?}", r.entrance);
    assert!(
        (r.entrance.y - x_of(34)).abs() < 0.2,
        "entrance {:?}",
        r.entrance
    );
    assert!(r.far_end.x > x_of(58), "far end {:?}", r.far_end);
}

#[test]
fn flight_seen_from_above_is_entered_at_its_head_and_goes_down() {
    // Seen from the upper floor: the flight falls towards the west, its head (east) level with
    // this floor. The agent stands beyond the foot end, where the old guess went.
    let mut m = Map::new();
    m.explored();
    m.flight((20, 44), (10, 60), falling_from(60));
    let agent = Point2::new(x_of(5), x_of(32));
    let r = stair_region(&m.window(6), 2, agent, 0, Way::Any).expect("a flight");
    assert_eq!(r.direction, Direction::Down);
    assert!(r.entrance.x > x_of(60), "entrance {:?}", r.entrance);
    assert!(r.far_end.x < x_of(10), "far end {:?}", r.far_end);
}

#[test]
fn a_flight_seen_in_stripes_from_its_head_is_one_flight_going_down() {
    // val 00088: a flight beside the start, seen from near its head.
    let mut m = Map::new();
    m.explored();
    m.stripes_down_from_head();
    // The flight up beside it is told apart, so no guess stands in for the one down.
    m.flight((50, 70), (10, 40), rising_from(10));
    let agent = Point2::new(x_of(70), x_of(32));
    let r = stair_region(&m.window(6), 2, agent, 0, Way::Only(Direction::Down)).expect("a flight");
    assert_eq!(r.direction, Direction::Down);
    assert!(r.entrance.x > x_of(60), "entrance {:?}", r.entrance);
}

#[test]
fn a_flight_seen_in_stripes_two_treads_apart_is_one_flight_going_down() {
    // val 00012 (step 228, mapped from the landing beside the head): from farther off each
    // nosing hides the tread behind it and the one behind that, so the stripes lie up to 11
    // cells (two treads) apart; the robot walked to the stripes, spent them as leads and stayed
    // a floor above the sofa for the rest of the episode.
    let mut m = Map::new();
    m.explored();
    let falls = falling_from(70);
    let stripes = [
        (65, 66),
        (59, 61),
        (48, 50),
        (42, 44),
        (31, 32),
        (20, 21),
        (9, 10),
    ];
    for (c0, c1) in stripes {
        m.flight((20, 44), (c0, c1), &falls);
    }
    m.flight((20, 44), (70, 77), |_| 0.0);
    // The flight it came down by, beside it behind a wall, is told apart (it goes up from here),
    // so no guess from all stair cells stands in for the flight down.
    m.flight((47, 71), (10, 70), |c| 0.6 * (70.0 - c as f32) * RES);
    let agent = Point2::new(x_of(78), x_of(32));
    let r = stair_region(&m.window(6), 2, agent, 0, Way::Only(Direction::Down)).expect("a flight");
    assert_eq!(r.direction, Direction::Down);
    assert!(r.entrance.x > x_of(58), "entrance {:?}", r.entrance);
    assert!(r.far_end.x < x_of(20), "far end {:?}", r.far_end);
}

#[test]
fn the_foot_of_a_flight_up_beside_the_head_of_a_flight_down_in_stripes_stays_apart() {
    // val 00040: both flights start at the east end of a stairwell, one wall (3 rows) apart; the
    // flight down is seen in stripes. Its entrance must lie on its own axis, not between the
    // two flights.
    let mut m = Map::new();
    m.explored();
    m.stripes_down_from_head();
    m.flight((47, 71), (10, 64), |c| 0.6 * (64.0 - c as f32) * RES);
    let agent = Point2::new(x_of(70), x_of(32));
    let r = stair_region(&m.window(6), 2, agent, 0, Way::Only(Direction::Down)).expect("a flight");
    assert_eq!(r.direction, Direction::Down);
    for (end, p) in [("entrance", r.entrance), ("far end", r.far_end)] {
        assert!(
            (p.y - x_of(32)).abs() < 0.25,
            "{end} {p:?} off the flight's axis (y {})",
            x_of(32)
        );
    }
}

#[test]
fn stairwell_flights_side_by_side_come_apart_and_the_unvisited_way_is_taken() {
    // On a middle floor: the flight up (rows 10..30) rises east from column 10; next to it the
    // flight down (rows 30..50) falls west from its head at column 60.
    let mut m = Map::new();
    m.flight((10, 30), (10, 60), rising_from(10));
    m.flight((30, 50), (10, 60), falling_from(60));
    let agent = Point2::new(x_of(40), x_of(70));
    let down = stair_region(&m.window(6), 2, agent, 1, Way::Rather(Direction::Down)).expect("down");
    assert_eq!(down.direction, Direction::Down);
    assert!(down.entrance.x > x_of(60), "{:?}", down.entrance);
    assert!(down.entrance.y > x_of(30), "{:?}", down.entrance);
    let up = stair_region(&m.window(6), 2, agent, 1, Way::Rather(Direction::Up)).expect("up");
    assert_eq!(up.direction, Direction::Up);
    assert!(up.entrance.x < x_of(10), "{:?}", up.entrance);
    assert!(up.entrance.y < x_of(30), "{:?}", up.entrance);
}

#[test]
fn only_one_way_refuses_a_flight_the_other_way() {
    let mut m = Map::new();
    m.flight((10, 30), (10, 60), rising_from(10));
    let agent = Point2::new(x_of(40), x_of(40));
    let w = m.window(6);
    assert!(stair_region(&w, 2, agent, 1, Way::Only(Direction::Down)).is_none());
    let rather = stair_region(&w, 2, agent, 1, Way::Rather(Direction::Down)).expect("any");
    assert_eq!(rather.direction, Direction::Up);
    let only = stair_region(&w, 2, agent, 1, Way::Only(Direction::Up)).expect("up");
    assert_eq!(only.direction, Direction::Up);
}

#[test]
fn without_heights_the_old_guess_stands() {
    // A mapper without the stair height channel: the region still comes out (up, from the
    // start floor), its entrance at an end of the flight's axis.
    let mut m = Map::new();
    m.explored();
    m.flight((20, 40), (10, 60), rising_from(10));
    let agent = Point2::new(x_of(5), x_of(30));
    let r = stair_region(&m.window(5), 2, agent, 0, Way::Any).expect("a flight");
    assert_eq!(r.direction, Direction::Up);
    assert!(
        r.entrance.x < x_of(10) || r.entrance.x > x_of(60),
        "{:?}",
        r.entrance
    );
}

#[test]
fn measured_direction_overrides_the_floor_guess_and_a_few_cells_that_do_not_rise_tell_nothing() {
    // On a floor other than the start the old guess is "down". A flight rising from here is up;
    // stair-labelled cells that never rise (a landing, a mislabelled floor, the edge of a
    // flight overhead seen from afar) are no flight. Nothing is guessed from a few of them while
    // the heights are there; from many, or without the height channel, the guess stands.
    let agent = Point2::new(x_of(5), x_of(30));
    let mut rising = Map::new();
    rising.flight((20, 40), (10, 60), rising_from(10));
    let r = stair_region(&rising.window(6), 2, agent, 1, Way::Any).expect("a flight");
    assert_eq!(r.direction, Direction::Up);
    let mut edge = Map::new();
    edge.flight((10, 33), (60, 61), |_| 2.5);
    assert!(stair_region(&edge.window(6), 2, agent, 0, Way::Any).is_none());
    assert!(stair_region(&edge.window(5), 2, agent, 0, Way::Any).is_some());
    // 1000 level cells: enough to guess from.
    let mut level = Map::new();
    level.flight((20, 40), (10, 60), |_| 0.05);
    let r = stair_region(&level.window(6), 2, agent, 1, Way::Any).expect("the fallback region");
    assert_eq!(r.direction, Direction::Down);
}

#[test]
fn a_flight_seen_in_two_pieces_is_entered_at_the_level_one() {
    // The foot close by (too short a rise to be a flight on its own) and the head seen far off
    // at 2.4-2.6 m (not level with the floor anywhere): no flight is told apart, and the guess
    // from all the cells takes the end nearer the floor's level, not the end with more floor
    // beyond it (val 00016: the robot was sent to the head, with the corridor beyond it).
    let mut m = Map::new();
    m.flight((20, 40), (10, 16), rising_from(10));
    m.flight((20, 40), (57, 60), |c| 2.4 + 0.1 * (c - 57) as f32);
    for r in 0..N {
        for c in 60..N {
            m.cells[N * N + r * N + c] = 255;
        }
    }
    let agent = Point2::new(x_of(70), x_of(30));
    let r = stair_region(&m.window(6), 2, agent, 0, Way::Any).expect("the fallback region");
    assert_eq!(r.direction, Direction::Up);
    assert!(r.entrance.x < x_of(10), "{:?}", r.entrance);
    // Without the heights the old guess goes to the end with floor beyond it.
    let r = stair_region(&m.window(5), 2, agent, 0, Way::Any).expect("the old guess");
    assert!(r.entrance.x > x_of(60), "{:?}", r.entrance);
}
