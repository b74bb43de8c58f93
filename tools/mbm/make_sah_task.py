#!/usr/bin/env python3
"""A hand task for the SAH on an imported arm, in a MotionBenchMaker scene.

    make_sah_task.py HANDPLAN PROBLEM.json ROBOT_NAME OUT.json NAME [SEED]

PROBLEM.json is an imported MotionBenchMaker problem (handplan import-moveit,
the arm with its own gripper); its obstacles are kept. The start is the
problem's start arm configuration with an open hand; the goal is the problem's
goal arm configuration (the gripper's grasp pose at an object inside the shelf
or box) with a grasp preshape, moved by the smallest seeded random joint
offsets (radius growing from 0.02 rad) at which the SAH, longer than the
gripper, is free there. Start and goal are checked with `handplan check`.
"""
import json
import math
import os
import random
import subprocess
import sys

DEG = math.pi / 180.0
# The SAH's DOF order (docs/FORMATS.md); thumb_abduction = 15 deg - thumb_rotation / 3 (the PMD map).
OPEN = [30, 5, 5, 5, 0, 5, 5, 0, 5, 5, 0, 5, 5]
PRESHAPE = [60, -5, 10, 10, 0, 30, 20, 0, 30, 20, 0, 30, 20]


def check(handplan, scenario, path):
    with open(path, "w") as f:
        json.dump(scenario, f, indent=1)
    r = subprocess.run([handplan, "check", path, "--json"], capture_output=True, text=True)
    if r.returncode not in (0, 1):
        raise SystemExit("handplan check failed: " + r.stderr)
    return json.loads(r.stdout)


def main():
    handplan, problem, robot, out, name = sys.argv[1:6]
    seed = int(sys.argv[6]) if len(sys.argv) > 6 else 1
    rng = random.Random(seed)
    p = json.load(open(problem))
    scenario = {
        "format": "handplan-scenario/1",
        "name": name,
        "description": "",
        "robot": robot,
        "angles": "rad",
        "obstacles": p["obstacles"],
        "start": {"arm": p["start"]["arm"], "hand": [v * DEG for v in OPEN]},
        "goal": {"arm": p["goal"]["arm"], "hand": [v * DEG for v in PRESHAPE]},
    }
    c = check(handplan, scenario, out)
    if not c["start"]["free"]:
        raise SystemExit("the start with the open hand collides: %s" % c["start"]["contact"])
    goal = list(p["goal"]["arm"])
    here = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    ranges = [d["range"] for d in json.load(open("%s/config/robots/%s.json" % (here, robot)))["dofs"]]
    radius, tries = 0.0, 0
    while not c["goal"]["free"]:
        tries += 1
        if tries % 20 == 0:
            radius += 0.02
        if radius > 0.6:
            raise SystemExit("no free goal within 0.6 rad of the problem's")
        scenario["goal"]["arm"] = [min(max(g + rng.uniform(-radius, radius), r[0]), r[1]) for g, r in zip(goal, ranges)]
        c = check(handplan, scenario, out)
    scenario["description"] = (
        "The SAH on the arm in MotionBenchMaker %s: from the problem's start with an open hand to a grasp preshape "
        "at the problem's goal (the gripper's grasp pose), its arm joints moved by at most %.2f rad so that the longer "
        "hand is free (tools/mbm/make_sah_task.py, seed %d)." % (problem.split("/")[-3] + " " + problem.split("/")[-1][:-5], radius, seed))
    check(handplan, scenario, out)
    print("%s: goal free after %d tries, joint offsets up to %.2f rad" % (out, tries, radius))


if __name__ == "__main__":
    main()
