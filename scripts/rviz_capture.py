#!/usr/bin/python3
"""Save a screenshot of an X display once the simulated SGV has passed a point.

Waits for the simulator's ground truth (nav_msgs/Odometry on --topic) to reach x >= --at-x in the
map frame, then waits --settle-s of wall time for RViz to draw that moment and grabs the whole
X display (PIL's ImageGrab over XCB) into --out. Fails when the SGV never gets there within
--timeout-s, or when the picture is blank (RViz drew nothing). Used by scripts/rviz_screenshot.sh.
"""
from __future__ import annotations

import argparse
import pathlib
import sys
import threading
import time

import rospy
from nav_msgs.msg import Odometry
from PIL import ImageGrab


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--display", required=True, help="X display to grab, e.g. :99")
    parser.add_argument("--at-x", type=float, required=True, help="grab once ground truth x >= this, m")
    parser.add_argument("--out", type=pathlib.Path, required=True, help="PNG to write")
    parser.add_argument("--topic", default="/sgv/ground_truth")
    parser.add_argument("--settle-s", type=float, default=0.3, help="wall time for RViz to draw, s")
    parser.add_argument("--timeout-s", type=float, default=240.0, help="wall time to wait at most, s")
    args = parser.parse_args(rospy.myargv()[1:])

    reached = threading.Event()
    last = {"x": float("nan"), "y": float("nan")}

    def on_truth(msg: Odometry) -> None:
        last["x"], last["y"] = msg.pose.pose.position.x, msg.pose.pose.position.y
        if last["x"] >= args.at_x:
            reached.set()

    rospy.init_node("rviz_capture", anonymous=True, disable_signals=True)
    rospy.Subscriber(args.topic, Odometry, on_truth, queue_size=1)
    start = time.monotonic()
    while not reached.wait(5.0):
        waited = time.monotonic() - start
        print(f"rviz_capture: waiting for x >= {args.at_x} m on {args.topic} (now x = {last['x']:.2f} m, "
              f"{waited:.0f} s)", flush=True)
        if waited > args.timeout_s:
            print(f"rviz_capture: the SGV did not reach x = {args.at_x} m within {args.timeout_s:.0f} s "
                  f"(last x = {last['x']:.2f} m)", file=sys.stderr)
            return 1
    time.sleep(args.settle_s)
    image = ImageGrab.grab(xdisplay=args.display)
    colours = image.convert("RGB").getcolors(maxcolors=1 << 16)
    if colours is not None and len(colours) < 16:
        print(f"rviz_capture: the display {args.display} is blank ({len(colours)} colours): RViz drew nothing",
              file=sys.stderr)
        return 1
    args.out.parent.mkdir(parents=True, exist_ok=True)
    image.save(args.out, optimize=True)
    print(f"rviz_capture: SGV at ({last['x']:.2f}, {last['y']:.2f}) m; wrote {args.out} "
          f"({image.size[0]} x {image.size[1]})", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
