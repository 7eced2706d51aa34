#!/usr/bin/python3
"""rostest: the RViz configs in rviz/ stay in step with the nodes and the launch files.

Parameters (private):
  config        the .rviz file whose topics must be advertised by the nodes this test's launch
                file started, each with the message type its display reads
  static_checks also (once, in test/ros/rviz_planner_node.test) check every rviz/*.rviz (valid YAML, fixed frame map, known display classes)
                and that every launch file with rviz:=true starts RViz with its config and with
                rviz:=false starts exactly what it starts without RViz (default false)
  timeout_s     how long to wait for the topics, s (default 60)
"""
from __future__ import annotations

import os
import pathlib
import sys
import time
import unittest

import rosgraph
import roslaunch.config
import rospy
import rostest
import yaml

PKG = "energy_dwa_local_planner"
ROOT = pathlib.Path(__file__).resolve().parents[2]

# What each display class of the configs reads (rviz's default plugins); a class missing here
# fails the test, so a new display cannot name a topic unchecked.
DISPLAY_TYPES = {
    "rviz/Map": "nav_msgs/OccupancyGrid",
    "rviz/Path": "nav_msgs/Path",
    "rviz/MarkerArray": "visualization_msgs/MarkerArray",
    "rviz/Polygon": "geometry_msgs/PolygonStamped",
    "rviz/LaserScan": "sensor_msgs/LaserScan",
    "rviz/Odometry": "nav_msgs/Odometry",
    "rviz/Pose": "geometry_msgs/PoseStamped",
}
NO_TOPIC = {"rviz/Grid", "rviz/TF"}

# Each launch file with rviz:=true starts RViz with this config (under these arguments).
LAUNCH_CONFIGS = [
    ("move_base_energy_dwa.launch", [], "energy_dwa.rviz"),
    ("move_base_sim.launch", [], "energy_dwa.rviz"),
    ("move_base_sim.launch", ["planner:=dwa"], "move_base_dwa.rviz"),
    ("navigation.launch", [], "planner_node.rviz"),
    ("demo.launch", [], "planner_node.rviz"),
]


def displays(config: dict) -> list[dict]:
    return config["Visualization Manager"]["Displays"]


def topic_of(display: dict) -> str | None:
    return display.get("Marker Topic", display.get("Topic"))


def load(path: pathlib.Path) -> dict:
    with open(path, encoding="utf-8") as f:
        return yaml.safe_load(f)


def launch_nodes(launch: str, args: list[str]) -> tuple[list, dict]:
    cfg = roslaunch.config.load_config_default([(str(ROOT / "launch" / launch), args)], None, verbose=False)
    nodes = sorted((n.namespace + n.name, n.package, n.type, n.args) for n in cfg.nodes)
    params = {k: p.value for k, p in cfg.params.items() if k != "/roslaunch/uris" and not k.startswith("/run_id")}
    return nodes, params


class ConfigTopics(unittest.TestCase):
    def test_config_topics_are_advertised_with_the_display_type(self):
        path = pathlib.Path(rospy.get_param("~config"))
        timeout_s = rospy.get_param("~timeout_s", 60.0)
        wanted = {}
        for d in displays(load(path)):
            if d["Class"] in DISPLAY_TYPES:
                wanted[rospy.resolve_name(topic_of(d))] = (d["Name"], DISPLAY_TYPES[d["Class"]])
        self.assertGreaterEqual(len(wanted), 5, wanted)
        master = rosgraph.Master(rospy.get_name())
        deadline = time.monotonic() + timeout_s
        while True:
            advertised = dict(master.getPublishedTopics(""))
            problems = [f"{topic} ({name}): " + (f"advertised as {advertised[topic]}, the display reads {kind}"
                                                 if topic in advertised else "not advertised")
                        for topic, (name, kind) in sorted(wanted.items()) if advertised.get(topic) != kind]
            if not problems or time.monotonic() > deadline:
                break
            time.sleep(0.5)
        self.assertEqual(problems, [], f"{path.name} after {timeout_s:.0f} s:\n  " + "\n  ".join(problems))


class ConfigTopicsAndStaticChecks(ConfigTopics):
    def test_every_config_is_yaml_in_the_map_frame_with_known_displays(self):
        configs = sorted((ROOT / "rviz").glob("*.rviz"))
        self.assertGreaterEqual(len(configs), 3, configs)
        for path in configs:
            with self.subTest(config=path.name):
                config = load(path)
                self.assertEqual(config["Visualization Manager"]["Global Options"]["Fixed Frame"], "map")
                seen = set()
                for d in displays(config):
                    self.assertIn(d["Class"], set(DISPLAY_TYPES) | NO_TOPIC, f"{path.name}: {d['Name']}")
                    self.assertNotIn(d["Name"], seen, f"{path.name}: two displays named {d['Name']}")
                    seen.add(d["Name"])
                    if d["Class"] in DISPLAY_TYPES:
                        self.assertTrue(topic_of(d), f"{path.name}: {d['Name']} names no topic")

    def test_launch_files_start_rviz_only_when_asked(self):
        for launch, args, config in LAUNCH_CONFIGS:
            with self.subTest(launch=launch, args=args):
                plain, plain_params = launch_nodes(launch, args)
                off, off_params = launch_nodes(launch, args + ["rviz:=false"])
                on, on_params = launch_nodes(launch, args + ["rviz:=true"])
                self.assertEqual(off, plain)  # the default is false
                self.assertEqual(off_params, plain_params)
                self.assertFalse([n for n in off if n[1] == "rviz"], off)
                rviz = [n for n in on if n[1] == "rviz"]
                self.assertEqual(len(rviz), 1, on)
                self.assertEqual([n for n in on if n[1] != "rviz"], off)  # nothing else changes
                self.assertEqual(on_params, off_params)
                self.assertEqual(rviz[0][2], "rviz")
                flag, path = rviz[0][3].split()
                self.assertEqual(flag, "-d")
                self.assertEqual(os.path.basename(path), config)
                self.assertTrue(os.path.isfile(path), path)


if __name__ == "__main__":
    rospy.init_node("rviz_config_topics")
    case = ConfigTopicsAndStaticChecks if rospy.get_param("~static_checks", False) else ConfigTopics
    rostest.rosrun(PKG, "rviz_config_topics", case, sys.argv)
