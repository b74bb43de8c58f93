"""The Python module's tests (docs/PYTHON.md), run by ctest with Debian's
/usr/bin/python3 and PYTHONPATH=build/python:

  a plan from Python equals the CLI's `handplan plan --json` plan for the same
  scenario, planner and seed, waypoint for waypoint, bit for bit; errors raise
  the exception of their kind with the message the CLI prints; scenes built in
  Python load through the same loader as files.

HANDPLAN_CLI names the handplan command, HANDPLAN_SOURCE_DIR the source tree.
"""
import json
import os
import subprocess
import tempfile
import unittest

import numpy as np

import handplan

CLI = os.environ["HANDPLAN_CLI"]
SOURCE = os.environ["HANDPLAN_SOURCE_DIR"]
SCENARIO1 = os.path.join(SOURCE, "config/scenarios/iros09-scenario1.json")
SCENARIO2 = os.path.join(SOURCE, "config/scenarios/iros09-scenario2.json")


def cli(*args):
    return subprocess.run([CLI, *args], capture_output=True, text=True)


def without_time(doc):
    return {k: v for k, v in doc.items() if k != "time_us"}


class Scratch(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.tmp.cleanup()

    def write(self, name, doc):
        path = os.path.join(self.tmp.name, name)
        with open(path, "w") as f:
            json.dump(doc, f)
        return path

    def scenario_doc(self, path=SCENARIO1):
        with open(path) as f:
            return json.load(f)


class PlanLikeTheCli(Scratch):
    def test_every_planner_and_seeds_match_the_cli_bit_for_bit(self):
        self.assertTrue({"pmd", "prm", "rrtc"} <= set(handplan.planners()))
        cases = 0
        for path in (SCENARIO1, SCENARIO2):
            scenario = handplan.load_scenario(path)
            for planner in handplan.planners():
                for seed in (1, 7):
                    with self.subTest(scenario=scenario.name, planner=planner, seed=seed):
                        out = cli("plan", path, "--planner", planner, "--seed", str(seed), "--json")
                        self.assertEqual(out.returncode, 0, out.stderr)
                        expected = json.loads(out.stdout)
                        plan = scenario.plan(planner, seed=seed)
                        written = np.array([wp["arm"] + wp["hand"] for wp in expected["path"]])
                        self.assertEqual(plan.path_as_written.shape, written.shape)
                        # Exact equality: the same doubles, not merely close ones.
                        self.assertTrue(np.array_equal(plan.path_as_written, written))
                        self.assertEqual(without_time(json.loads(plan.result_json())), without_time(expected))
                        self.assertEqual(plan.collision_checks, expected["collision_checks"])
                        self.assertEqual(plan.solved, expected["solved"])
                        cases += 1
        self.assertGreaterEqual(cases, 12)

    def test_the_path_is_joint_values_from_start_to_goal(self):
        scenario = handplan.load_scenario(SCENARIO2)
        plan = scenario.plan("pmd", seed=3)
        self.assertTrue(plan.solved)
        self.assertEqual(plan.path.dtype, np.float64)
        self.assertEqual(plan.path.shape[1], len(scenario.dof_names))
        self.assertTrue(np.array_equal(plan.path[0], scenario.start))
        self.assertTrue(np.array_equal(plan.path[-1], scenario.goal))
        # The written path is the same in the scenario's unit (degrees here).
        self.assertTrue(np.allclose(np.deg2rad(plan.path_as_written), plan.path, atol=1e-12))
        self.assertTrue(scenario.validate(plan.path).valid)

    def test_seed_and_mode_are_deterministic_and_override_the_planner_block(self):
        scenario = handplan.load_scenario(SCENARIO1)
        a, b = scenario.plan("rrtc", seed=5), scenario.plan("rrtc", seed=5)
        self.assertTrue(np.array_equal(a.path, b.path))
        self.assertEqual(scenario.plan("pmd").seed, scenario.seed)
        self.assertEqual(scenario.plan("pmd", mode="paper").mode, "paper")
        unsmoothed = scenario.plan("pmd", seed=2, smoothing=False)
        out = cli("plan", SCENARIO1, "--planner", "pmd", "--seed", "2", "--no-smoothing", "--json")
        self.assertEqual(without_time(json.loads(unsmoothed.result_json())), without_time(json.loads(out.stdout)))


class Errors(Scratch):
    def test_a_bad_file_raises_load_error_with_the_cli_message(self):
        doc = self.scenario_doc()
        doc["obstacles"][0]["colour"] = "red"
        path = self.write("bad.json", doc)
        out = cli("check", path)
        self.assertEqual(out.returncode, 2)
        with self.assertRaises(handplan.LoadError) as e:
            handplan.load_scenario(path)
        self.assertEqual("handplan check: " + str(e.exception), out.stderr.strip())
        self.assertIn("colour", str(e.exception))
        self.assertTrue(issubclass(handplan.LoadError, handplan.Error))

    def test_planner_statuses_raise_with_the_cli_message(self):
        cases = {
            "start_in_collision": (lambda d: d["start"].update(arm=[0, 0, -90]), handplan.PlannerError, 2),
            "out_of_range": (lambda d: d["goal"]["hand"].__setitem__(5, 80.0), handplan.PlannerError, 2),
            "capacity_exhausted": (lambda d: d.setdefault("planner", {}).update(max_nodes=20), handplan.CapacityError, 3),
        }
        for status, (edit, error, code) in cases.items():
            with self.subTest(status=status):
                doc = self.scenario_doc()
                edit(doc)
                path = self.write(status + ".json", doc)
                out = cli("plan", path, "--planner", "pmd", "--seed", "1")
                self.assertEqual(out.returncode, code)
                scenario = handplan.load_scenario(path)
                with self.assertRaises(error) as e:
                    scenario.plan("pmd", seed=1)
                self.assertIn(status, str(e.exception))
                self.assertEqual("handplan plan: " + str(e.exception), out.stderr.strip().splitlines()[0])
        self.assertTrue(issubclass(handplan.CapacityError, handplan.PlannerError))

    def test_bad_arguments_raise_value_error(self):
        scenario = handplan.load_scenario(SCENARIO1)
        with self.assertRaisesRegex(ValueError, "expected one of pmd"):
            scenario.plan("no-such-planner")
        with self.assertRaisesRegex(ValueError, "non-negative"):
            scenario.plan("pmd", seed=-1)
        with self.assertRaisesRegex(ValueError, "16 joint values"):
            scenario.check(np.zeros(3))
        with self.assertRaisesRegex(ValueError, r"shape \(waypoints, 16\)"):
            scenario.validate(np.zeros((2, 3)))
        with self.assertRaises(handplan.ViewError):
            scenario.write_view(os.path.join(self.tmp.name, "v.html"), three_dir=self.tmp.name)


class ScenesFromPython(Scratch):
    def test_a_scene_built_in_python_plans_like_its_file(self):
        doc = self.scenario_doc()
        built = handplan.make_scenario(robot=handplan.load_robot("sah_arm3"), obstacles=doc["obstacles"],
                                       start=doc["start"], goal=doc["goal"], angles=doc["angles"],
                                       name=doc["name"], planner=doc.get("planner"))
        loaded = handplan.load_scenario(SCENARIO1)
        self.assertEqual(built.obstacles, loaded.obstacles)
        a, b = built.plan("pmd", seed=4), loaded.plan("pmd", seed=4)
        self.assertTrue(np.array_equal(a.path, b.path))

    def test_checks_report_the_verdict_and_the_pair(self):
        robot = handplan.load_robot("sah_arm3")
        self.assertEqual(robot.dof_count, 16)
        doc = self.scenario_doc()
        far = {"name": "far_post", "type": "box", "xyz": [-1.0, 1.0, 0.3], "size": [0.05, 0.05, 0.6]}
        block = {"name": "block_on_base", "type": "sphere", "xyz": [0.0, 0.0, 0.05], "radius": 0.2}
        clear = handplan.make_scenario("sah_arm3", [far], doc["start"], doc["goal"])
        blocked = handplan.make_scenario("sah_arm3", [far, block], doc["start"], doc["goal"])
        free = clear.check(clear.start)
        self.assertTrue(free.free)
        self.assertIsNone(free.contact)
        hit = blocked.check(blocked.start)
        self.assertFalse(hit.free)
        self.assertEqual(hit.contact["kind"], "scene")
        self.assertEqual(hit.contact["b"], "block_on_base")
        self.assertTrue(all(robot.lower <= clear.start) and all(clear.start <= robot.upper))
        with self.assertRaisesRegex(handplan.LoadError, r"obstacles\[0\]"):
            handplan.make_scenario("sah_arm3", [{"name": "x", "type": "cone", "xyz": [0, 0, 0]}], doc["start"], doc["goal"])

    def test_validate_and_view_a_rejected_path(self):
        scenario = handplan.load_scenario(SCENARIO1)
        straight = np.array([scenario.start, scenario.goal])
        v = scenario.validate(straight)
        self.assertFalse(v.valid)
        self.assertEqual(v.segment, 0)
        self.assertEqual(v.contact["b"], "thin_bar")
        # handplan validate says the same of the same path.
        doc = json.loads(cli("plan", SCENARIO1, "--json").stdout)
        doc["path"] = [doc["path"][0], doc["path"][-1]]
        out = cli("validate", SCENARIO1, self.write("straight.json", doc))
        self.assertEqual(out.returncode, 1)
        self.assertIn(v.reason, out.stderr)
        page = os.path.join(self.tmp.name, "straight.html")
        scenario.write_view(page, straight)
        with open(page, encoding="utf-8") as f:
            html = f.read()
        data = html.split('<script type="application/json" id="handplan-view-data">', 1)[1].split("</script>", 1)[0]
        view = json.loads(data)
        self.assertFalse(view["validation"]["valid"])
        self.assertEqual(view["validation"]["contact"]["b_name"], "thin_bar")


if __name__ == "__main__":
    unittest.main()
