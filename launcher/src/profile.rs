//! `mfnp profile DIR [--svg OUT.svg] [--only SPAN,...]`: merges the processes' latency histograms
//! (`DIR/*.json`, written when `profile.dir` is set), prints count / p50 / p99 / p99.9 / max per
//! span per process, and optionally draws the histograms as an SVG (log-scale latency on x,
//! counts on y, one panel per span).

use std::fmt::Write as _;
use std::path::Path;

use mfnp_shared::runtime::{ProfileFile, SpanRecord, PROFILE_SCHEME};

/// The frame-to-command goal of issue 9 (real-time mode), checked in the report.
const FRAME_TO_CMD_GOAL_NS: u64 = 20_000_000;

/// One process's spans, merged over its files (restarts leave `<process>-N.json`).
#[derive(Debug, Clone, PartialEq)]
pub struct ProcessProfile {
    pub process: String,
    pub files: usize,
    pub all_final: bool,
    pub spans: Vec<SpanRecord>,
}

const USAGE: &str = "usage: mfnp profile DIR [--svg OUT.svg] [--only SPAN[,SPAN...]]
  SPAN is a span name (e.g. frame_to_cmd) or process/span (e.g. planner/tick)";

pub fn profile_command(args: &[String]) -> Result<(), String> {
    let (mut dir, mut svg, mut only) = (None, None, Vec::new());
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--svg" => svg = Some(it.next().ok_or("--svg needs a path")?.clone()),
            "--only" => {
                only = it
                    .next()
                    .ok_or("--only needs span names")?
                    .split(',')
                    .filter(|s| !s.is_empty())
                    .map(String::from)
                    .collect()
            }
            s if s.starts_with('-') => return Err(format!("unknown argument {s:?}\n{USAGE}")),
            s if dir.is_none() => dir = Some(s.to_string()),
            s => return Err(format!("unexpected argument {s:?}\n{USAGE}")),
        }
    }
    let dir = dir.ok_or(USAGE)?;
    let profiles = load_dir(Path::new(&dir))?;
    let profiles = filter(profiles, &only);
    if profiles.is_empty() {
        return Err(format!(
            "{dir}: no profile files (*.json) with matching spans"
        ));
    }
    print!("{}", render_table(&profiles));
    if let Some(out) = svg {
        let text = render_svg(&profiles, &format!("mfnp profile {dir}"));
        std::fs::write(&out, text).map_err(|e| format!("{out}: {e}"))?;
        eprintln!("mfnp profile: wrote {out}");
    }
    Ok(())
}

fn filter(profiles: Vec<ProcessProfile>, only: &[String]) -> Vec<ProcessProfile> {
    if only.is_empty() {
        return profiles;
    }
    profiles
        .into_iter()
        .filter_map(|mut p| {
            p.spans.retain(|s| {
                only.iter()
                    .any(|o| *o == s.name || *o == format!("{}/{}", p.process, s.name))
            });
            (!p.spans.is_empty()).then_some(p)
        })
        .collect()
}

/// Reads and merges every `*.json` profile file of `dir`, processes in graph order.
pub fn load_dir(dir: &Path) -> Result<Vec<ProcessProfile>, String> {
    let entries = std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut paths: Vec<_> = entries
        .flatten()
        .map(|e| e.path())
        .filter(|p| {
            p.extension().is_some_and(|x| x == "json")
                && !p
                    .file_name()
                    .is_some_and(|n| n.to_string_lossy().starts_with('.'))
        })
        .collect();
    paths.sort();
    let mut files = Vec::new();
    for p in paths {
        let text = std::fs::read_to_string(&p).map_err(|e| format!("{}: {e}", p.display()))?;
        let f: ProfileFile =
            serde_json::from_str(&text).map_err(|e| format!("{}: {e}", p.display()))?;
        if f.scheme != PROFILE_SCHEME {
            return Err(format!(
                "{}: bucket scheme {:?}, this mfnp reads {PROFILE_SCHEME:?}",
                p.display(),
                f.scheme
            ));
        }
        files.push(f);
    }
    Ok(merge_files(files))
}

/// Merges files by process name; spans keep the order of their first appearance.
pub fn merge_files(files: Vec<ProfileFile>) -> Vec<ProcessProfile> {
    let mut out: Vec<ProcessProfile> = Vec::new();
    for f in files {
        let i = match out.iter().position(|p| p.process == f.process) {
            Some(i) => i,
            None => {
                out.push(ProcessProfile {
                    process: f.process.clone(),
                    files: 0,
                    all_final: true,
                    spans: Vec::new(),
                });
                out.len() - 1
            }
        };
        let p = &mut out[i];
        p.files += 1;
        p.all_final &= f.is_final;
        for s in f.spans {
            match p.spans.iter_mut().find(|x| x.name == s.name) {
                Some(x) => x.merge(&s),
                None => p.spans.push(s),
            }
        }
    }
    let rank = |name: &str| {
        ["perception", "mapper", "decider", "planner", "go1-driver"]
            .iter()
            .position(|&n| n == name)
            .unwrap_or(usize::MAX)
    };
    out.sort_by(|a, b| {
        rank(&a.process)
            .cmp(&rank(&b.process))
            .then(a.process.cmp(&b.process))
    });
    out
}

/// A latency with a unit that keeps three significant digits.
pub fn fmt_ns(ns: u64) -> String {
    let v = ns as f64;
    if ns < 1_000 {
        format!("{ns} ns")
    } else if ns < 1_000_000 {
        format!("{:.1} us", v / 1e3)
    } else if ns < 1_000_000_000 {
        format!("{:.2} ms", v / 1e6)
    } else {
        format!("{:.2} s", v / 1e9)
    }
}

/// The report: one table per process, then the frame-to-command verdict.
pub fn render_table(profiles: &[ProcessProfile]) -> String {
    let mut s = String::new();
    for p in profiles {
        let _ = writeln!(
            s,
            "{} ({} file{}{})",
            p.process,
            p.files,
            if p.files == 1 { "" } else { "s" },
            if p.all_final {
                ""
            } else {
                ", includes a periodic snapshot: the process did not exit cleanly or still runs"
            }
        );
        let _ = writeln!(
            s,
            "  {:<20} {:>8} {:>10} {:>10} {:>10} {:>10} {:>10}",
            "span", "count", "p50", "p99", "p99.9", "max", "mean"
        );
        for sp in &p.spans {
            let m = sp.summary();
            let _ = writeln!(
                s,
                "  {:<20} {:>8} {:>10} {:>10} {:>10} {:>10} {:>10}",
                sp.name,
                m.count,
                fmt_ns(m.p50_ns),
                fmt_ns(m.p99_ns),
                fmt_ns(m.p999_ns),
                fmt_ns(m.max_ns),
                fmt_ns(m.mean_ns)
            );
        }
        s.push('\n');
    }
    if let Some(f2c) = profiles
        .iter()
        .filter(|p| p.process == "planner")
        .flat_map(|p| &p.spans)
        .find(|s| s.name == "frame_to_cmd" && s.count > 0)
    {
        let p99 = f2c.quantile(0.99);
        let _ = writeln!(
            s,
            "frame_to_cmd p99 {} (goal <= {}): {}",
            fmt_ns(p99),
            fmt_ns(FRAME_TO_CMD_GOAL_NS),
            if p99 <= FRAME_TO_CMD_GOAL_NS {
                "met"
            } else {
                "NOT met"
            }
        );
    }
    s
}

fn xml_escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            c => o.push(c),
        }
    }
    o
}

/// A decade label: 1 ns, 10 ns, ... 1 s, 10 s.
fn decade_label(e: i32) -> String {
    let units = ["ns", "us", "ms", "s"];
    let u = (e.max(0) / 3).min(3) as usize;
    let mantissa = 10f64.powi(e - 3 * u as i32);
    format!("{} {}", mantissa, units[u])
}

const PANEL_W: f64 = 440.0;
const PANEL_H: f64 = 190.0;
const COLS: usize = 2;
const PLOT_L: f64 = 52.0;
const PLOT_R: f64 = 26.0;
/// Display bins: the histogram buckets (3 % wide) summed into 1/20 decade (12 %) bars.
const BINS_PER_DECADE: f64 = 20.0;
const PLOT_T: f64 = 34.0;
const PLOT_B: f64 = 30.0;

/// The histograms as an SVG: one panel per span, a shared log-scale latency axis (decades) so
/// panels compare, bar height = samples per 1/20 decade (linear, scaled to the panel's tallest
/// bar), dashed lines at p50 (blue) and p99 (red).
pub fn render_svg(profiles: &[ProcessProfile], title: &str) -> String {
    let panels: Vec<(&str, &SpanRecord)> = profiles
        .iter()
        .flat_map(|p| p.spans.iter().map(move |s| (p.process.as_str(), s)))
        .filter(|(_, s)| s.count > 0)
        .collect();
    let lo = panels
        .iter()
        .filter_map(|(_, s)| s.buckets.first())
        .map(|b| b[0].max(1))
        .min()
        .unwrap_or(1_000);
    let hi = panels
        .iter()
        .filter_map(|(_, s)| s.buckets.last())
        .map(|b| b[1])
        .max()
        .unwrap_or(1_000_000_000);
    let (e0, e1) = (
        (lo as f64).log10().floor() as i32,
        ((hi as f64).log10().ceil() as i32).max((lo as f64).log10().floor() as i32 + 1),
    );
    let rows = panels.len().div_ceil(COLS).max(1);
    let (w, h) = (PANEL_W * COLS as f64, 40.0 + PANEL_H * rows as f64);
    let mut s = String::new();
    let _ = writeln!(s, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>");
    let _ = writeln!(
        s,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"sans-serif\" font-size=\"10\">"
    );
    let _ = writeln!(
        s,
        "<rect x=\"0\" y=\"0\" width=\"{w}\" height=\"{h}\" fill=\"white\"/>"
    );
    let _ = writeln!(
        s,
        "<text x=\"10\" y=\"22\" font-size=\"14\" font-weight=\"bold\">{}</text>",
        xml_escape(title)
    );
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"22\" text-anchor=\"end\" fill=\"#555\">latency (log scale); bars: samples per 1/20 decade; blue p50, red p99</text>",
        w - 10.0
    );
    for (k, (process, sp)) in panels.iter().enumerate() {
        let (ox, oy) = (
            (k % COLS) as f64 * PANEL_W,
            40.0 + (k / COLS) as f64 * PANEL_H,
        );
        panel(&mut s, ox, oy, process, sp, e0, e1);
    }
    s.push_str("</svg>\n");
    s
}

/// The buckets summed into log-spaced display bins: (bin index k covering
/// [10^(k/20), 10^((k+1)/20)) ns, samples), in increasing order.
fn display_bins(sp: &SpanRecord) -> Vec<(i64, u64)> {
    let mut bins: Vec<(i64, u64)> = Vec::new();
    for b in &sp.buckets {
        let mid = (b[0].max(1) as f64 * b[1] as f64).sqrt();
        let k = (mid.log10() * BINS_PER_DECADE).floor() as i64;
        match bins.last_mut() {
            Some((last, n)) if *last == k => *n += b[2],
            _ => bins.push((k, b[2])),
        }
    }
    bins
}

fn panel(s: &mut String, ox: f64, oy: f64, process: &str, sp: &SpanRecord, e0: i32, e1: i32) {
    let (pw, ph) = (PANEL_W - PLOT_L - PLOT_R, PANEL_H - PLOT_T - PLOT_B);
    let (x0, y0) = (ox + PLOT_L, oy + PLOT_T);
    let span_dec = f64::from(e1 - e0);
    let xof =
        |ns: f64| x0 + ((ns.max(1.0).log10() - f64::from(e0)) / span_dec).clamp(0.0, 1.0) * pw;
    let m = sp.summary();
    let _ = writeln!(s, "<g>");
    let _ = writeln!(
        s,
        "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"11\" font-weight=\"bold\">{}/{}</text>",
        x0,
        oy + 14.0,
        xml_escape(process),
        xml_escape(&sp.name)
    );
    let _ = writeln!(
        s,
        "<text x=\"{:.1}\" y=\"{:.1}\" fill=\"#333\">n={} p50={} p99={} p99.9={} max={}</text>",
        x0,
        oy + 27.0,
        m.count,
        xml_escape(&fmt_ns(m.p50_ns)),
        xml_escape(&fmt_ns(m.p99_ns)),
        xml_escape(&fmt_ns(m.p999_ns)),
        xml_escape(&fmt_ns(m.max_ns))
    );
    let _ = writeln!(
        s,
        "<rect x=\"{x0:.1}\" y=\"{y0:.1}\" width=\"{pw:.1}\" height=\"{ph:.1}\" fill=\"#fafafa\" stroke=\"#999\"/>"
    );
    for e in e0..=e1 {
        let x = xof(10f64.powi(e));
        let _ = writeln!(
            s,
            "<line x1=\"{x:.1}\" y1=\"{y0:.1}\" x2=\"{x:.1}\" y2=\"{:.1}\" stroke=\"#ddd\"/>",
            y0 + ph
        );
        let _ = writeln!(
            s,
            "<text x=\"{x:.1}\" y=\"{:.1}\" text-anchor=\"middle\" fill=\"#555\">{}</text>",
            y0 + ph + 12.0,
            xml_escape(&decade_label(e))
        );
    }
    let bins = display_bins(sp);
    let peak = bins.iter().map(|b| b.1).max().unwrap_or(1).max(1);
    let _ = writeln!(
        s,
        "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\" fill=\"#555\">{peak}</text>",
        x0 - 4.0,
        y0 + 8.0
    );
    let _ = writeln!(
        s,
        "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\" fill=\"#555\">0</text>",
        x0 - 4.0,
        y0 + ph
    );
    let _ = write!(s, "<path fill=\"#4a7bb7\" d=\"");
    for &(k, n) in &bins {
        let (bx0, bx1) = (
            xof(10f64.powf(k as f64 / BINS_PER_DECADE)),
            xof(10f64.powf((k + 1) as f64 / BINS_PER_DECADE)),
        );
        let bh = n as f64 / peak as f64 * ph;
        let _ = write!(
            s,
            "M{:.2} {:.2}h{:.2}v{:.2}h{:.2}z",
            bx0,
            y0 + ph - bh,
            (bx1 - bx0).max(0.8),
            bh,
            -(bx1 - bx0).max(0.8)
        );
    }
    let _ = writeln!(s, "\"/>");
    for (v, colour) in [(m.p50_ns, "#1f5fbf"), (m.p99_ns, "#c62828")] {
        let x = xof(v as f64);
        let _ = writeln!(
            s,
            "<line x1=\"{x:.1}\" y1=\"{y0:.1}\" x2=\"{x:.1}\" y2=\"{:.1}\" stroke=\"{colour}\" stroke-dasharray=\"3,2\"/>",
            y0 + ph
        );
    }
    let _ = writeln!(s, "</g>");
}

#[cfg(test)]
mod tests {
    use super::*;
    use mfnp_shared::runtime::LogHistogram;

    fn record(name: &str, samples: impl IntoIterator<Item = u64>) -> SpanRecord {
        let mut h = LogHistogram::default();
        for v in samples {
            h.record(v);
        }
        h.to_record(name, "test span")
    }

    fn file(process: &str, spans: Vec<SpanRecord>, is_final: bool) -> ProfileFile {
        ProfileFile {
            process: process.into(),
            pid: 1,
            scheme: PROFILE_SCHEME.into(),
            started_ns: 0,
            written_ns: 1,
            is_final,
            spans,
        }
    }

    #[test]
    fn files_of_one_process_merge_to_the_percentiles_of_all_samples() {
        let a: Vec<u64> = (0..900).map(|i| 3_000_000 + i * 1_000).collect();
        let b: Vec<u64> = (0..100).map(|i| 40_000_000 + i * 100_000).collect();
        // A restart: two planner files, and the text round trip the real files take.
        let files: Vec<ProfileFile> = [
            file("planner", vec![record("frame_to_cmd", a.clone())], true),
            file("mapper", vec![record("update", [600_000; 10])], true),
            file(
                "planner",
                vec![record("tick", [1_000]), record("frame_to_cmd", b.clone())],
                false,
            ),
        ]
        .iter()
        .map(|f| serde_json::from_str(&f.to_json()).unwrap())
        .collect();
        let merged = merge_files(files);
        assert_eq!(
            merged
                .iter()
                .map(|p| p.process.as_str())
                .collect::<Vec<_>>(),
            ["mapper", "planner"]
        );
        let planner = &merged[1];
        assert_eq!((planner.files, planner.all_final), (2, false));
        assert_eq!(planner.spans[0].name, "frame_to_cmd");
        let all = record("frame_to_cmd", a.iter().chain(&b).copied());
        assert_eq!(planner.spans[0].summary(), all.summary());
        let m = planner.spans[0].summary();
        assert_eq!(m.count, 1000);
        // p50 in the 3-4 ms block, p99 in the 40-50 ms block, within a bucket (3.1 %).
        assert!(m.p50_ns >= 3_499_000 && m.p50_ns as f64 <= 3_499_000.0 * 1.032);
        assert!(m.p99_ns >= 49_000_000 && m.p99_ns as f64 <= 49_000_000.0 * 1.032);
        assert_eq!(m.max_ns, 49_900_000);
        let table = render_table(&merged);
        assert!(table.contains("frame_to_cmd"), "{table}");
        assert!(table.contains("NOT met"), "{table}");
    }

    /// Tags open and close in order, attributes are quoted, text has no raw `<` or `&`.
    fn assert_well_formed(xml: &str) {
        let mut stack: Vec<String> = Vec::new();
        let mut rest = xml;
        while let Some(i) = rest.find('<') {
            let text = &rest[..i];
            assert!(!text.contains('>'), "stray '>' in {text:?}");
            for (j, _) in text.match_indices('&') {
                let ent = &text[j..];
                assert!(
                    ["&amp;", "&lt;", "&gt;", "&quot;", "&apos;"]
                        .iter()
                        .any(|e| ent.starts_with(e)),
                    "bad entity in {text:?}"
                );
            }
            let end = rest[i..].find('>').expect("unclosed tag") + i;
            let tag = &rest[i + 1..end];
            assert_eq!(tag.matches('"').count() % 2, 0, "unbalanced quotes: {tag}");
            if tag.starts_with('?') {
            } else if let Some(name) = tag.strip_prefix('/') {
                assert_eq!(stack.pop().as_deref(), Some(name), "mismatched </{name}>");
            } else if !tag.ends_with('/') {
                stack.push(tag.split_whitespace().next().unwrap().to_string());
            }
            rest = &rest[end + 1..];
        }
        assert!(rest.trim().is_empty());
        assert!(stack.is_empty(), "unclosed: {stack:?}");
    }

    #[test]
    fn svg_is_well_formed_and_names_every_span() {
        let profiles = merge_files(vec![
            file(
                "planner",
                vec![
                    record("frame_to_cmd", (0..500).map(|i| 5_000_000 + i * 20_000)),
                    record("fmm", (0..500).map(|i| 2_000_000 + i * 7_000)),
                    record("empty", []),
                ],
                true,
            ),
            file(
                "go1-driver",
                vec![record("cmd_hop", (1..400).map(|i| i * 2_500))],
                true,
            ),
        ]);
        let svg = render_svg(&profiles, "test <run> & co");
        assert_well_formed(&svg);
        assert!(svg.starts_with("<?xml"));
        assert!(svg.trim_end().ends_with("</svg>"));
        for name in ["planner/frame_to_cmd", "planner/fmm", "go1-driver/cmd_hop"] {
            assert!(svg.contains(name), "{name} missing");
        }
        assert!(!svg.contains("planner/empty"), "empty spans get no panel");
        assert!(svg.contains("test &lt;run&gt; &amp; co"));
        assert!(svg.contains("1 ms") && svg.contains("10 ms"));
        for sp in profiles.iter().flat_map(|p| &p.spans) {
            let bins = display_bins(sp);
            assert_eq!(bins.iter().map(|b| b.1).sum::<u64>(), sp.count);
            assert!(bins.windows(2).all(|w| w[0].0 < w[1].0));
        }
        // Three panels, two columns: two rows.
        assert!(svg.contains(&format!("height=\"{}\"", 40.0 + 2.0 * PANEL_H)));
    }

    #[test]
    fn only_keeps_the_named_spans() {
        let profiles = merge_files(vec![
            file(
                "planner",
                vec![record("tick", [1]), record("fmm", [2])],
                true,
            ),
            file("mapper", vec![record("update", [3])], true),
        ]);
        let f = filter(profiles, &["planner/fmm".into(), "update".into()]);
        let names: Vec<_> = f
            .iter()
            .flat_map(|p| {
                p.spans
                    .iter()
                    .map(move |s| format!("{}/{}", p.process, s.name))
            })
            .collect();
        assert_eq!(names, ["mapper/update", "planner/fmm"]);
    }

    #[test]
    fn units_and_decades() {
        assert_eq!(fmt_ns(999), "999 ns");
        assert_eq!(fmt_ns(12_345), "12.3 us");
        assert_eq!(fmt_ns(19_990_000), "19.99 ms");
        assert_eq!(fmt_ns(2_500_000_000), "2.50 s");
        assert_eq!(decade_label(0), "1 ns");
        assert_eq!(decade_label(4), "10 us");
        assert_eq!(decade_label(9), "1 s");
    }
}
