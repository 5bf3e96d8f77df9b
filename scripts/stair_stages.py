#!/usr/bin/env python3
# Where floor changes are won and lost, from one `mfnp eval` run: the decider's policy events in
# the run's log (stderr of `mfnp eval`) and the per-episode results.
#   python3 scripts/stair_stages.py OUT/POLICY.log OUT/POLICY/results.jsonl
import collections, json, re, sys

log, results = sys.argv[1], sys.argv[2]
pat = re.compile(r"policy event episode=(\d+) step=(\d+) kind=(\w+).*?text=(\w+)")
events = collections.defaultdict(list)
for line in open(log, errors="replace"):
    m = pat.search(line)
    if m:
        ep, step, kind, text = int(m[1]), int(m[2]), m[3], m[4]
        events[ep].append((step, text if kind == "InterFloorTransition" else kind))
rows = [json.loads(l) for l in open(results)]

def has(ep, what):
    return any(t == what for _, t in events.get(ep, []))

# Episode k of the set (0-based) is episode k + 1 in the decider's events.
started = [k for k in range(len(rows)) if has(k + 1, "Started")]
entered = [k for k in started if has(k + 1, "EnteredStairs")]
timed_out_before = [
    k for k in started
    if any(t == "TimedOut" for _, t in events[k + 1])
    and not has(k + 1, "EnteredStairs")
]
arrived = [k for k in started if has(k + 1, "ArrivedNewFloor")]
unplanned = [k for k in range(len(rows)) if has(k + 1, "UnplannedFloorChange")]
other = [k for k, r in enumerate(rows) if r["split"] == "other_floor"]
other_changed = [k for k in other if rows[k]["floor_changes"] > 0]
other_won = [k for k in other if rows[k]["success"]]
same = [k for k, r in enumerate(rows) if r["split"] == "same_floor"]
same_left = [k for k in same if rows[k]["floor_changes"] > 0]

print("| stage | episodes |")
print("|---|---:|")
print(f"| the stair decision fired and a flight was chosen | {len(started)} |")
print(f"| ... entered the flight | {len(entered)} |")
print(f"| ... timed out before entering it (200 steps) | {len(timed_out_before)} |")
print(f"| ... arrived on another floor | {len(arrived)} |")
print(f"| floor changed without a decision | {len(unplanned)} |")
print(f"| other-floor episodes / changed floor / succeeded | {len(other)} / {len(other_changed)} / {len(other_won)} |")
print(f"| other-floor successes among those that changed floor | {sum(1 for k in other_won if k in other_changed)} |")
print(f"| same-floor episodes that left their floor | {len(same_left)} of {len(same)} |")
by_start = collections.defaultdict(lambda: [0, 0, 0])
for k in other:
    s = by_start[rows[k]["start_floor"]]
    s[0] += 1
    s[1] += rows[k]["floor_changes"] > 0
    s[2] += rows[k]["success"]
print()
print("| other-floor episodes by start floor | n | changed floor | succeeded |")
print("|---|---:|---:|---:|")
for f in sorted(by_start):
    n, c, w = by_start[f]
    print(f"| {f} | {n} | {c} | {w} |")
