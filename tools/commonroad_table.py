#!/usr/bin/env python3
"""The table of docs/real-traffic.md from a run folder of the CommonRoad scenarios
(apfplan run ../shared/commonroad/*.xml --out DIR --commonroad-solution):
  tools/commonroad_table.py DIR
prints one Markdown row per scenario and guide, every number read from the runs'
summary.json (nothing typed in)."""

import json
import math
import os
import sys

GUIDES = [("traditional", "traditional"), ("dp", "DP"), ("rrt", "RRT"), ("apf", "improved APF")]


def finite(values):
    return [v for v in values if isinstance(v, (int, float)) and math.isfinite(v)]


def ks2(summary):
    """KS2 feasibility: yes, or no with the first violation (a goal reached by an infeasible
    trajectory has not solved CommonRoad's problem)."""
    f = summary.get("feasibility")
    if f is None:
        return "-"
    if not f["checked"]:
        return "not checked"
    if f["feasible"]:
        return "yes"
    value = f["first_violation_value"]
    shown = "" if value is None else f" {value:.2f} {f['first_violation_unit']}"
    return f"no: {f['first_violation_what']}{shown} at {f['first_violation_t_s']:.1f} s"


def main(run_dir):
    print("| scenario | guide | goal reached | KS2 feasible | least lateral gap [m] | least distance [m] "
          "| collision steps | collision events (at fault) | least TTC [s] "
          "| ok / fallback / stop / emergency [cycles] | plan median [ms] | plan max [ms] |")
    print("|---|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for scenario in sorted(os.listdir(run_dir)):
        for folder, label in GUIDES:
            path = os.path.join(run_dir, scenario, folder, "summary.json")
            if not os.path.exists(path):
                continue
            with open(path) as f:
                s = json.load(f)
            goal = s.get("goal")
            reached = "-" if goal is None else (
                f"yes, at {goal['reached_time_s']:.1f} s" if goal["reached"] else "no")
            gaps = finite(o.get("gap_min_m") for o in s["obstacles"])
            dists = finite(o.get("min_distance_m") for o in s["obstacles"])
            st = s["status"]
            head = f"| {scenario} | {label} | {reached} | {ks2(s)} | "
            print(f"{head}{min(gaps):.2f} | " if gaps else f"{head}- | ", end="")
            print(f"{min(dists):.2f} | " if dists else "- | ", end="")
            safety = s["safety"]
            ttc = safety.get("ttc_min_s")
            print(f"{s['collision_steps']} | {safety['collision_events']} ({safety['at_fault_collisions']}) | "
                  f"{'-' if ttc is None else f'{ttc:.1f}'} | "
                  f"{st['ok']} / {st['fallback']} / {st['stop']} / {st.get('emergency', 0)} | "
                  f"{s['timing']['plan_ms_median']:.2f} | {s['timing']['plan_ms_max']:.2f} |")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "results/commonroad")
