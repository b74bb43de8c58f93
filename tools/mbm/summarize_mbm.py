#!/usr/bin/env python3
"""Per-set table of a MotionBenchMaker run (tools/mbm/run_mbm.sh's output folder).

Rows per set and planner: problems, start or goal in collision, solved, paths
valid at 1/1024 rad (handplan validate), median and p95 planning time of the
solved problems (microseconds), median collision checks; VAMP's figures for the
Panda sets (the shared data README) beside them.
"""
import csv
import glob
import json
import os
import statistics
import sys

# VAMP's RRT-Connect on this machine class (shared data README): median / p95 us, planning only.
# The vamp-rrtc rows are VAMP measured in the same run (tools/vamp), when it was built.
VAMP = {"box_panda": (113, 297), "bookshelf_small_panda": (55, 831), "table_pick_panda": (48, 96)}


def quantile(values, q):
    if not values:
        return float("nan")
    v = sorted(values)
    pos = q * (len(v) - 1)
    lo = int(pos)
    hi = min(lo + 1, len(v) - 1)
    return v[lo] + (pos - lo) * (v[hi] - v[lo])


def valid_file(path):
    if not os.path.exists(path):
        return None
    with open(path) as f:
        text = f.read()
    return "validate_exit 0" in text


def summarize(out, sets):
    rows = []
    for s in sets:
        robot, name = s.split("/", 1)
        d = os.path.join(out, robot, name)
        problems = sorted(glob.glob(os.path.join(d, "problems", "problem*.json")))
        ids = [os.path.basename(p)[len("problem"):-len(".json")] for p in problems]
        vamp = {}
        vcsv = os.path.join(d, "vamp", "vamp.csv")
        if os.path.exists(vcsv):
            with open(vcsv) as f:
                for line in f:
                    p = line.strip().split(",")
                    vamp[p[0][len("problem"):]] = p
        for variant in ("rrtc-nosmooth", "rrtc", "prm", "ompl-rrtconnect-nosimplify", "ompl-rrtconnect", "vamp-rrtc",
                        "vamp-rrtc-simplified"):
            times, checks = [], []
            solved = valid = colliding = 0
            invalid = []
            if variant.startswith("vamp") and not vamp:
                continue
            seen = False
            for i in ids:
                if variant.startswith("vamp"):
                    seen = seen or i in vamp
                    if i not in vamp or vamp[i][1] != "1":
                        continue
                    solved += 1
                    t = float(vamp[i][2]) + (float(vamp[i][3]) if variant.endswith("simplified") else 0.0)
                    times.append(t)
                    suffix = ".vamp-simplified.json.valid" if variant.endswith("simplified") else ".vamp.json.valid"
                    ok = valid_file(os.path.join(d, "vamp", "problem%s%s" % (i, suffix)))
                elif variant.startswith("ompl"):
                    c = os.path.join(d, "ompl", "problem%s.csv" % i)
                    if not os.path.exists(c):
                        continue
                    seen = True
                    with open(c) as f:
                        rec = next(csv.DictReader(f), None)
                    if rec is None:
                        continue
                    if "collision" in rec["status"] or "invalid" in rec["status"].lower():
                        colliding += 1
                        continue
                    if rec["solved"] != "1":
                        continue
                    solved += 1
                    t = float(rec["time_us"])
                    if variant.endswith("nosimplify") and rec["simplify_us"]:
                        t -= float(rec["simplify_us"])
                    times.append(t)
                    checks.append(float(rec["checks"]))
                    ok = valid_file(os.path.join(d, "ompl", "problem%s-ompl-rrtconnect-1.json.valid" % i))
                else:
                    r = os.path.join(d, "results", "problem%s.%s.json" % (i, variant))
                    if not os.path.exists(r):
                        continue
                    seen = True
                    with open(r) as f:
                        res = json.load(f)
                    if res["status"] in ("start_in_collision", "goal_in_collision"):
                        colliding += 1
                        continue
                    if not res["solved"]:
                        continue
                    solved += 1
                    times.append(res["time_us"])
                    checks.append(res["collision_checks"])
                    ok = valid_file(r + ".valid")
                if ok:
                    valid += 1
                else:
                    invalid.append(i)
            if not seen:
                continue  # this planner was not run on the set
            rows.append({"set": name, "planner": variant, "problems": len(ids), "start_goal_colliding": colliding,
                         "solved": solved, "valid": valid, "invalid_problems": invalid,
                         "median_us": quantile(times, 0.5), "p95_us": quantile(times, 0.95),
                         "median_checks": quantile(checks, 0.5)})
    return rows


def write_markdown(path, rows, note):
    """The table docs/BENCHMARKS.md links to (docs/figures/mbm.md)."""
    with open(path, "w") as f:
        f.write(note + "\n\n| set | planner | problems | start/goal in collision | solved | valid at 1/1024 rad"
                " | median us | p95 us | median checks |\n|---|---|---:|---:|---:|---:|---:|---:|---:|\n")
        for r in rows:
            cells = ["" if v != v else "%.0f" % v for v in (r["median_us"], r["p95_us"], r["median_checks"])]  # NaN: none
            f.write("| %s | %s | %d | %d | %d | %d | %s |\n" % (
                r["set"], r["planner"], r["problems"], r["start_goal_colliding"], r["solved"], r["valid"],
                " | ".join(cells)))


def main():
    # summarize_mbm.py OUT_DIR SET... [--markdown FILE --note TEXT]
    args = sys.argv[1:]
    markdown = note = None
    if "--markdown" in args:
        i = args.index("--markdown")
        markdown = args[i + 1]
        del args[i:i + 2]
    if "--note" in args:
        i = args.index("--note")
        note = args[i + 1]
        del args[i:i + 2]
    out = args[0]
    sets = args[1:]
    rows = summarize(out, sets)
    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump(rows, f, indent=1)
    if markdown:
        write_markdown(markdown, rows, note or "")
    print("%-24s %-27s %5s %5s %7s %6s %10s %10s %9s  %s" % ("set", "planner", "probs", "s/g x", "solved", "valid",
                                                         "median us", "p95 us", "checks", "VAMP median/p95 us"))
    for r in rows:
        vamp = VAMP.get(r["set"])
        note = "%d / %d" % vamp if vamp and r["planner"] in ("rrtc-nosmooth", "vamp-rrtc") else ""
        print("%-24s %-27s %5d %5d %7d %6d %10.0f %10.0f %9.0f  %s" % (r["set"], r["planner"], r["problems"],
              r["start_goal_colliding"], r["solved"], r["valid"], r["median_us"], r["p95_us"], r["median_checks"], note))
        if r["invalid_problems"]:
            print("    invalid at 1/1024 rad: problems " + ", ".join(r["invalid_problems"]))


if __name__ == "__main__":
    main()
