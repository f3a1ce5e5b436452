#!/usr/bin/env python3
"""The generalisation suite's table for docs/arrival.md, against the issue's targets.

    python3 scripts/suite-table.py DIR [DIR...]

DIR is what scripts/suite.sh wrote (manifest.json and rows.jsonl). Per
family and controller: robots, arrived (by the scene's limit) and arrived in
time (by each robot's own deadline, 3 x first plan / 0.15 m/s + 60 s), stuck,
collisions (the runs they fell in), the least clearance, the runs under 2 cm,
the longest turning in place and the runs where it passed 10 s. Markdown out.
"""
import json, os, sys
from collections import defaultdict

def main(dirs):
    acc = defaultdict(lambda: defaultdict(float))
    order = []
    for d in dirs:
        manifest = json.load(open(os.path.join(d, "manifest.json")))
        family = {s["file"]: s["family"] for s in manifest["scenes"]}
        for line in open(os.path.join(d, "rows.jsonl")):
            r = json.loads(line)
            if r["status"] != "ok":
                continue
            key = (family[os.path.basename(r["scene"])], r["controller"])
            if key not in acc:
                order.append(key)
            a = acc[key]
            a["runs"] += 1
            for k in ("robots", "reached", "arrived_in_time", "stuck", "collisions"):
                a[k] += r[k]
            a["coll_runs"] += r["collisions"] > 0
            a["min_clr"] = min(a.get("min_clr", 1e9), r["min_clearance_m"])
            a["clr_runs"] += r["min_clearance_m"] < 0.02
            a["spin"] = max(a.get("spin", 0.0), r["turn_in_place_max_s"])
            a["spin_runs"] += r["turn_in_place_max_s"] > 10.0
    fams = ["mapf", "blocks", "doorway", "bottleneck", "lattice", "discs"]
    order.sort(key=lambda k: (fams.index(k[0]) if k[0] in fams else 99, k[1]))
    print("| family | controller | runs | robots | arrived | in time | stuck | collisions (runs) | least clearance (m) | runs < 2 cm | longest turning in place (s) | runs > 10 s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    tot = defaultdict(lambda: defaultdict(float))
    for key in order:
        a = acc[key]
        t = tot[key[1]]
        for k in ("runs", "robots", "reached", "arrived_in_time", "stuck", "collisions", "coll_runs", "clr_runs", "spin_runs"):
            t[k] += a[k]
        t["min_clr"] = min(t.get("min_clr", 1e9), a["min_clr"])
        t["spin"] = max(t.get("spin", 0.0), a["spin"])
        row(key[0], key[1], a)
    for c, t in sorted(tot.items()):
        row("**all**", c, t)

def row(f, c, a):
    pct = lambda k: f"{100 * a[k] / a['robots']:.1f} %" if a["robots"] else "-"
    print(f"| {f} | {c} | {a['runs']:.0f} | {a['robots']:.0f} | {pct('reached')} | {pct('arrived_in_time')} | {a['stuck']:.0f} | "
          f"{a['collisions']:.0f} ({a['coll_runs']:.0f}) | {a['min_clr']:.3f} | {a['clr_runs']:.0f} | {a['spin']:.1f} | {a['spin_runs']:.0f} |")

if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
