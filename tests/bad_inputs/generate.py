#!/usr/bin/env python3
"""Writes the bad-input corpus of tests/bad_inputs/ (the files are committed; rerun this only
to change them): each file breaks one rule of apfplan.scenario/1, and expected.txt says where
(the JSON pointer) and what (a substring of the message) the one-line error must be. The
tests in tests/scenario/ and tests/cli/ check every file against it; README.md lists them.
The 10 MB file is not here: the tests write it into a temporary directory."""

import copy
import json
import os
import random

HERE = os.path.dirname(os.path.abspath(__file__))

BASE = {
    "schema": "apfplan.scenario/1",
    "name": "bad_input",
    "road": {
        "origin": {"x": 0.0, "y": 0.0, "heading": 0.0},
        "segments": [{"length": 200.0, "curvature": 0.0}],
        "lane_width": 3.5,
        "lanes_left": 1,
        "lanes_right": 0,
    },
    "ego": {"s": 10.0, "l": 0.0, "speed": 9.72, "accel": 0.0, "length": 4.8, "width": 1.9,
            "mass": 1500.0, "target_speed": 9.72},
    "obstacles": [
        {"id": "obs_1", "kind": "vehicle", "length": 4.8, "width": 1.9, "mass": 1500.0,
         "s": 60.0, "l": 0.0, "motion": "static"}
    ],
    "simulation": {"duration": 20.0, "dt": 0.1},
}

entries = []  # (file, pointer, substring, what is wrong)


def text_of(doc):
    return json.dumps(doc, indent=2) + "\n"


def write(name, content, pointer, substring, what):
    data = content.encode("utf-8") if isinstance(content, str) else content
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(data)
    entries.append((name, pointer, substring, what))


def mutated(name, pointer, substring, what, change):
    doc = copy.deepcopy(BASE)
    change(doc)
    write(name, text_of(doc), pointer, substring, what)


def setter(path, value):
    def change(doc):
        node = doc
        for key in path[:-1]:
            node = node[key]
        node[path[-1]] = value
    return change


def remover(path):
    def change(doc):
        node = doc
        for key in path[:-1]:
            node = node[key]
        del node[path[-1]]
    return change


base_text = text_of(BASE)

# ---- not JSON at all, or broken JSON
write("empty.json", b"", "/", "empty file", "0 bytes")
write("whitespace_only.json", "  \n\t\n", "/", "empty file", "only whitespace")
rng = random.Random(20240601)
write("binary.json", bytes(rng.randrange(256) for _ in range(512)), "/", "binary data",
      "512 random bytes (fixed seed), not text")
write("broken_json_trailing_comma.json", base_text.replace('"target_speed": 9.72', '"target_speed": 9.72,'),
      "/ego", "invalid JSON at line", "a comma after the last member of /ego")
write("broken_json_truncated.json", base_text[: base_text.index('"mass"')], "/ego",
      "invalid JSON at line", "the file ends in the middle of /ego")
write("broken_json_missing_colon.json", base_text.replace('"lane_width": 3.5', '"lane_width" 3.5'),
      "/road/lane_width", "invalid JSON at line", "no colon after a key")
write("broken_json_single_quotes.json", base_text.replace('"name": "bad_input"', "'name': 'bad_input'"),
      "/", "invalid JSON at line", "single-quoted strings")
write("broken_json_comment.json", base_text.replace('"road": {', '// the road\n  "road": {'),
      "/", "invalid JSON at line", "a // comment (JSON has none)")
write("nan_literal.json", base_text.replace('"speed": 9.72', '"speed": NaN'), "/ego/speed",
      "invalid JSON at line", "a bare NaN (not JSON)")
write("invalid_utf8.json", base_text.encode().replace(b'"bad_input"', b'"bad_\xc3\x28input"'),
      "/name", "invalid JSON at line", "an ill-formed UTF-8 sequence inside a string")
write("latin1_description.json",
      text_of(dict(BASE, description="XX")).encode().replace(b'"XX"', b'"caf\xe9"'),
      "/description", "invalid JSON at line", "Latin-1 text (a lone 0xE9 byte) instead of UTF-8")
deep = "[" * 100 + "]" * 100
write("deep_nesting.json", base_text.replace('"simulation": {', '"planner": {"apf": ' + deep + '},\n  "simulation": {'),
      "/planner/apf" + "/0" * 62, "nesting deeper than 64", "100 nested arrays under /planner/apf")
write("number_overflow.json", base_text.replace('"length": 4.8', '"length": 1e400', 1), "/ego/length",
      "number out of range", "1e400 overflows a double")
write("root_is_array.json", "[" + json.dumps(BASE) + "]\n", "/", "must be an object (got array)",
      "the document is an array")
write("duplicate_key.json", base_text.replace('"speed": 9.72,', '"speed": 9.72,\n    "speed": 5.0,'),
      "/ego/speed", "duplicate key 'speed'", "/ego has the key speed twice (nlohmann would keep the last)")
write("duplicate_top_level_key.json", base_text.replace('"name": "bad_input",', '"name": "bad_input",\n  "name": "other",'),
      "/name", "duplicate key 'name'", "the key name twice at the top level")

# ---- the document level
mutated("missing_schema.json", "/", "missing required key 'schema'", "no schema", remover(["schema"]))
mutated("wrong_schema.json", "/schema", 'must be "apfplan.scenario/1"', "schema apfplan.scenario/2",
        setter(["schema"], "apfplan.scenario/2"))
mutated("bad_name_characters.json", "/name", "must be 1-64 characters", "a name with a space and a slash",
        setter(["name"], "my scenario/1"))
mutated("unknown_top_level_key.json", "/obstacle", "unknown key (expected one of schema, name",
        "obstacle for obstacles", setter(["obstacle"], []))
mutated("pointer_escaping.json", "/a~1b~0c", "unknown key", "an unknown key a/b~c: the pointer escapes / and ~",
        setter(["a/b~c"], 1))

# ---- road
mutated("unknown_key_in_segment.json", "/road/segments/0/curvatrue",
        "unknown key (expected one of length, curvature, curvature_end)", "curvatrue for curvature",
        setter(["road", "segments", 0, "curvatrue"], 0.01))
mutated("zero_length_segment.json", "/road/segments/0/length", "must be > 0 m (got 0)", "length 0",
        setter(["road", "segments", 0, "length"], 0.0))
mutated("empty_segments.json", "/road/segments", "at least one segment", "segments []",
        setter(["road", "segments"], []))
mutated("road_too_long.json", "/road/segments", "total length must be <= 100000 m", "two segments of 60 km",
        setter(["road", "segments"], [{"length": 60000.0, "curvature": 0.0}] * 2))
mutated("wrong_type_lane_width.json", "/road/lane_width", 'must be a number (got string "3.5")',
        "lane_width as a string", setter(["road", "lane_width"], "3.5"))
mutated("lanes_not_integer.json", "/road/lanes_left", "must be an integer (got 1.5)", "lanes_left 1.5",
        setter(["road", "lanes_left"], 1.5))
mutated("lane_narrower_than_car.json", "/road/lane_width", "must be wider than the ego",
        "lane_width 1.8 m for a 1.9 m ego", setter(["road", "lane_width"], 1.8))
mutated("curvature_too_high_for_band.json", "/road/segments/0/curvature_end", "regular Frenet frame",
        "a clothoid to curvature 0.25 1/m with the band reaching 5.25 m",
        setter(["road", "segments", 0, "curvature_end"], 0.25))
mutated("origin_too_far.json", "/road/origin/x", "must be <= 1000000 m (got 2000000)", "origin x = 2000 km",
        setter(["road", "origin", "x"], 2e6))

# ---- ego
mutated("unknown_key_in_ego.json", "/ego/spead", "unknown key (expected one of s, l, heading, speed",
        "spead for speed", setter(["ego", "spead"], 9.72))
mutated("missing_ego_width.json", "/ego", "missing required key 'width'", "no ego width",
        remover(["ego", "width"]))
mutated("nan_as_string.json", "/ego/speed", 'must be a number (got string "NaN")', '"NaN" as a string',
        setter(["ego", "speed"], "NaN"))
mutated("infinity_as_string.json", "/ego/mass", 'must be a number (got string "Infinity")',
        '"Infinity" as a string', setter(["ego", "mass"], "Infinity"))
mutated("huge_number.json", "/ego/speed", "must be <= 70 m/s (got 1e+308)", "speed 1e308",
        setter(["ego", "speed"], 1e308))
mutated("bool_as_number.json", "/ego/mass", "must be a number (got true)", "mass true",
        setter(["ego", "mass"], True))
mutated("null_value.json", "/ego/speed", "must be a number (got null)", "speed null",
        setter(["ego", "speed"], None))
mutated("ego_outside_band.json", "/ego/l", "inside the drivable band", "ego l = 5 m, band edge 5.25 m",
        setter(["ego", "l"], 5.0))
mutated("ego_heading_too_large.json", "/ego/heading", "must be < 1.5707963", "ego heading 2 rad",
        setter(["ego", "heading"], 2.0))
mutated("negative_ego_speed.json", "/ego/speed", "must be >= 0 m/s (got -1)", "ego speed -1",
        setter(["ego", "speed"], -1.0))

# ---- obstacles
def add_obstacle(obs):
    def change(doc):
        doc["obstacles"].append(obs)
    return change


def obstacle_with(**fields):
    obs = copy.deepcopy(BASE["obstacles"][0])
    obs.update(fields)
    return obs


mutated("negative_width.json", "/obstacles/0/width", "must be > 0 m (got -1.5)", "obstacle width -1.5",
        setter(["obstacles", 0, "width"], -1.5))
mutated("obstacles_not_array.json", "/obstacles", "must be an array (got object)", "obstacles {}",
        setter(["obstacles"], {}))
mutated("overlapping_start.json", "/obstacles/1", "footprint overlaps the ego at t = 0",
        "an obstacle at s = 12 m, l = 0.5 m beside the ego at s = 10 m",
        add_obstacle(obstacle_with(id="obs_2", s=12.0, l=0.5)))
mutated("duplicate_obstacle_id.json", "/obstacles/1/id", "duplicate id 'obs_1'", "two obstacles obs_1",
        add_obstacle(obstacle_with(s=100.0)))
mutated("empty_id.json", "/obstacles/0/id", "must be 1-64 characters", 'id ""',
        setter(["obstacles", 0, "id"], ""))
mutated("unknown_obstacle_kind.json", "/obstacles/0/kind", "must be one of vehicle | truck", 'kind "car"',
        setter(["obstacles", 0, "kind"], "car"))
mutated("missing_motion.json", "/obstacles/0", "missing required key 'motion'", "no motion",
        remover(["obstacles", 0, "motion"]))
mutated("static_obstacle_with_speed.json", "/obstacles/0/speed", "a static obstacle must have speed 0",
        "motion static with speed 3", setter(["obstacles", 0, "speed"], 3.0))
mutated("lane_follow_without_speed.json", "/obstacles/0", "missing required key 'speed'",
        "motion lane_follow and no speed", setter(["obstacles", 0, "motion"], "lane_follow"))
mutated("obstacle_beyond_road.json", "/obstacles/0/s", "must be <= 200 m (got 500)", "s = 500 m on a 200 m road",
        setter(["obstacles", 0, "s"], 500.0))
mutated("obstacle_offset_singular.json", "/obstacles/0/l", "singular",
        "l = -12 m where the road curves at 0.1 1/m (1 - kappa l <= 0)",
        lambda doc: (setter(["road", "segments"], [{"length": 200.0, "curvature": 0.1}])(doc),
                     setter(["obstacles", 0, "l"], -12.0)(doc)))
mutated("waypoints_missing.json", "/obstacles/0", "missing required key 'waypoints'",
        "motion waypoints without waypoints", setter(["obstacles", 0, "motion"], "waypoints"))
mutated("waypoints_on_static.json", "/obstacles/0/waypoints", "only allowed with motion 'waypoints'",
        "waypoints on a static obstacle", setter(["obstacles", 0, "waypoints"], [[1.0, 60.0, 0.0]]))
mutated("waypoint_times_not_increasing.json", "/obstacles/0/waypoints/1/0", "increase strictly",
        "waypoint times 2 then 2",
        lambda doc: doc["obstacles"][0].update(motion="waypoints", waypoints=[[2.0, 60.0, 0.0], [2.0, 70.0, 1.0]]))
mutated("waypoint_not_triple.json", "/obstacles/0/waypoints/0", "must be an array [t, s, l]",
        "a waypoint [t, s] without l",
        lambda doc: doc["obstacles"][0].update(motion="waypoints", waypoints=[[2.0, 60.0]]))
mutated("control_char_in_key.json", "/obstacles/0/colo r", "unknown key",
        "a key with a newline (escaped in JSON): the message stays on one line",
        setter(["obstacles", 0, "colo\nr"], "red"))

# ---- simulation and planner overrides
mutated("unknown_planner_override.json", "/planner/apf/d00", "unknown parameter 'apf.d00'", "apf.d00",
        setter(["planner"], {"apf": {"d00": 40.0}}))
mutated("unknown_planner_group.json", "/planner/apff", "unknown parameter group", "group apff",
        setter(["planner"], {"apff": {"d0": 40.0}}))
mutated("override_out_of_range.json", "/planner/apf/d0", "must be in [30, 60] m (got 70)", "apf.d0 = 70",
        setter(["planner"], {"apf": {"d0": 70.0}}))
mutated("simulation_in_planner.json", "/planner/simulation", "belong in /simulation",
        "simulation.dt given under /planner", setter(["planner"], {"simulation": {"dt": 0.05}}))
mutated("gap_min_above_gap_max.json", "/planner/safety/gap_min", "must be < safety.gap_max",
        "safety.gap_min 1.3 > gap_max 1.25", setter(["planner"], {"safety": {"gap_min": 1.3}}))
mutated("override_not_a_number.json", "/planner/sampling/ds", 'must be a number (got string "8")',
        "sampling.ds as a string", setter(["planner"], {"sampling": {"ds": "8"}}))
mutated("unknown_simulation_key.json", "/simulation/dtt", "unknown key (expected one of", "dtt for dt",
        setter(["simulation", "dtt"], 0.1))
mutated("simulation_dt_zero.json", "/simulation/dt", "must be in [0.001, 1] s (got 0)", "dt 0",
        setter(["simulation", "dt"], 0.0))
mutated("simulation_tracking_not_a_string.json", "/simulation/tracking",
        "must be one of ideal | kinematic_bicycle | ks2 (got 1)", "tracking 1", setter(["simulation", "tracking"], 1))
mutated("unknown_tracking_choice.json", "/simulation/tracking", "must be one of ideal | kinematic_bicycle | ks2",
        'tracking "teleport"', setter(["simulation", "tracking"], "teleport"))
mutated("seed_not_integer.json", "/simulation/seed", "must be an integer (got 1.5)", "seed 1.5",
        setter(["simulation", "seed"], 1.5))
mutated("duration_shorter_than_dt.json", "/simulation/duration", "must be >= simulation.dt",
        "duration 0.5 s with dt 1 s", setter(["simulation"], {"duration": 0.5, "dt": 1.0}))

# ---- a road given by points, lanes of varying width, recorded trajectories, goals

def point_road(points, **extra):
    def change(doc):
        road = {"reference_points": points, "lanes_left": 1, "lanes_right": 0}
        road.update(extra)
        if "lane_edges" not in road:
            road["lane_width"] = 3.5
        doc["road"] = road
    return change


STRAIGHT = [[0.0, 0.0], [50.0, 0.0], [100.0, 0.0], [200.0, 0.0]]
mutated("point_road_too_few_points.json", "/road/reference_points", "must have at least 2 [x, y] points (got 1)",
        "one reference point", point_road([[0.0, 0.0]]))
mutated("point_road_repeated_point.json", "/road/reference_points/2", "repeats point 1",
        "a reference point twice", point_road([[0.0, 0.0], [50.0, 0.0], [50.0, 0.0], [200.0, 0.0]]))
mutated("point_road_backward_point.json", "/road/reference_points/2", "turns back",
        "a reference point behind the one before", point_road([[0.0, 0.0], [100.0, 0.0], [60.0, 0.5], [200.0, 0.0]]))
mutated("point_road_not_a_pair.json", "/road/reference_points/1", "must be an array [x, y] of two numbers",
        "a reference point of three numbers", point_road([[0.0, 0.0], [50.0, 0.0, 1.0], [200.0, 0.0]]))
write("point_road_overflow.json",
      text_of({**BASE, "road": {"reference_points": [[0.0, 0.0], [12345.678, 0.0], [200.0, 0.0]],
                                "lane_width": 3.5, "lanes_left": 1, "lanes_right": 0}}).replace("12345.678", "1e400"),
      "/road/reference_points/1", "number out of range", "a reference point's x is 1e400 (no double)")
mutated("point_road_and_segments.json", "/road/segments", "give either segments (with origin) or reference_points",
        "both segments and reference_points",
        lambda doc: doc["road"].update({"reference_points": STRAIGHT}))
mutated("point_road_with_origin.json", "/road/origin", "only with segments",
        "reference_points with an origin",
        point_road(STRAIGHT, origin={"x": 0.0, "y": 0.0, "heading": 0.0}))
mutated("point_road_tolerance_zero.json", "/road/reference_tolerance", "must be >= 0.001 m",
        "a point road's reference tolerance of 0 m", point_road(STRAIGHT, reference_tolerance=0.0))
# A quarter circle of radius 8 m under a band reaching 8.75 m (two lanes left): the first
# station where 1 - |kappa| reach < 0.2 lies where the smoothed line starts to bend, nearest
# to the third point.
CORNER = [[0.0, 0.0], [30.0, 0.0]] + [[30.0 + 8.0 * __import__("math").sin(a / 10 * 1.5708),
                                       8.0 - 8.0 * __import__("math").cos(a / 10 * 1.5708)] for a in range(1, 11)] + [[38.0, 40.0]]
mutated("point_road_curvature_too_high.json", "/road/reference_points/2", "curvature too high for the band",
        "a bend of radius 8 m under a band reaching 8.75 m", point_road(CORNER, lanes_left=2, lane_width=3.5))
mutated("lane_edges_wrong_count.json", "/road/lane_edges/0/l", "must be an array of 3 edges",
        "lane edges of one lane for a road of two", point_road(STRAIGHT, lane_edges=[{"s": 0.0, "l": [-1.75, 1.75]}]))
mutated("lane_edges_and_lane_width.json", "/road/lane_width", "give either lane_width or lane_edges",
        "both lane_width and lane_edges",
        lambda doc: doc["road"].update({"lane_edges": [{"s": 0.0, "l": [-1.75, 1.75, 5.25]}]}))
mutated("lane_edges_off_the_line.json", "/road/lane_edges/1/l", "the reference line must lie inside the ego lane",
        "an ego lane that leaves the reference line",
        point_road(STRAIGHT, lane_edges=[{"s": 0.0, "l": [-1.75, 1.75, 5.25]}, {"s": 100.0, "l": [0.5, 3.5, 7.0]}]))
mutated("lane_edges_not_increasing.json", "/road/lane_edges/1/s", "stations must increase strictly",
        "two lane-edge samples at one station",
        point_road(STRAIGHT, lane_edges=[{"s": 50.0, "l": [-1.75, 1.75, 5.25]}, {"s": 50.0, "l": [-1.75, 1.75, 5.25]}]))


def trajectory_obstacle(states, **extra):
    obs = {"id": "rec_1", "kind": "vehicle", "length": 4.5, "width": 1.8, "mass": 1500.0,
           "motion": "trajectory", "trajectory": states}
    obs.update(extra)
    return add_obstacle(obs)


mutated("trajectory_empty.json", "/obstacles/1/trajectory", "at least one [t, x, y, heading, speed] state",
        "a recorded trajectory without states", trajectory_obstacle([]))
mutated("trajectory_time_out_of_order.json", "/obstacles/1/trajectory/2/0", "state times must increase strictly",
        "states at t = 0, 1, 0.5 s",
        trajectory_obstacle([[0.0, 100.0, 3.5, 0.0, 5.0], [1.0, 105.0, 3.5, 0.0, 5.0], [0.5, 110.0, 3.5, 0.0, 5.0]]))
mutated("trajectory_with_s.json", "/obstacles/1/s", "not allowed with motion 'trajectory'",
        "a recorded obstacle that also gives s",
        trajectory_obstacle([[0.0, 100.0, 3.5, 0.0, 5.0]], s=100.0))
mutated("trajectory_on_static.json", "/obstacles/0/trajectory", "only allowed with motion 'trajectory'",
        "states on a static obstacle",
        lambda doc: doc["obstacles"][0].update({"trajectory": [[0.0, 60.0, 0.0, 0.0, 0.0]]}))
mutated("goal_interval_backwards.json", "/goal/time/1", "the interval's end must be >= its start",
        "a goal time interval from 5 to 3 s", setter(["goal"], {"time": [5.0, 3.0]}))
mutated("goal_unknown_key.json", "/goal/position", "unknown key", "goal.position for goal.areas",
        setter(["goal"], {"time": [1.0, 3.0], "position": []}))

with open(os.path.join(HERE, "expected.txt"), "w") as f:
    f.write("# file<TAB>JSON pointer<TAB>substring of the message (written by generate.py)\n")
    for name, pointer, substring, _ in entries:
        f.write(f"{name}\t{pointer}\t{substring}\n")

with open(os.path.join(HERE, "README.md"), "w") as f:
    f.write("""# Bad-input corpus

Every file here breaks one rule of `apfplan.scenario/1` (DESIGN.md "Scenario format"), and
`apfplan validate FILE` must reject it with exit code 2 and exactly one line on stderr,
`FILE: POINTER: message`. `expected.txt` is the machine-readable form of the table below:
`file<TAB>pointer<TAB>substring of the message`. It is checked by
`tests/scenario/bad_inputs_test.cc` (through `load_scenario`) and `tests/cli/validate_test.cc`
(through the `apfplan` binary).

The files are committed; `generate.py` wrote them and rewrites them all (edit it, not the
files). One more case is not committed: a 10 MB file (larger than `kMaxScenarioBytes`),
which the tests write into a temporary directory at run time and expect to be rejected at `/`
with "more than the ... allowed" before it is parsed.

| file | what is wrong | pointer | message contains |
| --- | --- | --- | --- |
""")
    for name, pointer, substring, what in entries:
        f.write(f"| `{name}` | {what} | `{pointer}` | {substring.replace('|', chr(92) + '|')} |\n")
print(len(entries), "files")
