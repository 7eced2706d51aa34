#!/usr/bin/python3
"""scripts/excitation.py (issue 17): which samples can show the CoM through eq. 6, and model 1's
RMSE on them. The sensitivities come from the C++ tool dataset_excitation (eq. 6 once, in
comTorqueSensitivity; test_regressor checks it against eq. 6's inverse dynamics); here the
thresholds, the masked RMSE, and the tool's file read back against eq. 6 solved for the torques by
finite differences. Run by `make test` through rosunit (JUnit XML beside the gtests)."""
from __future__ import annotations

import json
import pathlib
import subprocess
import sys
import tempfile
import unittest

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts"))
import dataset_io  # noqa: E402
import excitation  # noqa: E402

BIN = ROOT / ".build" / "ws" / "devel" / "lib" / "energy_dwa_local_planner"


def wheel_torques(v, omega, v_dot, omega_dot, r_x, r_y, m, r, b, i_g=5.5):
    """Eq. 6 solved for (tau_r, tau_l): F = (tau_r + tau_l)/r, T = b (tau_r - tau_l)/r."""
    force = m * v_dot - m * r_y * omega_dot - m * r_x * omega ** 2
    moment = -m * r_y * v_dot + (i_g + m * (r_x ** 2 + r_y ** 2)) * omega_dot + m * r_x * omega * v
    return 0.5 * r * (force + moment / b), 0.5 * r * (force - moment / b)


class Sensitivities(unittest.TestCase):
    def test_the_tools_file_matches_finite_differences_of_eq6(self):
        with tempfile.TemporaryDirectory() as d:
            subprocess.run([str(BIN / "make_dataset"), "--source", "model", "--samples", "3000", "--noise", "1",
                            "--seed", "4", "-j", "1", "--quiet", "--out", f"{d}/small"], check=True)
            data = pathlib.Path(d) / "small_noise1.json"
            s_rx, s_ry, meta = excitation.sensitivities(data, BIN / "dataset_excitation")
            self.assertEqual(meta["of"], json.loads(data.read_text())["sha256"])
            self.assertTrue((pathlib.Path(d) / "small_noise1_excitation.json").exists())
            cols = {k: v.astype(np.float64) for k, v in dataset_io.read_dataset(data)[0].items()}
            args = [cols[k] for k in ("v_true", "omega_true", "v_dot_true", "omega_dot_true")]
            r, b, h = meta["wheel_radius_m"], meta["half_track_m"], 1e-6
            for s, (dx, dy) in ((s_rx, (h, 0.0)), (s_ry, (0.0, h))):
                hi = wheel_torques(*args, cols["r_x"] + dx, cols["r_y"] + dy, cols["m"], r, b)
                lo = wheel_torques(*args, cols["r_x"] - dx, cols["r_y"] - dy, cols["m"], r, b)
                numeric = np.maximum(np.abs(hi[0] - lo[0]), np.abs(hi[1] - lo[1])) / (2 * h)
                np.testing.assert_allclose(s, numeric, rtol=1e-5, atol=1e-4)
            self.assertGreater(float(np.mean(s_rx == 0.0) + np.mean(s_rx > 1.0)), 0.5)  # real motion, not zeros
            # Read again: the file is reused while it belongs to the dataset.
            stamp = (pathlib.Path(d) / "small_noise1_excitation.json").stat().st_mtime_ns
            excitation.sensitivities(data, pathlib.Path("/nonexistent/dataset_excitation"))
            self.assertEqual((pathlib.Path(d) / "small_noise1_excitation.json").stat().st_mtime_ns, stamp)


class ExcitingMasks(unittest.TestCase):
    def test_threshold_in_torque_per_shift(self):
        # At 5 cm the 0.2 N*m needs 4 N*m per m.
        masks = excitation.exciting_masks(np.array([0.0, 3.99, 4.01]), np.array([4.01, 0.0, 3.99]))
        self.assertEqual(masks["r_x"].tolist(), [False, False, True])
        self.assertEqual(masks["r_y"].tolist(), [True, False, False])

    def test_bad_threshold_is_an_error_naming_it(self):
        with self.assertRaises(ValueError) as ctx:
            excitation.exciting_masks(np.zeros(3), np.zeros(3), shift_m=0.0)
        self.assertIn("shift_m = 0.0", str(ctx.exception))


class MaskedRmse(unittest.TestCase):
    def test_parts(self):
        y = np.array([0.0, 0.1, 0.2, 0.3])
        y_hat = np.array([0.0, 0.1, 0.0, 0.0])
        mask = np.array([True, True, False, False])
        r = excitation.masked_rmse(y, y_hat, 0.1, mask)
        self.assertEqual(r["share_exciting"], 0.5)
        self.assertEqual(r["exciting"]["samples"], 2)
        self.assertAlmostEqual(r["exciting"]["rmse"], 0.0)
        self.assertAlmostEqual(r["exciting"]["rmse_predicting_train_mean"], np.sqrt(0.01 / 2))
        self.assertAlmostEqual(r["not_exciting"]["rmse"], np.sqrt((0.04 + 0.09) / 2))
        self.assertAlmostEqual(r["not_exciting"]["rmse_predicting_train_mean"], np.sqrt((0.01 + 0.04) / 2))

    def test_empty_part_has_no_rmse(self):
        r = excitation.masked_rmse(np.ones(3), np.ones(3), 1.0, np.ones(3, bool))
        self.assertEqual(r["not_exciting"], {"samples": 0, "rmse": None, "rmse_predicting_train_mean": None})

    def test_shape_mismatch_is_an_error(self):
        with self.assertRaises(ValueError):
            excitation.masked_rmse(np.ones(3), np.ones(2), 1.0, np.ones(3, bool))


if __name__ == "__main__":
    import rosunit

    # Every TestCase of this file; JUnit XML where --gtest_output=xml:PATH says (CMakeLists.txt).
    rosunit.unitrun("energy_dwa_local_planner", "test_excitation", "__main__", sysargs=sys.argv)
