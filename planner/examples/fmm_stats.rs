use mfnp_planner::fmm::{FastMarcher, SolveOptions};
use std::time::Instant;
fn main() {
    let p = std::env::args().nth(1).unwrap();
    let g = mfnp_planner::fmm_cli::load_dump(std::path::Path::new(&p)).unwrap();
    let mut fm = FastMarcher::new();
    let s = fm.solve_coded(&g.codes, g.rows, g.cols, &Default::default()).unwrap();
    println!("{s:?}");
    let goal = g.codes.iter().position(|&c| c == 2).unwrap();
    let o = SolveOptions { stop_at: Some((goal / g.cols, goal % g.cols)), ..Default::default() };
    let t = Instant::now();
    for _ in 0..20 {
        fm.solve_coded(&g.codes, g.rows, g.cols, &o).unwrap();
    }
    println!("prepare-only {:.3} ms", t.elapsed().as_secs_f64() * 1e3 / 20.0);
    // raw stencil throughput on a fully frozen field
    fm.solve_coded(&g.codes, g.rows, g.cols, &Default::default()).unwrap();
    let f = fm.field();
    let t = Instant::now();
    let mut acc = 0.0f32;
    for _ in 0..20 {
        for i in 0..f.len() {
            acc += f[(i * 7919) % f.len()].min(1e9);
        }
    }
    println!("scattered reads {:.3} ms ({acc})", t.elapsed().as_secs_f64() * 1e3 / 20.0);
}
