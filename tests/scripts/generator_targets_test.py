#!/usr/bin/env python3
"""scripts/generator-targets.py on a small fixed evaluation whose answers are known."""
import importlib.util
import json
import os
import subprocess
import sys
import tempfile
import unittest

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts", "generator-targets.py")
spec = importlib.util.spec_from_file_location("generator_targets", SCRIPT)
targets_module = importlib.util.module_from_spec(spec)
spec.loader.exec_module(targets_module)


def evaluation():
    """Generated against real: every figure chosen so each target's answer is known."""
    strict = {"impossible_rate": 0.005, "overreach": 0.005, "hand_through_torso": 0.0, "bowl_through_body": 0.0,
              "planted_toe_height_m": 0.04}
    real = {"head_rigid_std_m": 0.001, "shoulder_rigid_std_m": 0.002, "waist_rigid_std_m": 0.001,
            "foot_sliding_mps": 0.02, "bowl_hand_distance_m": 0.10, "accuracy_weight": 0.40,
            "accuracy_balance": 0.80, "multimodality": 4.0,
            "strict": dict(strict, planted_toe_height_m=0.03)}
    return {"head_rigid_std_m": 0.002, "shoulder_rigid_std_m": 0.002, "waist_rigid_std_m": 0.003,  # 2x, 1x, 3x
            "foot_sliding_mps": 0.03,  # 1.5x: met (at most)
            "bowl_hand_distance_m": 0.125,  # +25 %: missed
            "accuracy_weight": 0.43, "accuracy_balance": 0.90,  # +3 met, +10 missed
            "fid_matched": 3.0, "fid_matched_floor": 1.5,  # 2x: met
            "diversity": 10.5, "real_train": {"diversity": 10.0},  # +5 %: met
            "multimodality": 3.0,  # -25 %: missed
            "memorisation": {"generated_nn_median": 0.5, "real_unseen_nn_median": 0.4},  # met
            "strict": strict,  # toe height +1 cm: met; strict 0.005: met
            "real": real}


def scene_evaluation():
    """A scene generator's evaluation: the physics of evaluation() plus the scene, kinematic and effect figures."""
    d = evaluation()
    d["scene"] = {"held_out": {"end_error_median_m": 0.02, "end_error_p95_m": 0.09,  # met, missed
                               "start_height_error_median_m": 0.015},  # met
                  "grid": {"end_error_median_m": 0.05}}  # met (at most)
    d["real_train"] = {"diversity": 10.0, "multimodality": 3.3, "accuracy_weight": 0.47, "accuracy_balance": 0.86}
    # weight 0.43 vs 0.47: -4 met; balance 0.90 vs 0.86: +4 met; multimodality 3.0 vs 3.3: -9.1 % met
    d["weight_effects"] = {"generated": {"tempo_effect_mps": -0.012, "flexion_effect_deg": 0.5},
                           "real_train": {"tempo_effect_mps": -0.010, "flexion_effect_deg": -0.4}}  # met, missed
    d["kinematic"] = {"fid_matched": 9.0, "fid_matched_floor": 4.0}  # 2.25x: missed
    d["memorisation_augmented"] = {"generated_nn_median": 0.39, "real_unseen_nn_median": 0.40}  # missed
    return d


def run_script(d):
    """The script's output for evaluation d, written to a file."""
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
        json.dump(d, f)
    try:
        return subprocess.run([sys.executable, SCRIPT, f.name], capture_output=True, text=True, check=True).stdout
    finally:
        os.unlink(f.name)


class GeneratorTargetsTest(unittest.TestCase):
    def test_each_target_on_known_figures(self):
        got = {name: (met, figure) for name, met, figure in targets_module.targets(evaluation())}
        expected = {"rigid": False, "sliding": True, "toe height": True, "bowl-hand": False, "strict": True,
                    "weight": True, "balance": False, "fid": True, "diversity": True, "multimodality": False,
                    "nearest": True}
        self.assertEqual({k: v[0] for k, v in got.items()}, expected)
        self.assertEqual(got["rigid"][1], "3.00x")
        self.assertEqual(got["bowl-hand"][1], "+25.0%")
        self.assertEqual(got["balance"][1], "0.900 vs 0.800 (+10.0 points)")
        self.assertEqual(got["multimodality"][1], "3.00 vs 4.00 (-25.0%)")

    def test_each_scene_target_on_known_figures(self):
        got = {name: (met, figure) for name, met, figure in targets_module.scene_targets(scene_evaluation())}
        expected = {"end median": True, "end p95": False, "grid median": True, "start height": True,
                    "weight": True, "balance": True, "tempo effect": True, "flexion effect": False,
                    "rigid": False, "sliding": True, "toe height": True, "strict": True, "fid": True,
                    "kinematic fid": False, "diversity": True, "multimodality": True, "nearest (augmented)": False}
        self.assertEqual({k: v[0] for k, v in got.items()}, expected)
        self.assertEqual(got["end p95"][1], "9.0 cm")
        self.assertEqual(got["tempo effect"][1], "-0.012 vs -0.010")
        self.assertEqual(got["kinematic fid"][1], "9.00 / floor 4.00 = 2.25x")
        # Within 30 % of the size but of the other sign is missed.
        d = scene_evaluation()
        d["weight_effects"]["generated"]["tempo_effect_mps"] = 0.001
        self.assertFalse(dict((n, m) for n, m, _ in targets_module.scene_targets(d))["tempo effect"])

    def test_effects_show_their_errors_and_a_real_effect_within_noise(self):
        d = scene_evaluation()
        d["weight_effects"]["generated"].update({"tempo_effect_se_mps": 0.002, "flexion_effect_se_deg": 0.3})
        d["weight_effects"]["real_train"].update({"tempo_effect_se_mps": 0.004, "flexion_effect_se_deg": 0.25})
        got = {name: (met, figure) for name, met, figure in targets_module.scene_targets(d)}
        # -0.010 is 2.5 errors from 0; -0.4 deg only 1.6: marked, and still counted as missed.
        self.assertEqual(got["tempo effect"], (True, "-0.012 +/- 0.002 vs -0.010 +/- 0.004"))
        self.assertEqual(got["flexion effect"],
                         (False, "+0.500 +/- 0.300 vs -0.400 +/- 0.250 (real within 2 errors of 0)"))

    def test_the_stepping_check_asks_half_the_real_toe_travel(self):
        d = scene_evaluation()
        self.assertIsNone(targets_module.stepping_check(d))
        real = {"motions": 40, "toe_over_pelvis": 0.9, "leg_p99_m": 1.1}
        d["stepping"] = {"generated": {"motions": 50, "toe_over_pelvis": 0.04, "leg_p99_m": 1.5}, "real_train": real}
        met, figure = targets_module.stepping_check(d)
        self.assertFalse(met)
        self.assertIn("0.04 of the pelvis's, real 0.90", figure)
        d["stepping"]["generated"]["toe_over_pelvis"] = 0.45
        self.assertTrue(targets_module.stepping_check(d)[0])
        d["stepping"]["generated"]["motions"] = 0
        self.assertIsNone(targets_module.stepping_check(d))

    def test_the_command_counts_the_targets_met(self):
        out = run_script(evaluation())
        self.assertIn("7 of 11 targets met", out)
        self.assertIn("missed rigid", out)
        out = run_script(scene_evaluation())
        self.assertIn("12 of 17 targets met", out)
        self.assertIn("missed kinematic fid", out)


if __name__ == "__main__":
    unittest.main()
