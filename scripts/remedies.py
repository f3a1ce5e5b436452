#!/usr/bin/env python3
"""Measures the remedies beyond the paper (docs/remedies.md).

Runs every preset with each path-following controller (and the
goal-attracted one) with all remedies on (their defaults), all off (the
paper's controller), and each remedy off alone, and prints Markdown tables:
robots arrived, the last arrival, the smallest clearance and the omega sign
reversals per metre travelled. Run from the repository root after
`cargo build --release`; it calls target/release/avi."""
import json, os, subprocess, sys

AVI = os.environ.get("AVI", "target/release/avi")
# name: (default, off); keep_right_gain's "off" is the paper presets' 0.5.
REMEDIES = {
    "goal_repulsion_radius": (1.5, 0.0),
    "known_wall_zone": (0.5, 0.0),
    "keep_right_gain": (1.0, 0.5),
    "stall_time": (6.0, 0.0),
    "gain_leakage": (0.2, 0.0),
    "repulsion_filter_time": (0.6, 0.0),
    "crossing_yield": (4.0, 0.0),
}
PRESETS = ["paper-sim1", "paper-sim2", "paper-multi", "u-trap", "corridor", "circle-swap", "circle-swap-16", "arena"]
CONTROLLERS = ["conventional", "adaptive", "goal_attracted"]

def run(preset, controller, settings):
    args = [AVI, "run", f"maps/{preset}.json", "--controller", controller, "--json"]
    for k, v in settings.items():
        args += ["--set", f"{k}={v}"]
    out = subprocess.run(args, capture_output=True, text=True, check=True).stdout
    rs = json.loads(out)["robots"]
    arrived = sum(r["reached_goal"] for r in rs)
    last = max((r["time_to_goal_s"] or 0) for r in rs) if arrived == len(rs) else None
    clearance = min(r["min_clearance_m"] for r in rs)
    travelled = sum(r["path_length_m"] for r in rs)
    per_m = sum(r["omega_sign_reversals"] for r in rs) / travelled if travelled > 0 else 0.0
    return arrived, len(rs), last, clearance, per_m

def cell(r):
    arrived, n, last, clearance, per_m = r
    t = f"{last:.1f} s" if last is not None else "-"
    return f"{arrived}/{n}, {t}, {clearance:.2f} m, {per_m:.1f}"

def main():
    on = {k: v[0] for k, v in REMEDIES.items()}
    off = {k: v[1] for k, v in REMEDIES.items()}
    print("The five new remedies on (the defaults) against as in the paper presets (the five off, "
          "keep-right 0.5, the two tracking additions on). "
          "Each cell: arrived, last arrival, smallest clearance, ω sign reversals per metre.\n")
    print("| preset | controller | as the paper presets | all on |")
    print("|---|---|---|---|")
    for p in PRESETS:
        for c in CONTROLLERS:
            print(f"| {p} | {c} | {cell(run(p, c, off))} | {cell(run(p, c, on))} |")
    print("\nEach remedy off alone, the others on (the two path-following controllers).\n")
    print("| preset | controller | " + " | ".join(f"no {k}" for k in REMEDIES) + " |")
    print("|---|---|" + "---|" * len(REMEDIES))
    for p in PRESETS:
        for c in CONTROLLERS[:2]:
            cells = [cell(run(p, c, {**on, k: REMEDIES[k][1]})) for k in REMEDIES]
            print(f"| {p} | {c} | " + " | ".join(cells) + " |")
        sys.stdout.flush()

if __name__ == "__main__":
    main()
