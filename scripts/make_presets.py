#!/usr/bin/env python3
"""Writes the preset scenarios in maps/ (run from the repository root).

Each map is drawn with boxes in metres on a 0.05 m grid; the JSON is what a
person could write by hand, with rows top first."""
import json, math, os

RES = 0.05

class Map:
    def __init__(self, w_m, h_m):
        self.w, self.h = round(w_m / RES), round(h_m / RES)
        self.cells = [[False] * self.w for _ in range(self.h)]  # [gy][gx], gy from the bottom
        self.box(0, 0, w_m, RES)
        self.box(0, h_m - RES, w_m, h_m)
        self.box(0, 0, RES, h_m)
        self.box(w_m - RES, 0, w_m, h_m)

    def box(self, x0, y0, x1, y1):
        for gy in range(self.h):
            for gx in range(self.w):
                cx, cy = (gx + 0.5) * RES, (gy + 0.5) * RES
                if x0 <= cx <= x1 and y0 <= cy <= y1:
                    self.cells[gy][gx] = True

    def rows(self):
        return ["".join("#" if c else "." for c in self.cells[gy]) for gy in reversed(range(self.h))]

# The newest version of the defaults (src/sim/defaults.rs, CURRENT_DEFAULTS).
DEFAULTS = 2

def scenario(name, desc, m, robots, unknown=(), dynamic=(), params=None, duration=120.0):
    s = {"version": 1, "name": name, "description": desc,
         # The paper's presets keep version 1 of the defaults (src/sim/defaults.rs), where
         # every later remedy is off; the others are made with this build's defaults.
         "defaults": 1 if params is PAPER else DEFAULTS,
         "map": {"resolution": RES, "origin": [0.0, 0.0], "rows": m.rows()},
         "unknown_obstacles": [{"box": list(b)} for b in unknown],
         "dynamic_obstacles": list(dynamic),
         "robots": robots,
         "params": params or {},
         "sim": {"dt": 0.02, "duration_s": duration, "seed": 1}}
    with open(os.path.join("maps", name + ".json"), "w") as f:
        json.dump(s, f, indent=1)
        f.write("\n")

# The paper's presets switch off every remedy beyond the paper
# (docs/remedies.md), keep the keep-right gain their tables were measured
# with and plan with the paper's A*, so they reproduce the paper's controller
# and paths.
PAPER = {"goal_repulsion_radius": 0.0, "known_wall_zone": 0.0, "stall_time": 0.0, "gain_leakage": 0.0,
         "repulsion_filter_time": 0.0, "keep_right_gain": 0.5, "planner": "astar"}

def robot(x, y, th, gx, gy, c="adaptive"):
    return {"start": [x, y, th], "goal": [gx, gy], "controller": c}

def sim1_map():
    m = Map(8.0, 6.0)
    m.box(2.4, 0.0, 2.6, 2.6)   # a known wall from the bottom the plan goes over
    m.box(5.4, 3.4, 5.6, 6.0)   # a known wall from the top the plan goes under
    return m

os.makedirs("maps", exist_ok=True)
SIM1_BOX = (3.8, 3.0, 4.2, 3.45)

# Simulation 1 (model.md §6.1): one robot, known walls, an unknown box on the
# planned path's straight stretch between the walls (y = 2.4 there).
scenario("paper-sim1",
         "Navigation simulation 1 of the paper (Table 1): the A* path goes round two known walls; "
         "an unknown box (red) sits on it. The robot sees the box 2 m out, is repelled inside 1 m, "
         "goes round it, returns to the path and reaches the goal.",
         sim1_map(), [robot(1.0, 1.2, 0.0, 7.0, 4.6)],
         unknown=[(SIM1_BOX)], params=PAPER)

# Simulation 2 (model.md §6.2): as 1, with a person crossing in front of the
# robot after it has passed the box, walking away.
scenario("paper-sim2",
         "Navigation simulation 2 of the paper (Table 2): as simulation 1, and a person (a 0.25 m disc) "
         "crosses in front of the robot and walks away; the robot avoids it and recovers to its path.",
         sim1_map(), [robot(1.0, 1.2, 0.0, 7.0, 4.6)],
         unknown=[(SIM1_BOX)],
         dynamic=[{"radius": 0.25, "speed": 0.4, "mode": "once", "start_delay_s": 24.0,
                   "waypoints": [[4.1, 0.3], [4.1, 3.8]]}], params=PAPER)

# Multi-robot (model.md §6.3): four robots whose planned paths cross.
m = Map(8.0, 8.0)
m.box(3.7, 3.7, 4.3, 4.3)
scenario("paper-multi",
         "Multi-robot simulation of the paper: four robots, each with its own goal, plan paths that cross "
         "round a central pillar; no supervisor, each avoids the others from its own LiDAR.",
         m, [robot(1.0, 2.5, 0.0, 7.0, 5.5), robot(7.0, 2.0, math.pi, 1.0, 5.0),
             robot(2.5, 7.0, -math.pi / 2, 5.5, 1.0), robot(5.0, 1.0, math.pi / 2, 2.0, 7.0)],
         params=PAPER, duration=150.0)

# U-shaped trap: the goal lies behind a U opening towards the robot.
m = Map(7.0, 5.0)
m.box(3.0, 1.0, 3.2, 4.0)
m.box(1.8, 1.0, 3.2, 1.2)
m.box(1.8, 3.8, 3.2, 4.0)
scenario("u-trap",
         "A U-shaped wall opens towards the robot with the goal behind it. The goal-attracted controller "
         "drives into the U and is caught in its local minimum; the path-attracted controllers follow "
         "the A* path round it.",
         m, [robot(0.6, 2.5, 0.0, 5.5, 2.5, "goal_attracted")], duration=120.0)

# Narrow corridor with a robot coming the other way.
m = Map(8.0, 3.0)
m.box(0.0, 0.0, 8.0, 0.9)
m.box(0.0, 2.1, 8.0, 3.0)
m.box(0.0, 0.0, 1.0, 3.0)
m.box(7.0, 0.0, 8.0, 3.0)
scenario("corridor",
         "A 1.2 m corridor with two robots meeting head-on. With the paper's law both walls sit inside "
         "the 1 m security zone and push a robot back to the middle harder than anything pushes it "
         "aside, so the two stall nose to nose. With the remedies beyond the paper (the defaults) the "
         "known walls push only when close, each robot keeps right, and they pass.",
         m, [robot(2.0, 1.5, 0.0, 6.0, 1.5), robot(6.0, 1.5, math.pi, 2.0, 1.5)], duration=120.0)

# Robots swapping places across a 4 m circle, as in RVO2's Circle example
# (the ORCA comparison of docs/remedies.md uses the same circle).
def circle_swap(name, n, desc):
    m = Map(11.0, 11.0)  # goals 1.5 m from the walls, outside the security zone
    robots = []
    for i in range(n):
        a = 2 * math.pi * i / n
        x, y = 5.5 + 4.0 * math.cos(a), 5.5 + 4.0 * math.sin(a)
        gx, gy = 5.5 - 4.0 * math.cos(a), 5.5 - 4.0 * math.sin(a)
        robots.append(robot(round(x, 3), round(y, 3), round(a + math.pi, 4), round(gx, 3), round(gy, 3)))
    scenario(name, desc, m, robots, duration=300.0)

circle_swap("circle-swap", 8,
            "Eight robots on a 4 m circle swap with the robot opposite: all planned paths meet in the "
            "centre, the hardest case for radial repulsion. With the paper's law the conventional robots "
            "deadlock round the centre; with the remedies beyond the paper (the defaults) they keep right, "
            "replan round a stall and get through, like a roundabout.")
circle_swap("circle-swap-16", 16,
            "Sixteen robots on a 4 m circle swap with the robot opposite: a crowd at the centre that only "
            "the stall replans (stall_time) untangle for the conventional controller.")

# A small arena like the TurtleBot3 world: an outer wall 4.5 m across and a
# 3x3 grid of 0.3 m pillars 1.1 m apart; three robots cross it between the
# pillars to goals 0.5 m from the wall.
m = Map(5.0, 5.0)
m.box(0.0, 0.0, 5.0, 0.25)
m.box(0.0, 4.75, 5.0, 5.0)
m.box(0.0, 0.0, 0.25, 5.0)
m.box(4.75, 0.0, 5.0, 5.0)
m.disc = None
for i in (-1, 0, 1):
    for j in (-1, 0, 1):
        cx, cy = 2.5 + 1.1 * i, 2.5 + 1.1 * j
        for gy in range(m.h):
            for gx in range(m.w):
                if math.hypot((gx + 0.5) * RES - cx, (gy + 0.5) * RES - cy) <= 0.15:
                    m.cells[gy][gx] = True
scenario("arena",
         "A small arena like the TurtleBot3 world: a 4.5 m outer wall and a 3x3 grid of 0.3 m pillars "
         "1.1 m apart. Three robots cross between the pillars to goals 0.5 m from the wall, where both "
         "sides of a passage are inside the 1 m security zone.",
         m, [robot(0.75, 0.75, math.pi / 4, 4.25, 4.25), robot(4.25, 0.75, 3 * math.pi / 4, 0.75, 4.25),
             robot(0.75, 3.05, 0.0, 4.25, 1.95)], duration=300.0)
print("wrote", sorted(os.listdir("maps")))
