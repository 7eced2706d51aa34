#!/usr/bin/python3
"""scripts/make_worlds.py (issue 14, item 6): it still writes exactly the committed worlds/ (map.yaml,
map.png, scenario.yaml byte for byte; preview.png is left out for speed), a world that breaks a
check is refused naming the world, the section and the point, and the YAML values it writes are
PyYAML's and read back as what was meant. The loads and the paper's Tables 2 and 3 are checked by
test/sim/test_worlds.cpp through the C++ loader. Run by `make test` through rosunit."""
from __future__ import annotations

import dataclasses
import pathlib
import sys
import tempfile
import unittest

import yaml

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts"))
import make_worlds  # noqa: E402
from world_maker import definitions, emit, spec as world_spec  # noqa: E402

WORLDS = ("obstacle", "corridor", "warehouse", "lab")


class MakeWorldsTest(unittest.TestCase):
    def test_writes_exactly_the_committed_worlds(self) -> None:
        with tempfile.TemporaryDirectory() as tmp:
            self.assertEqual(make_worlds.main(["--out", tmp, "--no-preview"]), 0)
            for world in WORLDS:
                for name in ("map.yaml", "map.png", "scenario.yaml"):
                    got = (pathlib.Path(tmp) / world / name).read_bytes()
                    want = (ROOT / "worlds" / world / name).read_bytes()
                    self.assertEqual(got, want, f"worlds/{world}/{name} is not what make_worlds.py writes "
                                                "(run scripts/make_worlds.py and commit the result)")
                self.assertFalse((pathlib.Path(tmp) / world / "preview.png").exists())

    def test_a_waypoint_in_a_wall_is_refused_naming_world_and_section(self) -> None:
        good = definitions.obstacle_world()
        section = dataclasses.replace(good.sections[0], corners=[(18.0, 5.3)])  # in the outer wall
        bad = dataclasses.replace(good, sections=[section])
        sgv = definitions.load_sgv(ROOT / "config" / "sgv.yaml")
        with tempfile.TemporaryDirectory() as tmp:
            with self.assertRaises(world_spec.WorldError) as cm:
                make_worlds.make_world(bad, sgv, pathlib.Path(tmp), preview=False)
            self.assertFalse((pathlib.Path(tmp) / "obstacle").exists(), "nothing is written for a bad world")
        message = str(cm.exception)
        self.assertIn("obstacle", message)
        self.assertIn("section a", message)

    def test_yaml_values_read_back_as_given(self) -> None:
        for value in ["plain words", "a: colon", "hash # here", "'quoted'", "1.5", "yes", "",
                      {"x_m": 0.1 + 0.2, "y_m": -0.0, "name": "b: c"}, [[1.0, 2.5], [3.0, -4.25]], 7, 1e-9]:
            text = emit.flow(value)
            self.assertNotIn("\n", text)
            self.assertEqual(yaml.safe_load(f"k: {text}")["k"], emit.rounded(value), text)
        self.assertEqual(emit.flow({"x_m": 0.1 + 0.2}), "{x_m: 0.3}")   # rounded to 6 decimals
        self.assertEqual(emit.flow(-1e-9), "0.0")                       # no -0.0


if __name__ == "__main__":
    import rosunit

    rosunit.unitrun("energy_dwa_local_planner", "test_make_worlds", "__main__", sysargs=sys.argv)
