"""motion_client against a live motiond (tests/clients/python_client.sh starts one).

Environment: MOTION_ADDR (HOST:PORT of its gRPC port), MOTION_TOKEN (its bearer token),
MOTION_TRIAL (a Vicon CSV of a simulated carry), MOTION_TRIAL_C3D (the same trial as C3D).
"""
import os
import unittest

import numpy as np

import motion_client
from motion_client import Client

ADDR = os.environ["MOTION_ADDR"]
TOKEN = os.environ["MOTION_TOKEN"]
TRIAL = os.environ["MOTION_TRIAL"]
TRIAL_C3D = os.environ["MOTION_TRIAL_C3D"]
BOWL = motion_client.CANONICAL_MARKERS.index("BOWL")


class ClientTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.client = Client(ADDR, token=TOKEN)

    @classmethod
    def tearDownClass(cls):
        cls.client.close()

    def test_health_and_models(self):
        self.assertTrue(self.client.health())
        names = {m["name"]: m for m in self.client.models()}
        self.assertIn("generator-cond", names)
        self.assertEqual(names["classifier-weight"]["state"], "MODEL_STATE_AVAILABLE")

    def test_generate_gives_numpy_motions_the_seed_repeats(self):
        g = self.client.generate(weight="heavy", balance="balanced", seed=42, count=2)
        self.assertEqual(g.motions.shape, (2, 32, 16, 3))
        self.assertTrue(np.isfinite(g.motions).all())
        self.assertEqual(g.model_name, "generator-cond")
        again = self.client.generate(weight="heavy", balance="balanced", seed=42, count=2)
        np.testing.assert_array_equal(g.motions, again.motions)
        other = self.client.generate(weight="heavy", balance="balanced", seed=43, count=2)
        self.assertFalse(np.array_equal(g.motions, other.motions))

    def test_generate_at_a_rate(self):
        g = self.client.generate(weight="heaviest", balance="unbalanced", seed=1, count=3, frame_rate_hz=30)
        for i in range(3):
            self.assertEqual(g.frames[i], int(g.durations_s[i] * 30) + 1)
            self.assertTrue(np.isfinite(g.motions[i, :g.frames[i]]).all())
            self.assertAlmostEqual(g.frame_rate_hz[i], 30)

    def test_generate_with_a_character_animation(self):
        g = self.client.generate(weight="heavy", balance="unbalanced", seed=3, count=2,
                                 animation={"formats": ["glb", "bvh"], "frame_rate_hz": 60, "body_height_m": 1.8})
        self.assertEqual(len(g.animations), 2)
        for clip in g.animations:
            self.assertEqual(clip["glb"][:4], b"glTF")
            self.assertTrue(clip["bvh"].startswith("HIERARCHY"))
            self.assertIn("leftHand", clip["bvh"])
        with self.assertRaises(ValueError):
            self.client.generate(weight="heavy", balance="balanced", animation={"formats": ["fbx"]})
        with self.assertRaises(motion_client.InvalidArgument):
            self.client.generate(weight="heavy", balance="balanced", animation={"formats": ["glb"], "frame_rate_hz": 5})

    def test_generate_with_a_scene_and_a_size(self):
        to, heights = (1.5, 0.8), (0.7, 0.9)
        g = self.client.generate(weight="heavy", balance="unbalanced", seed=5, count=2, to=to, heights=heights,
                                 size="L")
        served = self.client.generator_info("generator-cond")["version"]
        self.assertGreater(served, 10)
        self.assertEqual((g.model_name, g.model_version), ("generator-cond", served))
        for i in range(2):
            np.testing.assert_allclose(g.motions[i, 0, BOWL, :2], (0.0, 0.0), atol=1e-4)
            np.testing.assert_allclose(g.motions[i, g.frames[i] - 1, BOWL, :2], to, atol=1e-4)
        by_number = self.client.generate(weight="heavy", balance="unbalanced", seed=5, count=2, version=served,
                                         to=to, heights=heights, size="L")
        np.testing.assert_array_equal(by_number.motions, g.motions)
        with self.assertRaises(motion_client.InvalidArgument) as e:  # the served version's trained heights
            self.client.generate(weight="heavy", balance="balanced", to=to, heights=(0.2, 0.9))
        self.assertIn("start_table_height_m", e.exception.message)

    def test_generate_a_version_by_label(self):
        previous = self.client.generate(weight="heavy", balance="unbalanced", seed=5, count=2, version="previous")
        self.assertEqual((previous.model_name, previous.model_version), ("generator-cond", 10))
        by_number = self.client.generate(weight="heavy", balance="unbalanced", seed=5, count=2, version=10)
        np.testing.assert_array_equal(by_number.motions, previous.motions)
        with self.assertRaises(motion_client.FailedPrecondition):  # version 10 knows no scene
            self.client.generate(weight="heavy", balance="balanced", version="previous", to=(2.0, 0.5),
                                 heights=(0.75, 0.9))
        with self.assertRaises(motion_client.InvalidArgument) as e:  # nor the bowl's size
            self.client.generate(weight="heavy", balance="balanced", version="previous", size="M")
        self.assertIn("size", e.exception.message)
        with self.assertRaises(motion_client.NotFound):
            self.client.generate(weight="heavy", balance="balanced", version="no-such-label")
        for bad in (14.0, "", 0, True, ("previous",)):
            with self.assertRaises(ValueError, msg=repr(bad)) as e:
                self.client.generate(weight="heavy", balance="balanced", version=bad)
            self.assertIn("version", str(e.exception))

    def test_a_generators_label_schema_and_scene_ranges(self):
        served = self.client.generator_info("generator-cond")
        self.assertEqual(served, self.client.generator_info())  # the only generator is the default one
        self.assertTrue(served["default"])
        self.assertNotIn("default", [m for m in self.client.models() if m["kind"] == "classifier"][0])
        self.assertGreater(served["version"], 10)
        self.assertEqual(served["labels"]["weight"], {"values": ["heavy", "heavier", "heaviest"], "default": ""})
        self.assertEqual(served["labels"]["balance"], {"values": ["balanced", "unbalanced"], "default": ""})
        self.assertEqual(served["labels"]["size"]["values"], ["S", "M", "L", "XL"])
        self.assertEqual(set(served["scene"]),
                         {"bowl_end_x_m", "bowl_end_y_m", "start_table_height_m", "end_table_height_m"})
        self.assertEqual(served["version_labels"], {"previous": 10})
        self.assertIn(10, served["serving_versions"])
        with self.assertRaises(motion_client.NotFound):
            self.client.generator_info("classifier-weight")
        # A labelled version, described before it is the default one.
        previous = self.client.generator_info("generator-cond", version="previous")
        self.assertEqual(previous["version"], 10)
        self.assertEqual(previous, self.client.generator_info("generator-cond", version=10))
        self.assertEqual(previous, motion_client.generator_version(served, "previous"))  # no call
        self.assertEqual(previous["scene"], {})  # version 10 knows no scene
        self.assertNotIn("size", previous["labels"])
        low, high = served["scene"]["start_table_height_m"]
        self.assertTrue(0.4 < low < high < 1.2, (low, high))
        # A request just inside the range it lists is served, and just outside refused, naming the field.
        to = (1.0, 0.0)
        inside = self.client.generate(weight="heavy", balance="balanced", to=to, heights=(low + 0.01, 0.8))
        self.assertEqual(inside.model_version, served["version"])
        with self.assertRaises(motion_client.InvalidArgument) as e:
            self.client.generate(weight="heavy", balance="balanced", to=to, heights=(low - 0.01, 0.8))
        self.assertIn("start_table_height_m", e.exception.message)
        for missing in ("no-such-label", 999):
            with self.assertRaises(motion_client.NotFound):
                self.client.generator_info("generator-cond", version=missing)
        with self.assertRaises(ValueError):
            self.client.generator_info("generator-cond", version=0)

    def test_classify_a_csv_file_and_an_array(self):
        [from_file] = self.client.classify(TRIAL)
        self.assertEqual(set(from_file), {"weight", "balance", "strategy"})
        for result in from_file.values():
            self.assertAlmostEqual(sum(result["probabilities"].values()), 1.0, places=5)
            self.assertIn(result["label"], result["probabilities"])
        positions, rate, names = motion_client.read_vicon_csv(TRIAL)
        [from_array] = self.client.classify(positions, frame_rate_hz=rate, marker_names=names, tasks=["balance"])
        self.assertEqual(set(from_array), {"balance"})
        self.assertEqual(from_array["balance"], from_file["balance"])

    def test_classify_a_c3d_file(self):
        [from_c3d] = self.client.classify(TRIAL_C3D)
        [from_csv] = self.client.classify(TRIAL)
        self.assertEqual({t: r["label"] for t, r in from_c3d.items()}, {t: r["label"] for t, r in from_csv.items()})
        for task, result in from_c3d.items():
            for label, p in result["probabilities"].items():
                self.assertAlmostEqual(p, from_csv[task]["probabilities"][label], places=3)

    def test_stream_yields_the_carry(self):
        positions, rate, names = motion_client.read_vicon_csv(TRIAL)
        chunks = (positions[f:f + 12] for f in range(0, len(positions), 12))
        events = list(self.client.stream(chunks, frame_rate_hz=rate, marker_names=names))
        kinds = [e["kind"] for e in events]
        self.assertEqual(kinds[0], "started")
        self.assertEqual(kinds[-1], "finished")
        self.assertEqual(set(events[-1]["results"]), {"weight", "balance", "strategy"})

    def test_each_status_is_its_own_exception(self):
        with self.assertRaises(motion_client.InvalidArgument) as e:
            self.client.generate(weight="heavy", balance="balanced", count=0)
        self.assertIn("count", e.exception.message)
        with self.assertRaises(motion_client.InvalidArgument):
            self.client.generate(weight="feather", balance="balanced")
        with self.assertRaises(motion_client.NotFound):
            self.client.generate(weight="heavy", balance="balanced", model="no-such-model")
        with Client(ADDR) as anonymous, self.assertRaises(motion_client.Unauthenticated):
            anonymous.reload()
        self.assertTrue(all(m["ok"] for m in self.client.reload()))
        with self.assertRaises(ValueError):
            self.client.classify(np.zeros((10, 5, 3)), frame_rate_hz=100)  # 5 unnamed markers
        with self.assertRaises(motion_client.InvalidArgument) as e:
            self.client.generate(weight="heavy", balance="balanced", size="XXL")
        self.assertIn("size", e.exception.message)
        with Client("127.0.0.1:1", timeout=2) as nobody, self.assertRaises(motion_client.Unavailable):
            nobody.models()


if __name__ == "__main__":
    unittest.main()
