#!/usr/bin/env python3
"""The dependency rule (docs/architecture.md): no node of the live loop links the simulator,
the bench or OpenCV (the imaging node aside, which needs OpenCV and not the simulator, and the
console, an observer outside the loop that encodes frames).

Reads the link closure CMake wrote at configure time (cmake/BeatsyncLinkClosure.cmake: every
library each target links, directly or through others) and fails naming the node and the
library that breaks the rule. It also checks that the closure is the real one: the tools that
must link the simulator and the bench (beatsync-bench, beatsync-live) do.
"""
import sys

NODES = ["beatsync-robot", "beatsync-controller", "beatsync-motion-predictor", "beatsync-haptic-master",
         "beatsync-imaging", "beatsync-ecg-detector", "beatsync-ecg-source", "beatsync-safety-monitor",
         "beatsync-recorder", "beatsync-replay", "beatsync-console"]
# Besides the imaging node, the console (outside the loop) encodes frames for the browser.
OPENCV_ALLOWED = ["beatsync-imaging", "beatsync-console"]
FORBIDDEN = ["beatsync_simulator", "beatsync_bench"]


def main(path):
    closure = {}
    with open(path) as f:
        for n, line in enumerate(f, 1):
            if ":" not in line:
                print(f"{path}:{n}: not 'target: libs'", file=sys.stderr)
                return 1
            target, libs = line.split(":", 1)
            closure[target.strip()] = libs.split()
    failures = []
    for node in NODES:
        if node not in closure:
            failures.append(f"{node}: not in {path}")
            continue
        libs = closure[node]
        for lib in libs:
            if lib in FORBIDDEN:
                failures.append(f"{node} links {lib}")
            if lib.startswith("opencv_") and node not in OPENCV_ALLOWED:
                failures.append(f"{node} links {lib} (only {', '.join(OPENCV_ALLOWED)} may link OpenCV)")
    # The closure must be the real one: the offline tools link what the nodes must not.
    for tool in ["beatsync-bench", "beatsync-live"]:
        for lib in FORBIDDEN:
            if lib not in closure.get(tool, []):
                failures.append(f"{tool} does not link {lib}: the closure in {path} is not the build's")
    if "beatsync_method" not in closure.get("beatsync-controller", []):
        failures.append(f"beatsync-controller does not link beatsync_method: the closure in {path} is not the build's")
    for f in failures:
        print("dependency rule: " + f, file=sys.stderr)
    print(f"{len(NODES)} nodes checked, {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print("usage: dependency_rule_test.py LINK_CLOSURE_FILE", file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1]))
