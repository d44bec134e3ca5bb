"""tools/fit/presence_weights.py on synthetic frames.csv files whose answer is known."""
import csv
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "presence_weights.py")
CUES = ["contrast", "texture", "pheromone", "overlap", "bottom", "agreement", "interior", "learned",
        "similarity", "vegetation", "greener_flanks"]


class PresenceWeights(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.rng = np.random.default_rng(7)

    def tearDown(self):
        self.dir.cleanup()

    def frame(self, view, index, trail, learned):
        # A trail is less green and less like its flanks than an empty view; the interior's
        # evidence is higher on the empty views, which the sign rule must not turn into a
        # negative weight.
        cues = {c: self.rng.normal() for c in CUES}
        cues["vegetation"] = self.rng.uniform(0.0, 0.3) if trail else self.rng.uniform(0.4, 1.0)
        cues["similarity"] = self.rng.uniform(0.1, 0.6) if trail else self.rng.uniform(0.4, 0.9)
        cues["interior"] = self.rng.uniform(1, 3) if trail else self.rng.uniform(2, 5)
        cues["learned"] = 1.0 if learned else 0.0
        row = {"sequence": view, "frame": index, "method": "adaptive", "run": 0,
               "counted": 1 if trail else 0}
        row.update({"cue_" + c: f"{v:.4f}" for c, v in cues.items()})
        return row

    def write(self, name, rows):
        path = os.path.join(self.dir.name, name)
        with open(path, "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=list(rows[0]))
            writer.writeheader()
            writer.writerows(rows)
        return path

    def files(self, cut_learned=True):
        sway = [self.frame(f"sway/iid{v:06d}", i, True, i >= 3) for v in range(0, 200, 5)
                for i in range(12)]
        sway += [self.frame("no-trail/iid000070", i, False, False) for i in range(12)]
        runs = [self.frame(f"run{r:03d}", i, True, i >= 1) for r in range(20) for i in range(5)]
        empty = [self.frame(f"iid{v:06d}", i, False, False) for v in (69, 70, 341, 500, 501)
                 for i in range(6)]
        cut = [self.frame(f"iid{v:06d}", i, 30 > i or i >= 60, cut_learned)
               for v in range(0, 100, 10) for i in range(90)]
        return [self.write(n, r) for n, r in
                (("sway.csv", sway), ("runs.csv", runs), ("empty.csv", empty), ("cut.csv", cut))]

    def run_script(self, *args):
        return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)

    def test_the_weights_separate_the_frames_with_the_signs_they_must_have(self):
        result = self.run_script(*self.files(), "--bias-shift", "0.5")
        self.assertEqual(result.returncode, 0, result.stderr)
        weights = {}
        for line in result.stdout.splitlines():
            if line.startswith("  presence_"):
                key, value = line.strip().split(": ")
                weights[key[len("presence_"):]] = float(value)
        self.assertEqual(set(weights), {"bias"} | set(CUES) - {"overlap"}, result.stdout)
        self.assertLess(weights["vegetation"], -1, result.stdout)
        self.assertLess(weights["similarity"], -1, result.stdout)
        self.assertEqual(weights["interior"], 0, result.stdout)  # would be negative unconstrained
        # 3 frames of 69, 70 and 341: 500 and 501 are left out.
        self.assertIn("# empty, cold start: 9 frames", result.stdout)

    def test_a_group_without_frames_is_an_error(self):
        result = self.run_script(*self.files(cut_learned=False))
        self.assertNotEqual(result.returncode, 0)
        self.assertIn("no frames for the group 'empty, learned'", result.stderr)

    def test_a_file_without_the_adaptive_method_is_an_error(self):
        files = self.files()
        with open(files[1], newline="") as f:
            rows = [dict(r, method="constant") for r in csv.DictReader(f)]
        self.write("runs.csv", rows)
        result = self.run_script(*files)
        self.assertNotEqual(result.returncode, 0)
        self.assertIn("no frames of the adaptive method", result.stderr)


if __name__ == "__main__":
    unittest.main()
