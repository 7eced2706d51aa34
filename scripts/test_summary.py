#!/usr/bin/python3
"""Summarise the JUnit XML files that catkin's run_tests writes (gtest and rostest).

Prints one line per result file, the failing test cases, and the closing line
'N passed, N failed'. Exits 1 when anything failed, a result is missing, or no test ran.
"""
from __future__ import annotations

import argparse
import pathlib
import sys
import xml.etree.ElementTree as ET


def cases_of(path: pathlib.Path) -> list[tuple[str, str, str]]:
    """(suite, case, outcome) for every test case in one result file; outcome is pass/fail/skip."""
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as err:
        return [(path.stem, "unreadable result file", f"fail: {err}")]
    out = []
    for case in root.iter("testcase"):
        suite = case.get("classname") or root.get("name") or path.stem
        name = case.get("name", "?")
        if case.find("failure") is not None or case.find("error") is not None:
            node = case.find("failure") if case.find("failure") is not None else case.find("error")
            # gtest's message is 'file:line', the check and its own text: keep all of it, on one
            # line, so a CI log that shows only the summary still says what failed and why.
            msg = [ln.strip() for ln in (node.get("message") or node.text or "").strip().splitlines() if ln.strip()]
            text = " | ".join(msg)
            out.append((suite, name, "fail: " + (text[:400] + " ..." if len(text) > 400 else text)))
        elif case.find("skipped") is not None or case.get("status") == "notrun":
            out.append((suite, name, "skip"))
        else:
            out.append((suite, name, "pass"))
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("results", type=pathlib.Path, help="catkin test_results folder")
    args = parser.parse_args()
    files = sorted(args.results.rglob("*.xml")) if args.results.is_dir() else []
    passed = failed = skipped = 0
    failures = []
    for path in files:
        cases = cases_of(path)
        if path.name.startswith("rostest-"):
            # rostest's launch-level file repeats its test nodes (counted from their own files);
            # keep only its failures (the launch or a node failed to come up).
            cases = [c for c in cases if c[2].startswith("fail")]
            if not cases:
                print(f"{path.relative_to(args.results)}: launch ok")
                continue
        p = sum(1 for c in cases if c[2] == "pass")
        f = sum(1 for c in cases if c[2].startswith("fail"))
        s = sum(1 for c in cases if c[2] == "skip")
        if not cases:  # a result file with no test case means the test did not run
            f = 1
            cases = [(path.stem, "no test cases in result file", "fail: empty")]
        passed, failed, skipped = passed + p, failed + f, skipped + s
        failures += [f"  FAILED {c[0]}.{c[1]} ({path.name}): {c[2][6:]}" for c in cases
                     if c[2].startswith("fail")]
        print(f"{path.relative_to(args.results)}: {p} passed, {f} failed" + (f", {s} skipped" if s else ""))
    if failures:
        print("\n".join(failures))
    if not files:
        print("no test results found in", args.results)
        failed += 1
    print(f"{passed} passed, {failed} failed" + (f" ({skipped} skipped)" if skipped else ""))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
