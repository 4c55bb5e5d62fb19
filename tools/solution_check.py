#!/usr/bin/env python3
"""Checks an `apfplan benchmark` folder's solutions apart from the tool, in Cartesian coordinates.

  tools/solution_check.py BENCH_DIR [--out FILE.md] [--drivable-tolerance M2]

For every imported run of BENCH_DIR/benchmark.csv it reads the CommonRoad file the row names and
the run's BENCH_DIR/runs/<file stem>/<guide>/solution.xml, and judges the solution's states with
code that shares nothing with apfplan's C++ (Shapely, Debian's python3-shapely, for the
geometry):
  - the goal: the first state whose time step lies in a goal state's time interval, with its
    position in one of that goal state's shapes (rectangle, circle, polygon, lanelets; any
    position when none), its velocity and orientation (modulo 2 pi) in their intervals where
    given (CommonRoad's GoalRegion.is_reached);
  - collisions: steps at which the ego's rectangle (CommonRoad vehicle 2, 4.508 m x 1.610 m,
    about the solution's position) touches an obstacle's shape at that time step, the obstacle
    existing from its initial time step to its last state; the ego's own recording (a dynamic
    obstacle whose initial state is the planning problem's, within 0.1 m, 0.01 rad, 0.1 m/s)
    is left out as apfplan's importer leaves it out;
  - the drivable area: steps at which more than --drivable-tolerance m^2 (default 1e-4) of the
    ego's rectangle lies outside the union of all lanelets (gaps between neighbouring lanelets
    up to 0.1 m wide closed), the area CommonRoad's boundary_collision keeps the ego in.
It compares these with the row's `goal reached`, `goal reached at [s]`, `solution ends at [s]`,
`collision steps` and `drivable area [%]`, and `solved` with the row's `feasible` (the KS2 check
is not repeated here). Writes a markdown report (stdout, or --out) and exits 1 when the goal,
the solution's end or a collision disagrees, 2 on bad input. A drivable-area disagreement is
reported, not failed: apfplan judges against the road it kept (its route's lanes), which is
at most the lanelets' union, so it may be stricter.
"""
import argparse
import csv
import math
import os
import sys
import xml.etree.ElementTree as ET

try:
    from shapely.geometry import Point, Polygon, box
    from shapely.ops import unary_union
    from shapely import affinity
except ImportError:  # pragma: no cover
    print("solution_check.py: needs Shapely (Debian python3-shapely; tools/setup.sh installs it)",
          file=sys.stderr)
    sys.exit(77)

EGO_LENGTH, EGO_WIDTH = 4.508, 1.610  # CommonRoad vehicle 2 (BMW 320i)
CRACK = 0.05  # [m] gaps between lanelets up to twice this wide are closed
TIME_COLUMNS = ("goal reached at [s]", "solution ends at [s]")


def fail(msg):
    print("solution_check.py: " + msg, file=sys.stderr)
    sys.exit(2)


def num(node, path):
    found = node.find(path)
    if found is None or found.text is None:
        return None
    return float(found.text)


def exact_or_centre(node, name):
    """A state's value: <name><exact> or the centre of <name><intervalStart/End>."""
    v = node.find(name)
    if v is None:
        return None
    if v.find("exact") is not None:
        return float(v.find("exact").text)
    lo, hi = num(v, "intervalStart"), num(v, "intervalEnd")
    return None if lo is None or hi is None else 0.5 * (lo + hi)


def interval(node, name):
    v = node.find(name)
    if v is None:
        return None
    if v.find("exact") is not None:
        x = float(v.find("exact").text)
        return (x, x)
    return (num(v, "intervalStart"), num(v, "intervalEnd"))


def points(node):
    return [(float(p.find("x").text), float(p.find("y").text)) for p in node.findall("point")]


def shape_polygons(shape):
    """The shapes of a <shape> or <position> element, in their own frame."""
    out = []
    for r in shape.findall("rectangle"):
        length, width = num(r, "length"), num(r, "width")
        rect = box(-length / 2, -width / 2, length / 2, width / 2)
        rect = affinity.rotate(rect, num(r, "orientation") or 0.0, origin=(0, 0), use_radians=True)
        cx, cy = num(r, "center/x") or 0.0, num(r, "center/y") or 0.0
        out.append(affinity.translate(rect, cx, cy))
    for c in shape.findall("circle"):
        cx, cy = num(c, "center/x") or 0.0, num(c, "center/y") or 0.0
        out.append(Point(cx, cy).buffer(num(c, "radius"), resolution=64))
    for p in shape.findall("polygon"):
        out.append(Polygon(points(p)).buffer(0))
    for group in shape.findall("shapeGroup"):
        out.extend(shape_polygons(group))
    return out


def ego_rectangle(x, y, orientation):
    rect = box(-EGO_LENGTH / 2, -EGO_WIDTH / 2, EGO_LENGTH / 2, EGO_WIDTH / 2)
    return affinity.translate(affinity.rotate(rect, orientation, origin=(0, 0), use_radians=True), x, y)


def heading_in(h, lo, hi):
    k0 = math.floor((lo - h) / (2 * math.pi))
    return any(lo <= h + k * 2 * math.pi <= hi for k in (k0, k0 + 1, k0 + 2))


class Scenario:
    def __init__(self, path):
        try:
            root = ET.parse(path).getroot()
        except (OSError, ET.ParseError) as e:
            fail(f"{path}: {e}")
        self.path = path
        self.dt = float(root.get("timeStepSize"))
        self.lanelets = {}
        for l in root.findall("lanelet"):
            left, right = points(l.find("leftBound")), points(l.find("rightBound"))
            self.lanelets[l.get("id")] = Polygon(left + right[::-1]).buffer(0)
        # The lanelets' union, its cracks closed: neighbouring lanelets whose shared bounds do not
        # quite meet (NGSIM's maps leave gaps of a few cm) leave slivers between them, which
        # CommonRoad's boundary, built along the outer bounds of each section, does not have.
        union = unary_union(list(self.lanelets.values()))
        self.road = union.buffer(CRACK, join_style=2).buffer(-CRACK, join_style=2).union(union)
        problem = root.find("planningProblem")
        if problem is None:
            fail(f"{path}: no planningProblem")
        init = problem.find("initialState")
        self.initial = {
            "x": num(init, "position/point/x"), "y": num(init, "position/point/y"),
            "orientation": exact_or_centre(init, "orientation"),
            "velocity": exact_or_centre(init, "velocity"), "time": exact_or_centre(init, "time"),
        }
        self.goals = [self.goal_state(g) for g in problem.findall("goalState")]
        self.obstacles = [o for o in (self.obstacle(n) for n in list(root)) if o]

    def goal_state(self, g):
        shapes = []
        pos = g.find("position")
        if pos is not None:
            shapes = shape_polygons(pos)
            for ref in pos.findall("lanelet"):
                shapes.append(self.lanelets[ref.get("ref")])
            for p in pos.findall("point"):
                shapes.append(Point(float(p.find("x").text), float(p.find("y").text)))
        return {"shapes": shapes, "time": interval(g, "time"), "velocity": interval(g, "velocity"),
                "orientation": interval(g, "orientation")}

    def obstacle(self, n):
        if n.tag not in ("dynamicObstacle", "staticObstacle", "obstacle"):
            return None
        shape = n.find("shape")
        if shape is None:
            return None
        local = unary_union(shape_polygons(shape))
        states = {}
        init = n.find("initialState")
        all_states = ([init] if init is not None else []) + n.findall("trajectory/state")
        for s in all_states:
            t = exact_or_centre(s, "time")
            x, y = num(s, "position/point/x"), num(s, "position/point/y")
            if t is None or x is None:
                continue
            states[int(round(t))] = (x, y, exact_or_centre(s, "orientation") or 0.0,
                                     exact_or_centre(s, "velocity"))
        if not states:
            return None
        first = states[min(states)]
        i = self.initial
        if (n.tag != "staticObstacle" and min(states) == i["time"] and first[3] is not None
                and math.hypot(first[0] - i["x"], first[1] - i["y"]) <= 0.1
                and abs(first[2] - i["orientation"]) <= 0.01
                and abs(first[3] - i["velocity"]) <= 0.1):
            return None  # the ego's own recording
        static = n.tag == "staticObstacle" or (n.findtext("role") == "static")
        return {"id": n.get("id"), "local": local, "states": states, "static": static}

    def obstacle_at(self, o, step):
        if o["static"]:
            x, y, h, _ = o["states"][min(o["states"])]
        elif step in o["states"]:
            x, y, h, _ = o["states"][step]
        else:
            return None
        return affinity.translate(affinity.rotate(o["local"], h, origin=(0, 0), use_radians=True), x, y)


def solution_states(path):
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as e:
        fail(f"{path}: {e}")
    out = []
    for s in root.iter("ksState"):
        out.append({k: float(s.find(k).text) for k in ("x", "y", "orientation", "velocity")})
        out[-1]["time"] = int(s.find("time").text)
    if not out:
        fail(f"{path}: no ksState")
    return out


def goal_step(scenario, states):
    for k, s in enumerate(states):
        for g in scenario.goals:
            lo, hi = g["time"]
            if not lo <= s["time"] <= hi:
                continue
            if g["velocity"] and not g["velocity"][0] <= s["velocity"] <= g["velocity"][1]:
                continue
            if g["orientation"] and not heading_in(s["orientation"], *g["orientation"]):
                continue
            p = Point(s["x"], s["y"])
            if g["shapes"] and not any(shape.intersects(p) for shape in g["shapes"]):
                continue
            return k
    return None


def judge(scenario, states, dt, tolerance):
    k = goal_step(scenario, states)
    collisions, off_road, worst_outside = 0, 0, 0.0
    for s in states:
        ego = ego_rectangle(s["x"], s["y"], s["orientation"])
        touching = False
        for o in scenario.obstacles:
            shape = scenario.obstacle_at(o, s["time"])
            if shape is not None and ego.intersects(shape):
                touching = True
                break
        collisions += touching
        outside = ego.difference(scenario.road).area
        worst_outside = max(worst_outside, outside)
        off_road += outside > tolerance
    t0 = scenario.initial["time"]
    return {
        "goal reached": k is not None,
        "goal reached at [s]": None if k is None else (states[k]["time"] - t0) * dt,
        "solution ends at [s]": (states[-1]["time"] - t0) * dt,
        "collision steps": collisions,
        "drivable area [%]": 100.0 * (len(states) - off_road) / len(states),
        "outside max [m^2]": worst_outside,
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("bench_dir")
    ap.add_argument("--out")
    ap.add_argument("--drivable-tolerance", type=float, default=1e-4)
    args = ap.parse_args()
    table = os.path.join(args.bench_dir, "benchmark.csv")
    try:
        rows = list(csv.DictReader(open(table, newline="")))
    except OSError as e:
        fail(f"{table}: {e}")
    scenarios, lines, failures, drivable_notes = {}, [], 0, 0
    header = ("| file | guide | goal reached (tool / check) | at [s] | solution ends [s] | "
              "collision steps | drivable area [%] | outside max [m^2] | solved (tool / check) |")
    lines += [header, "|" + "---|" * 9]
    for r in rows:
        if r["imported"] != "yes":
            continue
        path = r["file"]
        stem = os.path.splitext(os.path.basename(path))[0]
        solution = os.path.join(args.bench_dir, "runs", stem, r["guide"], "solution.xml")
        if path not in scenarios:
            scenarios[path] = Scenario(path)
        sc = scenarios[path]
        got = judge(sc, solution_states(solution), sc.dt, args.drivable_tolerance)
        tool_time = {c: (None if r[c] in ("-", "") else float(r[c])) for c in TIME_COLUMNS}
        bad = (r["goal reached"] == "yes") != got["goal reached"]
        for c in TIME_COLUMNS:
            a, b = tool_time[c], got[c]
            bad |= (a is None) != (b is None) or (a is not None and abs(a - b) > 0.006)
        bad |= int(r["collision steps"]) != got["collision steps"]
        tool_drivable = float(r["drivable area [%]"].rstrip(" %"))
        drivable_differs = abs(tool_drivable - got["drivable area [%]"]) > 0.05
        solved = (got["goal reached"] and got["collision steps"] == 0
                  and got["drivable area [%]"] == 100.0 and r["feasible"] == "yes")
        # A solved verdict may differ only through the drivable area (reported, not failed).
        bad |= (r["solved"] == "yes") != solved and not drivable_differs
        failures += bad
        drivable_notes += drivable_differs

        def t(v):
            return "-" if v is None else f"{v:.2f}"
        lines.append(
            f"| {stem} | {r['guide']} | {r['goal reached']} / {'yes' if got['goal reached'] else 'no'} | "
            f"{t(tool_time[TIME_COLUMNS[0]])} / {t(got[TIME_COLUMNS[0]])} | "
            f"{t(tool_time[TIME_COLUMNS[1]])} / {t(got[TIME_COLUMNS[1]])} | "
            f"{r['collision steps']} / {got['collision steps']} | "
            f"{tool_drivable:.1f} / {got['drivable area [%]']:.1f} | {got['outside max [m^2]']:.4f} | "
            f"{r['solved']} / {'yes' if solved else 'no'}{' **differs**' if bad else ''} |")
    summary = (f"{len(lines) - 2} runs checked apart from the tool (tools/solution_check.py, Shapely): "
               f"{failures} disagree on the goal, the solution's end, a collision or the verdict; "
               f"{drivable_notes} differ on the drivable area (apfplan keeps its route's lanes, the "
               f"check the union of all lanelets, with {args.drivable_tolerance:g} m^2 of the ego outside "
               "allowed).")
    text = "# Solutions checked apart from the tool\n\n" + summary + "\n\n" + "\n".join(lines) + "\n"
    if args.out:
        with open(args.out + ".tmp", "w") as f:
            f.write(text)
        os.replace(args.out + ".tmp", args.out)
    else:
        sys.stdout.write(text)
    print(summary, file=sys.stderr)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
