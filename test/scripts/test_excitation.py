#!/usr/bin/python3
"""scripts/excitation.py (issue 17): which samples can show the CoM through eq. 6, and model 1's
RMSE on them. The sensitivities are checked against finite differences of eq. 6 solved for the
wheel torques here, independently of the module's closed form. Pure Python and numpy; run by
`make test` through rosunit (JUnit XML beside the gtests)."""
from __future__ import annotations

import pathlib
import sys
import tempfile
import unittest

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts"))
import excitation  # noqa: E402

R, B, I_G = 0.1, 0.38, 5.5


def wheel_torques(v, omega, v_dot, omega_dot, r_x, r_y, m):
    """Eq. 6 solved for (tau_r, tau_l): F = (tau_r + tau_l)/r, T = b (tau_r - tau_l)/r."""
    force = m * v_dot - m * r_y * omega_dot - m * r_x * omega ** 2
    moment = -m * r_y * v_dot + (I_G + m * (r_x ** 2 + r_y ** 2)) * omega_dot + m * r_x * omega * v
    return 0.5 * R * (force + moment / B), 0.5 * R * (force - moment / B)


class ComSensitivity(unittest.TestCase):
    def test_matches_finite_differences_of_eq6(self):
        rng = np.random.default_rng(3)
        n = 500
        v, omega = rng.uniform(-0.5, 1, n), rng.uniform(-1, 1, n)
        v_dot, omega_dot = rng.uniform(-1, 1, n), rng.uniform(-2, 2, n)
        r_x, r_y, m = rng.uniform(-0.25, 0.25, n), rng.uniform(-0.15, 0.15, n), rng.uniform(82, 180, n)
        s_x, s_y = excitation.com_sensitivity(v, omega, v_dot, omega_dot, r_x, r_y, m, R, B)
        h = 1e-6
        for which, s in (("x", s_x), ("y", s_y)):
            dx, dy = (h, 0.0) if which == "x" else (0.0, h)
            hi = wheel_torques(v, omega, v_dot, omega_dot, r_x + dx, r_y + dy, m)
            lo = wheel_torques(v, omega, v_dot, omega_dot, r_x - dx, r_y - dy, m)
            numeric = np.maximum(np.abs(hi[0] - lo[0]), np.abs(hi[1] - lo[1])) / (2 * h)
            np.testing.assert_allclose(s, numeric, rtol=1e-6, atol=1e-6, err_msg=f"d tau / d r_{which}")

    def test_straight_constant_speed_shows_no_com(self):
        s_x, s_y = excitation.com_sensitivity(np.array([0.8]), np.zeros(1), np.zeros(1), np.zeros(1),
                                              np.array([0.2]), np.array([-0.1]), np.array([150.0]), R, B)
        self.assertEqual(float(s_x[0]), 0.0)
        self.assertEqual(float(s_y[0]), 0.0)

    def test_r_x_by_turning_r_y_by_accelerating(self):
        # Accelerating straight: r_y shows (m v_dot r / (2 b)), r_x does not.
        s_x, s_y = excitation.com_sensitivity(np.array([0.5]), np.zeros(1), np.array([1.0]), np.zeros(1),
                                              np.zeros(1), np.zeros(1), np.array([100.0]), R, B)
        self.assertEqual(float(s_x[0]), 0.0)
        self.assertAlmostEqual(float(s_y[0]), 0.5 * R * 100.0 * 1.0 / B)
        # Turning at constant speed: r_x shows (r m / 2)(omega^2 + |omega v| / b), r_y does not.
        s_x, s_y = excitation.com_sensitivity(np.array([0.5]), np.array([0.6]), np.zeros(1), np.zeros(1),
                                              np.zeros(1), np.zeros(1), np.array([100.0]), R, B)
        self.assertAlmostEqual(float(s_x[0]), 0.5 * R * 100.0 * (0.36 + 0.3 / B))
        self.assertEqual(float(s_y[0]), 0.0)


class ExcitingMasks(unittest.TestCase):
    def cols(self, **over):
        base = {k: np.zeros(3) for k in ("v", "omega", "v_dot", "omega_dot", "r_x", "r_y")}
        base["m"] = np.full(3, 100.0)
        base.update(over)
        return base

    def test_threshold_in_torque_per_shift(self):
        # r_y sensitivity 0.5 r m v_dot / b = 13.16 v_dot N*m/m; at 5 cm the 0.2 N*m needs v_dot >= 0.304.
        need = 0.2 / 0.05 / (0.5 * R * 100.0 / B)
        masks = excitation.exciting_masks(self.cols(v_dot=np.array([0.0, 0.99 * need, 1.01 * need])), R, B)
        self.assertEqual(masks["r_y"].tolist(), [False, False, True])
        self.assertEqual(masks["r_x"].tolist(), [False, False, False])

    def test_clean_columns_preferred(self):
        cols = self.cols(omega=np.array([1.0, 1.0, 1.0]), omega_true=np.array([0.0, 0.0, 1.0]))
        masks = excitation.exciting_masks(cols, R, B)
        self.assertEqual(masks["r_x"].tolist(), [False, False, True])

    def test_bad_threshold_is_an_error_naming_it(self):
        with self.assertRaises(ValueError) as ctx:
            excitation.exciting_masks(self.cols(), R, B, shift_m=0.0)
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


class DriveGeometry(unittest.TestCase):
    def test_follows_base_presets_and_falls_back(self):
        with tempfile.TemporaryDirectory() as d:
            cfg = pathlib.Path(d) / "sgv.yaml"
            cfg.write_text("default_vehicle: a\nvehicles:\n  a: {wheel_radius_m: 0.1, half_track_m: 0.38}\n"
                           "  b: {base: a, half_track_m: 0.4}\n")
            self.assertEqual(excitation.drive_geometry({"config": {"sgv": str(cfg), "vehicle": "b"}}, cfg)[:2],
                             (0.1, 0.4))
            # A sidecar naming a config that is not here: the fallback, its default vehicle.
            self.assertEqual(excitation.drive_geometry({"config": {"sgv": "/nonexistent.yaml"}}, cfg)[:2], (0.1, 0.38))
            with self.assertRaises(SystemExit):
                excitation.drive_geometry({"config": {"sgv": str(cfg), "vehicle": "c"}}, cfg)

    def test_package_config(self):
        r, b, _ = excitation.drive_geometry({}, ROOT / "config" / "sgv.yaml")
        self.assertGreater(r, 0.0)
        self.assertGreater(b, 0.0)


if __name__ == "__main__":
    import rosunit

    # Every TestCase of this file; JUnit XML where --gtest_output=xml:PATH says (CMakeLists.txt).
    rosunit.unitrun("energy_dwa_local_planner", "test_excitation", "__main__", sysargs=sys.argv)
