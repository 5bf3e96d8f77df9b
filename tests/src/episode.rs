//! ObjectNav episodes: seeded sampling, the fixed versioned sets, and the per-episode goal
//! environment (view points and geodesic field) rebuilt deterministically from the seed.

use crate::agent::AgentState;
use crate::fmm::DistanceField;
use crate::rng::Rng;
use crate::viewpoints::view_points;
use crate::world::World;
use mfnp_shared::category as cat;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::ops::Range;

/// Bumped whenever generation changes what a seed produces.
pub const EPISODE_VERSION: u32 = 1;
/// Building seeds: tuning uses [0, 100_000); val and val-mini are disjoint ranges above it.
pub const VAL_SEEDS: Range<u64> = 100_000..100_040;
pub const VAL_PER_BUILDING: usize = 8;
pub const VAL_MINI_SEEDS: Range<u64> = 200_000..200_010;
pub const VAL_MINI_PER_BUILDING: usize = 3;
pub const TUNING_SEEDS: Range<u64> = 0..100_000;
/// Share of episodes whose target exists only on floors other than the start floor.
pub const OTHER_FLOOR_TARGET: f32 = 0.5;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Split {
    /// The target category exists on the start floor (maybe elsewhere too).
    SameFloor,
    /// The target category exists only on other floors.
    OtherFloor,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Episode {
    pub episode_id: String,
    pub building_seed: u64,
    pub start: AgentState,
    pub object_category: String,
    pub category_id: u8,
    /// Instance ids of every object of the category (all are goals).
    pub goal_instances: Vec<u16>,
    pub goal_floors: Vec<usize>,
    pub start_floor: usize,
    /// Floor of the view point nearest (geodesically) to the start.
    pub nearest_goal_floor: usize,
    pub split: Split,
    /// Geodesic distance from the start to the nearest view point (DTG_0), metres.
    pub geodesic_distance: f32,
    pub euclidean_distance: f32,
    pub num_view_points: usize,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EpisodeSet {
    pub name: String,
    pub version: u32,
    pub episodes: Vec<Episode>,
}

/// Goals of one category in one world: view point nodes and the multi-source geodesic field.
pub struct GoalEnv {
    pub category: u8,
    pub instances: Vec<u16>,
    pub view_points: Vec<usize>,
    pub field: DistanceField,
}

impl GoalEnv {
    pub fn new(world: &World, category: u8) -> GoalEnv {
        let mut vps = Vec::new();
        let mut instances = Vec::new();
        for o in world
            .building
            .objects
            .iter()
            .filter(|o| o.category == category)
        {
            instances.push(o.instance);
            vps.extend(view_points(world, o));
        }
        vps.sort_unstable();
        vps.dedup();
        let field = DistanceField::compute(&world.nav, &vps);
        GoalEnv {
            category,
            instances,
            view_points: vps,
            field,
        }
    }

    pub fn dtg(&self, world: &World, s: &AgentState) -> f32 {
        self.field.at(&world.nav, s.floor, s.x, s.y)
    }

    /// Floors that hold a reachable view point.
    pub fn floors(&self, world: &World) -> Vec<usize> {
        let mut f: Vec<usize> = self
            .view_points
            .iter()
            .map(|&n| world.nav.coords(n).0)
            .collect();
        f.sort_unstable();
        f.dedup();
        f
    }
}

/// Running split counts so the whole set meets the other-floor share.
#[derive(Default)]
struct Quota {
    total: usize,
    other: usize,
}

impl Quota {
    fn want_other(&self) -> bool {
        (self.other as f32) < OTHER_FLOOR_TARGET * (self.total + 1) as f32
    }
}

fn sample_building(
    world: &World,
    n: usize,
    set: &str,
    first_id: usize,
    quota: &mut Quota,
) -> Vec<Episode> {
    let b = &world.building;
    let nav = &world.nav;
    let mut rng = Rng::new(b.seed).fork(0xE915_0DE5);
    let mut envs: BTreeMap<u8, GoalEnv> = BTreeMap::new();
    for c in 0..cat::NUM_TARGETS as u8 {
        let id = cat::OBJECT_BASE + c;
        if b.objects.iter().any(|o| o.category == id) {
            let env = GoalEnv::new(world, id);
            if !env.view_points.is_empty() {
                envs.insert(id, env);
            }
        }
    }
    let nfl = b.floors.len();
    let mut out = Vec::new();
    let per = nav.per_layer();
    for _ in 0..n {
        let other = quota.want_other();
        // (category, start floor) pairs of the wanted split, falling back to the other split.
        let pairs = |other: bool| -> Vec<(u8, usize)> {
            let mut v = Vec::new();
            for (&c, env) in &envs {
                let fl = env.floors(world);
                for s in 0..nfl {
                    if fl.contains(&s) != other {
                        v.push((c, s));
                    }
                }
            }
            v
        };
        let mut cands = pairs(other);
        if cands.is_empty() {
            cands = pairs(!other);
        }
        let mut made = None;
        for _ in 0..20 {
            if cands.is_empty() {
                break;
            }
            let (c, sf) = cands[rng.index(cands.len())];
            let env = &envs[&c];
            for _ in 0..400 {
                let node = sf * per + rng.index(per);
                if !nav.nav[node] || nav.stair[node] != 0 {
                    continue;
                }
                let t = env.field.t[node];
                if !(1.0..=30.0).contains(&t) {
                    continue;
                }
                let p = nav.center(node);
                let mut eu = f32::INFINITY;
                for &vp in &env.view_points {
                    let q = nav.center(vp);
                    let d = ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2))
                        .sqrt();
                    if d < eu {
                        eu = d;
                    }
                }
                if t < 1.05 * eu {
                    continue;
                }
                // Floor of the nearest view point: walk down the field.
                let mut cur = node;
                for _ in 0..10_000 {
                    if env.field.t[cur] <= 0.0 {
                        break;
                    }
                    let next = nav.nbr8[cur]
                        .iter()
                        .filter(|&&m| m != u32::MAX)
                        .min_by(|a, b| {
                            env.field.t[**a as usize].total_cmp(&env.field.t[**b as usize])
                        });
                    match next {
                        Some(&m) if env.field.t[m as usize] < env.field.t[cur] => cur = m as usize,
                        _ => break,
                    }
                }
                let near_floor = if env.field.t[cur] <= 0.0 {
                    nav.coords(cur).0
                } else {
                    sf
                };
                let yaw = rng.range_f32(-std::f32::consts::PI, std::f32::consts::PI);
                let goal_floors = b.floors_of(c);
                let split = if goal_floors.contains(&sf) {
                    Split::SameFloor
                } else {
                    Split::OtherFloor
                };
                made = Some(Episode {
                    episode_id: format!("{set}/{:05}", first_id + out.len()),
                    building_seed: b.seed,
                    start: AgentState {
                        x: p[0],
                        y: p[1],
                        z: p[2],
                        floor: sf,
                        yaw,
                        pitch: 0.0,
                    },
                    object_category: cat::name(c).to_string(),
                    category_id: c,
                    goal_instances: env.instances.clone(),
                    goal_floors,
                    start_floor: sf,
                    nearest_goal_floor: near_floor,
                    split,
                    geodesic_distance: t,
                    euclidean_distance: eu,
                    num_view_points: env.view_points.len(),
                });
                break;
            }
            if made.is_some() {
                break;
            }
        }
        if let Some(e) = made {
            quota.total += 1;
            if e.split == Split::OtherFloor {
                quota.other += 1;
            }
            out.push(e);
        }
    }
    out
}

/// Episodes from building seeds `seeds`, `per_building` each.
pub fn generate(name: &str, seeds: Range<u64>, per_building: usize) -> EpisodeSet {
    let mut quota = Quota::default();
    let mut episodes = Vec::new();
    for seed in seeds {
        let world = World::generate(seed);
        let first = episodes.len();
        episodes.extend(sample_building(
            &world,
            per_building,
            name,
            first,
            &mut quota,
        ));
    }
    EpisodeSet {
        name: name.to_string(),
        version: EPISODE_VERSION,
        episodes,
    }
}

/// The named sets: `val-mini`, `val`, `tune` (first 40 tuning buildings) or `START..END`.
/// `name` may pick episodes out of a set by number: `val:192,196` is val's episodes 00192 and
/// 00196, in that order, each once (re-running the episodes a table lost). An unknown number is
/// `None`.
pub fn named_set(name: &str) -> Option<EpisodeSet> {
    if let Some((base, picks)) = name.split_once(':') {
        return pick_episodes(named_set(base)?, picks);
    }
    match name {
        "val-mini" => Some(generate(
            "val-mini-v1",
            VAL_MINI_SEEDS,
            VAL_MINI_PER_BUILDING,
        )),
        "val" => Some(generate("val-v1", VAL_SEEDS, VAL_PER_BUILDING)),
        "tune" => Some(generate("tune-v1", 0..40, VAL_PER_BUILDING)),
        _ => {
            let (a, b) = name.split_once("..")?;
            let (a, b): (u64, u64) = (a.trim().parse().ok()?, b.trim().parse().ok()?);
            (a < b && b - a <= 100_000).then(|| generate(&format!("seeds-{a}-{b}-v1"), a..b, 5))
        }
    }
}

fn pick_episodes(mut set: EpisodeSet, picks: &str) -> Option<EpisodeSet> {
    let mut chosen = Vec::new();
    for p in picks.split(',') {
        let n: usize = p.trim().parse().ok()?;
        let suffix = format!("/{n:05}");
        if chosen
            .iter()
            .any(|e: &Episode| e.episode_id.ends_with(&suffix))
        {
            // Twice in the list would count twice in the summary.
            continue;
        }
        chosen.push(
            set.episodes
                .iter()
                .find(|e| e.episode_id.ends_with(&suffix))?
                .clone(),
        );
    }
    set.episodes = chosen;
    Some(set)
}

impl EpisodeSet {
    pub fn other_floor_share(&self) -> f32 {
        let n = self
            .episodes
            .iter()
            .filter(|e| e.split == Split::OtherFloor)
            .count();
        n as f32 / self.episodes.len().max(1) as f32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn episodes_are_picked_by_number() {
        let all = named_set("val-mini").unwrap();
        let s = named_set("val-mini:7, 2,7").unwrap();
        assert_eq!(s.episodes.len(), 2);
        assert_eq!(s.episodes[0].episode_id, all.episodes[7].episode_id);
        assert_eq!(s.episodes[1].episode_id, all.episodes[2].episode_id);
        assert!(named_set("val-mini:9999").is_none());
        assert!(named_set("val-mini:x").is_none());
        assert!(named_set("nope:1").is_none());
    }

    #[test]
    fn val_mini_meets_the_spec() {
        let s = named_set("val-mini").unwrap();
        assert!(
            (25..=35).contains(&s.episodes.len()),
            "{}",
            s.episodes.len()
        );
        assert!(s.other_floor_share() >= 0.4, "{}", s.other_floor_share());
        for e in &s.episodes {
            assert!((1.0..=30.0).contains(&e.geodesic_distance));
            assert!(cat::is_target(e.category_id));
            let other = !e.goal_floors.contains(&e.start_floor);
            assert_eq!(other, e.split == Split::OtherFloor);
        }
        let again = named_set("val-mini").unwrap();
        assert_eq!(
            serde_json::to_string(&s).unwrap(),
            serde_json::to_string(&again).unwrap()
        );
    }
}
