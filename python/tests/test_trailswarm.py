"""Tests of the Python module: config round trips, detection, result arrays, evaluation.

Run by ctest (python_bindings) with PYTHONPATH at the built module and TRAILSWARM_CLI at the
built command line tool.
"""
import json
import os
import re
import subprocess
import sys
import tempfile
import unittest

import numpy as np

import trailswarm


class ConfigTest(unittest.TestCase):
    def test_defaults_dump_and_load_round_trip(self):
        config = trailswarm.Config()
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "c.yaml")
            with open(path, "w") as f:
                f.write(config.dump())
            self.assertEqual(trailswarm.Config.load(path), config)
            self.assertEqual(trailswarm.Config(path), config)

    def test_dict_nested_dotted_and_to_dict(self):
        config = trailswarm.Config({"swarm": {"rounds": 7}, "field.steps": 3,
                                    "motion": {"enabled": False}, "model": "base"})
        d = config.to_dict()
        self.assertEqual(d["swarm"]["rounds"], 7)
        self.assertEqual(d["field"]["steps"], 3)
        self.assertIs(d["motion"]["enabled"], False)
        self.assertEqual(d["model"], "base")
        self.assertEqual(d["conspicuity"]["centre_levels"], [2, 3])
        self.assertEqual(trailswarm.Config(d), config)
        self.assertNotEqual(config, trailswarm.Config())

    def test_parse_yaml_text(self):
        config = trailswarm.Config.parse("seed: 42\n")
        self.assertEqual(config.to_dict()["seed"], 42)

    def test_errors_name_the_key(self):
        with self.assertRaisesRegex(trailswarm.ConfigError, "swarm.roundz"):
            trailswarm.Config({"swarm": {"roundz": 3}})
        with self.assertRaisesRegex(ValueError, "swarm.rounds"):
            trailswarm.Config({"swarm.rounds": -3})
        with self.assertRaises(TypeError):
            trailswarm.Config(3)


class VersionTest(unittest.TestCase):
    def test_version_is_the_command_lines(self):
        self.assertRegex(trailswarm.__version__, r"^\d+\.\d+\.\d+(\+g[0-9a-f]{12})?$")
        out = subprocess.run([os.environ["TRAILSWARM_CLI"], "--version"], check=True,
                             capture_output=True, text=True).stdout
        self.assertEqual(out, f"trailswarm {trailswarm.__version__}\n")


class DetectorTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.sequence = trailswarm.DemoSequence(frames=30)

    def test_demo_sequence(self):
        self.assertEqual(len(self.sequence), 30)
        frame, trail = self.sequence[0]
        self.assertEqual(frame.shape, (480, 640, 3))
        self.assertEqual(frame.dtype, np.uint8)
        self.assertEqual(trail.shape, (480, 640))
        self.assertGreater(np.count_nonzero(trail), 0)
        with self.assertRaises(IndexError):
            self.sequence[30]

    def test_process_returns_result_and_maps(self):
        detector = trailswarm.Detector({"seed": 3})
        for i in range(25):
            result = detector.process(self.sequence[i][0])
        self.assertEqual(result.frame_index, 24)
        self.assertTrue(result.found)
        self.assertEqual(result.mask.shape, (480, 640))
        self.assertEqual(result.mask.dtype, np.uint8)
        self.assertEqual(result.mask_map.shape, (120, 160))
        blob = np.argwhere(result.mask > 0)
        cy, cx = blob.mean(axis=0)
        self.assertAlmostEqual(result.centroid[0], cx, delta=3)
        self.assertAlmostEqual(result.centroid[1], cy, delta=3)
        self.assertAlmostEqual(result.area, len(blob), delta=0.05 * len(blob))
        self.assertLess(abs(result.orientation_deg), 90.01)
        self.assertEqual(result.homography.shape, (3, 3))
        self.assertEqual(set(result.maps), {
            "conspicuity_intensity", "conspicuity_colour", "backprojection",
            "pheromone_intensity", "pheromone_colour", "saliency", "field", "trail_evidence"})
        evidence = result.maps["trail_evidence"]
        self.assertEqual(evidence.dtype, np.float32)
        self.assertEqual(evidence.shape, (120, 160))
        self.assertLess(evidence.min(), 0)  # signed: trail against background
        self.assertGreater(evidence.max(), 0)
        field = result.maps["field"]
        self.assertEqual(field.dtype, np.float32)
        self.assertEqual(field.shape, (120, 160))
        self.assertAlmostEqual(float(field.max()), result.max_activation, places=5)
        self.assertGreater(result.times["total"], 0)
        self.assertEqual(set(result.times), {"conspicuity", "appearance", "motion", "swarm",
                                             "field", "output", "trail", "learning", "total"})
        self.assertGreater(result.times["trail"], 0)
        self.assertEqual(result.region.shape, (480, 640))
        self.assertEqual(result.region_map.shape, (120, 160))
        self.assertFalse(np.any((result.mask > 0) & (result.region == 0)))  # region holds the blob
        self.assertAlmostEqual(result.region_area, np.count_nonzero(result.region),
                               delta=0.05 * np.count_nonzero(result.region))
        self.assertIsInstance(result.heading_deg, float)
        self.assertLess(abs(result.heading_deg), 90)
        self.assertGreaterEqual(result.confidence, 0)
        self.assertLessEqual(result.confidence, 1)

    def assert_outline_valid(self, result):
        """The outline is what TrailOutline promises (one point per map row from the bottom,
        inside the frame, left <= centre <= right; none without a trail)."""
        trail = result.trail
        for points in (trail.centre, trail.left, trail.right):
            self.assertEqual(points.dtype, np.float32)
            self.assertEqual(points.shape, (len(trail.centre), 2))
        for points in (trail.median_left, trail.median_right):  # a two-track trail's, or none
            self.assertEqual(points.dtype, np.float32)
            self.assertIn(points.shape, ((0, 2), (len(trail.centre), 2)))
        self.assertEqual(trail.median_left.shape, trail.median_right.shape)
        self.assertAlmostEqual(result.confidence, trail.probability * trail.answer_probability,
                               places=6)
        if not trail.present:
            self.assertEqual(len(trail.centre), 0)
            self.assertEqual(trail.curvature, 0)
            self.assertFalse(result.found)
            self.assertEqual(np.count_nonzero(result.region), 0)
            return
        self.assertGreater(len(trail.centre), 0)
        height, width = result.mask.shape
        row_height = height / result.mask_map.shape[0]
        self.assertAlmostEqual(trail.centre[0, 1], height - 0.5 * row_height - 0.5, places=3)
        np.testing.assert_allclose(np.diff(trail.centre[:, 1]), -row_height, atol=1e-3)
        np.testing.assert_array_equal(trail.left[:, 1], trail.centre[:, 1])
        np.testing.assert_array_equal(trail.right[:, 1], trail.centre[:, 1])
        self.assertTrue(np.all(trail.left[:, 0] <= trail.centre[:, 0]))
        self.assertTrue(np.all(trail.centre[:, 0] <= trail.right[:, 0]))
        if len(trail.median_left):
            self.assertTrue(np.all(trail.left[:, 0] <= trail.median_left[:, 0]))
            self.assertTrue(np.all(trail.median_left[:, 0] <= trail.median_right[:, 0]))
            self.assertTrue(np.all(trail.median_right[:, 0] <= trail.right[:, 0]))
        self.assertGreaterEqual(trail.left[:, 0].min(), -0.5)  # pixel centres: -0.5 .. W - 0.5
        self.assertLessEqual(trail.right[:, 0].max(), width - 0.5)
        self.assertGreaterEqual(trail.centre[:, 1].min(), -0.5)

    def test_trail_outline(self):
        detector = trailswarm.Detector()
        present = 0
        for i in range(25):
            result = detector.process(self.sequence[i][0])
            with self.subTest(frame=i):
                self.assert_outline_valid(result)
            present += result.trail.present
        self.assertGreater(present, 0)
        self.assertIsInstance(result.trail.curvature, float)
        self.assertRegex(repr(result.trail), r"<trailswarm.TrailOutline (present|absent), "
                                             r"probability [0-9.]+, \d+ rows>")

    def test_no_trail_no_outline(self):
        never_present = trailswarm.Detector({"trail.presence_threshold": 1.0})
        for i in range(5):
            result = never_present.process(self.sequence[i][0])
            self.assertFalse(result.trail.present)
            self.assert_outline_valid(result)
        without_model = trailswarm.Detector({"trail.enabled": False})
        result = without_model.process(self.sequence[0][0])
        self.assertFalse(result.trail.present)
        self.assertEqual(result.trail.centre.shape, (0, 2))
        self.assertIsNone(result.maps["trail_evidence"])

    def test_trail_equals_the_command_line_json_lines(self):
        frames = 12
        with tempfile.TemporaryDirectory() as tmp:
            jsonl = os.path.join(tmp, "f.jsonl")
            subprocess.run([os.environ["TRAILSWARM_CLI"], "demo", "--frames", str(frames),
                            "--no-video", "--out", tmp, "--force", "--jsonl", jsonl],
                           check=True, capture_output=True)
            with open(jsonl) as f:
                lines = [json.loads(line) for line in f]
        self.assertEqual(len(lines), frames)
        detector = trailswarm.Detector()
        for i, line in enumerate(lines):
            trail = detector.process(self.sequence[i][0]).trail
            with self.subTest(frame=i):
                self.assertEqual(line["trail"]["present"], trail.present)
                self.assertAlmostEqual(line["trail"]["probability"], trail.probability, delta=5e-5)
                for side in ("centre", "left", "right"):
                    np.testing.assert_allclose(
                        np.array(line["trail"][side], np.float32).reshape(-1, 2),
                        getattr(trail, side), atol=5e-4)

    def test_same_seed_same_results_and_reset(self):
        a, b = trailswarm.Detector(), trailswarm.Detector(trailswarm.Config())
        frames = [self.sequence[i][0] for i in range(5)]
        first = [a.process(f) for f in frames]
        second = [b.process(f) for f in frames]
        for x, y in zip(first, second):
            self.assertEqual(x.centroid, y.centroid)
            np.testing.assert_array_equal(x.maps["field"], y.maps["field"])
        a.reset()
        again = a.process(frames[0])
        self.assertEqual(again.frame_index, 0)
        np.testing.assert_array_equal(again.mask, first[0].mask)

    def test_masks_only_when_asked(self):
        # output.masks: input (the default) gives every mask, map those at map size, none none;
        # the rest of the result is the same.
        detectors = {m: trailswarm.Detector({"seed": 3, "output": {"masks": m}})
                     for m in ("input", "map", "none")}
        for i in range(25):
            results = {m: d.process(self.sequence[i][0]) for m, d in detectors.items()}
        asked, map_only, none = results["input"], results["map"], results["none"]
        self.assertTrue(asked.found)
        self.assertEqual(asked.mask.shape, (480, 640))
        self.assertIsNone(map_only.mask)
        self.assertIsNone(map_only.region)
        np.testing.assert_array_equal(map_only.mask_map, asked.mask_map)
        np.testing.assert_array_equal(map_only.region_map, asked.region_map)
        for name in ("mask", "mask_map", "region", "region_map"):
            self.assertIsNone(getattr(none, name), name)
        for other in (map_only, none):
            self.assertEqual(other.centroid, asked.centroid)
            self.assertEqual(other.heading_deg, asked.heading_deg)
            self.assertEqual(other.confidence, asked.confidence)
            self.assertEqual(other.region_area, asked.region_area)
            np.testing.assert_array_equal(other.trail.centre, asked.trail.centre)

    def test_non_contiguous_and_read_only_frames(self):
        frame = self.sequence[0][0]
        wide = np.zeros((480, 1280, 3), np.uint8)
        wide[:, ::2] = frame
        read_only = frame.copy()
        read_only.flags.writeable = False
        r1 = trailswarm.Detector().process(wide[:, ::2])
        r2 = trailswarm.Detector().process(read_only)
        np.testing.assert_array_equal(r1.maps["conspicuity_colour"], r2.maps["conspicuity_colour"])

    def test_external_saliency(self):
        detector = trailswarm.Detector()
        frame = self.sequence[0][0]
        saliency = np.zeros((120, 160), np.float32)
        saliency[60:, 70:90] = 1.0
        for _ in range(10):
            result = detector.process(frame, saliency)
        self.assertTrue(result.found)
        self.assertGreater(result.centroid[1], 240)

    def test_bad_frames_raise_value_error(self):
        detector = trailswarm.Detector()
        for bad in (np.zeros((40, 50), np.uint8), np.zeros((40, 50, 3), np.float64),
                    np.zeros((40, 50, 4), np.uint8)):
            with self.assertRaisesRegex(ValueError, "uint8 array of shape"):
                detector.process(bad)
        with self.assertRaises(trailswarm.InputError):
            detector.process(np.zeros((0, 0, 3), np.uint8))
        class NotAnArray:
            def __array__(self, *args):
                raise RuntimeError("no")

        with self.assertRaisesRegex(ValueError, "must be a NumPy array"):
            trailswarm.evaluate([(NotAnArray(), NotAnArray())])


class EvaluationTest(unittest.TestCase):
    def test_score_frame(self):
        trail = np.zeros((100, 100), np.uint8)
        trail[:, 40:60] = 255
        inside = np.zeros_like(trail)
        inside[50:60, 45:55] = 255
        score = trailswarm.score_frame(inside, True, trail)
        self.assertTrue(score.counted and score.success)
        self.assertEqual(score.inside_fraction, 1.0)
        outside = np.roll(inside, 30, axis=1)
        self.assertFalse(trailswarm.score_frame(outside, True, trail).success)

    def test_evaluate_matches_the_command_line_demo(self):
        frames = 60
        tally = trailswarm.evaluate(trailswarm.DemoSequence(frames), warm_up=20)
        self.assertEqual(tally.counted + tally.uncounted, frames - 20)
        with tempfile.TemporaryDirectory() as tmp:
            out = subprocess.run(
                [os.environ["TRAILSWARM_CLI"], "demo", "--frames", str(frames), "--no-video",
                 "--out", tmp, "--force"], check=True, capture_output=True, text=True).stdout
        match = re.search(r"success ([0-9.]+)% \((\d+) of (\d+) frames", out)
        self.assertIsNotNone(match, out)
        self.assertEqual((tally.successes, tally.counted), (int(match[2]), int(match[3])))
        self.assertAlmostEqual(tally.rate_percent, float(match[1]), places=1)

    def test_evaluate_over_zipped_lists(self):
        sequence = trailswarm.DemoSequence(8)
        frames = [sequence[i][0] for i in range(8)]
        masks = [sequence[i][1] for i in range(8)]
        tally = trailswarm.evaluate(zip(frames, masks), config={"seed": 2})
        self.assertEqual(tally.counted + tally.uncounted, 8)
        with self.assertRaisesRegex(ValueError, "trail mask"):
            trailswarm.evaluate([(frames[0], masks[0][:10])])


class ExampleTest(unittest.TestCase):
    def test_the_documented_example_runs(self):
        example = os.path.join(os.path.dirname(__file__), "..", "..", "examples", "detect.py")
        out = subprocess.run([sys.executable, example], check=True, capture_output=True,
                             text=True).stdout
        self.assertIn("trail at (", out)
        self.assertRegex(out, r"success [0-9.]+% \(\d+ of 40 frames\)")


if __name__ == "__main__":
    unittest.main()
