"""The benchmark plots (`handplan bench --plot`, `handplan-ompl-bench
--plot`): each file parses as SVG and names every planner of its table, and
the bench's --view-run page holds the first run. Run by ctest with
/usr/bin/python3 (standard library only). HANDPLAN_CLI names the handplan
command, HANDPLAN_OMPL_BENCH handplan-ompl-bench (empty where it is not
built), HANDPLAN_SOURCE_DIR the source tree.
"""
import json
import os
import subprocess
import tempfile
import unittest
import xml.etree.ElementTree as ET

SOURCE = os.environ["HANDPLAN_SOURCE_DIR"]
SCENARIO1 = os.path.join(SOURCE, "config/scenarios/iros09-scenario1.json")
SCENARIO2 = os.path.join(SOURCE, "config/scenarios/iros09-scenario2.json")
SVG = "{http://www.w3.org/2000/svg}"


def texts(root):
    return [t.text or "" for t in root.iter(SVG + "text")]


class Plots(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.tmp.cleanup()

    def check_plot(self, path, rows):
        root = ET.parse(path).getroot()
        self.assertEqual(root.tag, SVG + "svg")
        labels = texts(root)
        for row in rows:
            series = row["planner"] + (f" ({row['mode']})" if row.get("mode") else "")
            self.assertIn(series, labels, f"{path}: no legend entry for {series}")
            self.assertIn(row["scenario"], labels)
        groups = [g for g in root.iter(SVG + "g") if g.get("class") == "series"]
        # One mark per row in each of the two panels.
        self.assertEqual(len(groups), 2 * len(rows))
        return root

    def test_handplan_bench_plot_and_view_run(self):
        plot = os.path.join(self.tmp.name, "bench.svg")
        page = os.path.join(self.tmp.name, "bench.html")
        out = subprocess.run([os.environ["HANDPLAN_CLI"], "bench", SCENARIO1, SCENARIO2, "--planners", "rrtc,pmd,prm",
                              "--runs", "2", "--json", "--plot", plot, "--view-run", page],
                             capture_output=True, text=True)
        self.assertEqual(out.returncode, 0, out.stderr)
        rows = json.loads(out.stdout)
        self.assertEqual(len(rows), 6)
        self.check_plot(plot, rows)
        with open(page, encoding="utf-8") as f:
            html = f.read()
        data = json.loads(html.split('id="handplan-view-data">', 1)[1].split("</script>", 1)[0])
        self.assertEqual(data["run"]["planner"], "rrtc")
        self.assertEqual(data["run"]["seed"], 1)
        self.assertEqual(data["scenario"]["name"], "iros09-scenario1")

    @unittest.skipUnless(os.environ.get("HANDPLAN_OMPL_BENCH"), "handplan-ompl-bench is not built (no libompl-dev)")
    def test_ompl_bench_plot(self):
        plot = os.path.join(self.tmp.name, "ompl.svg")
        page = os.path.join(self.tmp.name, "ompl.html")
        out = subprocess.run([os.environ["HANDPLAN_OMPL_BENCH"], SCENARIO1, "--planners", "ompl-rrtconnect,pmd",
                              "--runs", "2", "--time-limit", "5", "--json", "--plot", plot, "--view-run", page,
                              "--log", os.path.join(self.tmp.name, "b.log"), "--csv", os.path.join(self.tmp.name, "b.csv")],
                             capture_output=True, text=True)
        self.assertEqual(out.returncode, 0, out.stderr)
        rows = json.loads(out.stdout)
        self.assertEqual({r["planner"] for r in rows}, {"ompl-rrtconnect", "pmd"})
        self.check_plot(plot, rows)
        with open(page, encoding="utf-8") as f:
            self.assertIn('"planner":"pmd"', f.read())


if __name__ == "__main__":
    unittest.main()
