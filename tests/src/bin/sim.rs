//! `mfnp-sim`: episodes, in-process evaluation and debug images of the simulator.

use mfnp_shared::camera::Intrinsics;
use mfnp_sim::{episode, maps, png, policy, render, Action, Episode, GoalEnv, StepCtx, World};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

const USAGE: &str = "usage:
  mfnp-sim episodes --set val-mini|val|tune|START..END[:N,N...] --out FILE.json
  mfnp-sim eval --set NAME --policy oracle|random --out DIR
  mfnp-sim render-map --seed S [--set NAME --episode ID [--policy oracle|random | --trajectory FILE.jsonl]] --out DIR
  mfnp-sim go1-emulator [--bind HOST:PORT] [--seconds N] [--set NAME]
  mfnp-sim render-view --seed S --x X --y Y --floor F --yaw DEG --pitch DEG [--width W --height H] --out DIR";

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if let Err(e) = run(&args) {
        eprintln!("error: {e}\n{USAGE}");
        std::process::exit(2);
    }
}

type Res<T> = Result<T, String>;

fn opts(args: &[String]) -> Res<HashMap<String, String>> {
    let mut m = HashMap::new();
    let mut it = args.iter();
    while let Some(k) = it.next() {
        let k = k
            .strip_prefix("--")
            .ok_or_else(|| format!("unexpected argument {k}"))?;
        let v = it.next().ok_or_else(|| format!("--{k} needs a value"))?;
        m.insert(k.to_string(), v.clone());
    }
    Ok(m)
}

fn get<T: std::str::FromStr>(o: &HashMap<String, String>, k: &str) -> Res<T> {
    o.get(k)
        .ok_or_else(|| format!("missing --{k}"))?
        .parse()
        .map_err(|_| format!("bad --{k}"))
}

fn set_of(o: &HashMap<String, String>) -> Res<episode::EpisodeSet> {
    let name = o.get("set").map_or("val-mini", |s| s.as_str());
    if name.ends_with(".json") {
        let text = std::fs::read_to_string(name).map_err(|e| e.to_string())?;
        return serde_json::from_str(&text).map_err(|e| e.to_string());
    }
    episode::named_set(name).ok_or_else(|| format!("unknown set {name}"))
}

type Policy = Box<dyn FnMut(&StepCtx) -> Action>;

fn policy_for(name: &str, ep: &Episode) -> Res<Policy> {
    match name {
        "oracle" => Ok(Box::new(policy::oracle)),
        "random" => Ok(Box::new(policy::random(policy::episode_seed(
            &ep.episode_id,
        )))),
        _ => Err(format!("unknown policy {name}")),
    }
}

fn out_dir(o: &HashMap<String, String>) -> Res<PathBuf> {
    let d = PathBuf::from(o.get("out").ok_or("missing --out")?);
    std::fs::create_dir_all(&d).map_err(|e| e.to_string())?;
    Ok(d)
}

fn run(args: &[String]) -> Res<()> {
    let (cmd, rest) = args.split_first().ok_or("no command")?;
    let o = opts(rest)?;
    match cmd.as_str() {
        "episodes" => {
            let t = Instant::now();
            let set = set_of(&o)?;
            let out = o.get("out").ok_or("missing --out")?;
            let json = serde_json::to_string_pretty(&set).map_err(|e| e.to_string())?;
            std::fs::write(out, json).map_err(|e| e.to_string())?;
            let seeds: std::collections::BTreeSet<u64> =
                set.episodes.iter().map(|e| e.building_seed).collect();
            println!(
                "{}: {} episodes over {} buildings, other-floor share {:.2}, {:.1} s",
                set.name,
                set.episodes.len(),
                seeds.len(),
                set.other_floor_share(),
                t.elapsed().as_secs_f32()
            );
        }
        "eval" => {
            let set = set_of(&o)?;
            let pname = o.get("policy").map_or("oracle", |s| s.as_str()).to_string();
            let dir = out_dir(&o)?;
            let t = Instant::now();
            let _check = policy_for(&pname, &set.episodes[0])?;
            let report = mfnp_sim::run_episodes(
                &set.episodes,
                |ep| policy_for(&pname, ep).expect("checked above"),
                false,
            );
            let mut lines = String::new();
            for r in &report.results {
                lines.push_str(&serde_json::to_string(r).map_err(|e| e.to_string())?);
                lines.push('\n');
            }
            std::fs::write(dir.join("episodes.jsonl"), lines).map_err(|e| e.to_string())?;
            let s = serde_json::to_string_pretty(&report.summary).map_err(|e| e.to_string())?;
            std::fs::write(dir.join("summary.json"), &s).map_err(|e| e.to_string())?;
            println!(
                "{s}\n{} episodes in {:.1} s",
                report.results.len(),
                t.elapsed().as_secs_f32()
            );
        }
        "render-map" => {
            let seed: u64 = get(&o, "seed")?;
            let dir = out_dir(&o)?;
            let world = World::generate(seed);
            let mut goals = None;
            let mut start = None;
            let mut traj = Vec::new();
            if let Some(id) = o.get("episode") {
                let set = set_of(&o)?;
                let ep = set
                    .episodes
                    .iter()
                    .find(|e| &e.episode_id == id || e.episode_id.ends_with(&format!("/{id}")))
                    .ok_or("episode not in set")?
                    .clone();
                if ep.building_seed != seed {
                    return Err(format!("episode is in building {}", ep.building_seed));
                }
                let g = GoalEnv::new(&world, ep.category_id);
                if let Some(path) = o.get("trajectory") {
                    traj = read_trajectory(path)?;
                } else if let Some(p) = o.get("policy") {
                    let mut pol = policy_for(p, &ep)?;
                    let r = mfnp_sim::run_episode(&world, &g, &ep, &mut pol, Some(&mut traj));
                    println!("{}", serde_json::to_string(&r).map_err(|e| e.to_string())?);
                }
                start = Some(ep.start);
                goals = Some(g);
            }
            for f in 0..world.building.floors.len() {
                let (w, h, img) = maps::floor_map(&world, f, goals.as_ref(), start.as_ref(), &traj);
                let p = dir.join(format!("floor{f}.png"));
                png::write(&p, w, h, 3, &img).map_err(|e| e.to_string())?;
                println!("{}", p.display());
            }
        }
        "render-view" => render_view(&o)?,
        "go1-emulator" => go1_emulator(&o)?,
        _ => return Err(format!("unknown command {cmd}")),
    }
    Ok(())
}

/// A trajectory as the lockstep simulator dumps it (`MFNP_DEBUG_TRAJECTORY_DIR`).
fn read_trajectory(path: &str) -> Res<Vec<mfnp_sim::AgentState>> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    text.lines()
        .enumerate()
        .map(|(i, l)| serde_json::from_str(l).map_err(|e| format!("{path}:{}: {e}", i + 1)))
        .collect()
}

/// The Go1 emulator on its own, at the start of the set's first episode, for `--seconds`.
fn go1_emulator(o: &HashMap<String, String>) -> Res<()> {
    use mfnp_sim::go1_emulator::{EmulatorConfig, Go1Emulator};
    let bind: std::net::SocketAddr = o
        .get("bind")
        .map_or("127.0.0.1:18082", |s| s.as_str())
        .parse()
        .map_err(|_| "bad --bind")?;
    let seconds: f64 = o
        .get("seconds")
        .map_or(Ok(60.0), |s| s.parse().map_err(|_| "bad --seconds"))?;
    let set = set_of(o)?;
    let ep = set.episodes.first().ok_or("empty set")?;
    let world = std::sync::Arc::new(mfnp_sim::World::generate(ep.building_seed));
    let emu = Go1Emulator::start(EmulatorConfig::new(bind), world, ep.start)
        .map_err(|e| e.to_string())?;
    println!(
        "Go1 emulator on {} for {seconds} s (building {}, episode {})",
        emu.local_addr(),
        ep.building_seed,
        ep.episode_id
    );
    std::thread::sleep(std::time::Duration::from_secs_f64(
        seconds.clamp(0.0, 86_400.0),
    ));
    println!("{:?}", emu.stats());
    Ok(())
}

fn render_view(o: &HashMap<String, String>) -> Res<()> {
    let seed: u64 = get(o, "seed")?;
    let (x, y): (f32, f32) = (get(o, "x")?, get(o, "y")?);
    let floor: usize = get(o, "floor")?;
    let yaw: f32 = o
        .get("yaw")
        .map_or(Ok(0.0), |v| v.parse().map_err(|_| "bad --yaw"))?;
    let pitch: f32 = o
        .get("pitch")
        .map_or(Ok(0.0), |v| v.parse().map_err(|_| "bad --pitch"))?;
    let w: u32 = o
        .get("width")
        .map_or(Ok(640), |v| v.parse().map_err(|_| "bad --width"))?;
    let h: u32 = o
        .get("height")
        .map_or(Ok(480), |v| v.parse().map_err(|_| "bad --height"))?;
    let dir = out_dir(o)?;
    let world = World::generate(seed);
    let z = world
        .nav
        .surface(floor, x, y)
        .ok_or("not a navigable position on that floor")?;
    let mut s = world
        .nav
        .place(x, y, z, yaw.to_radians())
        .ok_or("not navigable")?;
    s.pitch = pitch.to_radians();
    let intr = Intrinsics::new(w, h, mfnp_shared::camera::DEFAULT_HFOV_DEG);
    let mut r = render::Renderer::new(intr).map_err(|e| e.to_string())?;
    let mut fb = render::FrameBuf::new(&intr);
    r.render(&world.scene, &s.camera_pose(), &mut fb.as_mut())
        .map_err(|e| e.to_string())?;
    let (wu, hu) = (w as usize, h as usize);
    let depth: Vec<u8> = fb
        .depth
        .iter()
        .map(|d| ((d - 0.5) / 4.5 * 255.0) as u8)
        .collect();
    let sem: Vec<u8> = fb
        .category
        .iter()
        .flat_map(|&c| mfnp_sim::scene::category_rgb(c))
        .collect();
    let save = |name: &str, ch: usize, px: &[u8]| -> Res<()> {
        let p: PathBuf = dir.join(name);
        png::write(Path::new(&p), wu, hu, ch, px).map_err(|e| e.to_string())?;
        println!("{}", p.display());
        Ok(())
    };
    save("rgb.png", 3, &fb.rgb)?;
    save("depth.png", 1, &depth)?;
    save("semantic.png", 3, &sem)?;
    println!("agent {:?}", s);
    Ok(())
}
