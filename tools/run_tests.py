#!/usr/bin/python3
"""Builds and runs every gtest and rostest of the workspace (catkin's run_tests), then
counts the test cases in the result files and ends with one line:
    N passed, N failed[, N skipped]
Exit status is non-zero on any failure, or when no test ran at all."""
import argparse
import glob
import os
import shutil
import subprocess
import sys
import time
import xml.etree.ElementTree as ET


def catkin_make(root, build, args):
    cmd = ["catkin_make", "--source", root, "--build", os.path.join(build, "build"),
           "-DCMAKE_INSTALL_PREFIX=" + os.path.join(build, "install"),
           "-DCATKIN_DEVEL_PREFIX=" + os.path.join(build, "devel"), "-DCMAKE_BUILD_TYPE=Release",
           "-DPYTHON_EXECUTABLE=/usr/bin/python3", "-DCATKIN_ENABLE_TESTING=ON"] + args
    return subprocess.call(cmd, cwd=root)


def count(results_dir):
    passed, failed, skipped, failures, details = 0, 0, 0, [], []
    paths = sorted(glob.glob(os.path.join(results_dir, "**", "*.xml"), recursive=True))
    # rostest writes a summary (rostest-*.xml, one case per <test> node) beside the test
    # node's own results (rosunit-<test-name>.xml): count a summary case only when its
    # node left no results of its own (it crashed or timed out)
    have_own = {os.path.join(os.path.dirname(p), os.path.basename(p)[len("rosunit-"):-len(".xml")])
                for p in paths if os.path.basename(p).startswith("rosunit-")}
    for path in paths:
        summary = os.path.basename(path).startswith("rostest-")
        try:
            root = ET.parse(path).getroot()
        except ET.ParseError as e:
            failed += 1
            failures.append("%s: unreadable result file (%s)" % (os.path.relpath(path, results_dir), e))
            continue
        cases = root.iter("testcase")
        seen = 0
        for case in cases:
            seen += 1
            if summary and case.get("name", "").startswith("test") and \
                    os.path.join(os.path.dirname(path), case.get("name")[4:]) in have_own:
                continue
            name = "%s.%s" % (case.get("classname", "?"), case.get("name", "?"))
            if case.find("failure") is not None or case.find("error") is not None:
                failed += 1
                node = case.find("failure") if case.find("failure") is not None else case.find("error")
                msg = (node.get("message") or node.text or "").strip().splitlines()
                failures.append("%s: %s%s" % (os.path.relpath(path, results_dir), name,
                                              (" - " + msg[0][:200]) if msg else ""))
                details.append((failures[-1], msg[1:]))
            elif case.find("skipped") is not None or case.get("status") == "notrun":
                skipped += 1
            else:
                passed += 1
        if seen == 0:
            # a suite that recorded errors but no test case (e.g. a launch that failed)
            errs = sum(int(root.get(k, "0") or 0) for k in ("errors", "failures"))
            if errs:
                failed += errs
                failures.append("%s: %d error(s) outside any test case" % (os.path.relpath(path, results_dir), errs))
    return passed, failed, skipped, failures, details


# test types that are neither real-time nor holding a port: two at a time on the machine's
# two cores (the rostests run one at a time: each starts its own master and simulator, and
# their closed loops need the machine)
PARALLEL_TYPES = ("gtest", "rosunit", "fuzz")
# a rostest whose .test file says this has no simulator and no closed loop (its master on a
# port of its own, as every rostest's): it runs beside the parallel ones, one at a time
BESIDE_MARK = "./vsnav test runs this beside the gtests"


def rostest_file(root, pkg, name):
    """The .test file of a rostest's run target name (rostest_test_X.test -> PKG/test/X.test)."""
    if not name.startswith("rostest_"):
        return None
    path = os.path.join(root, pkg, *name[len("rostest_"):].split("_", 1)) if "_" in name[8:] else None
    return path if path and os.path.isfile(path) else None


def beside(root, pkg, name):
    path = rostest_file(root, pkg, name)
    if not path:
        return False
    with open(path, errors="replace") as f:
        return BESIDE_MARK in f.read()


def test_targets(root, build):
    """(parallel, beside, sequential): catkin's per-test run targets (run_tests_PKG_TYPE_NAME),
    the ones of PARALLEL_TYPES, the rostests marked BESIDE_MARK, and the others (rostests,
    and any type not known here)."""
    out = subprocess.run(["make", "-C", os.path.join(build, "build"), "help"], capture_output=True, text=True).stdout
    names = [l.split()[1] for l in out.splitlines() if l.startswith("... run_tests_")]
    packages = sorted((d for d in os.listdir(root) if os.path.exists(os.path.join(root, d, "package.xml"))),
                      key=len, reverse=True)
    parallel, side, sequential = [], [], []
    for t in names:
        pkg = next((p for p in packages if t.startswith("run_tests_%s_" % p)), None)
        rest = t[len("run_tests_%s_" % pkg):].split("_", 1) if pkg else []
        if len(rest) != 2:
            continue  # a package's or a type's meta target
        if rest[0] in PARALLEL_TYPES:
            parallel.append(t)
        elif beside(root, pkg, t[len("run_tests_%s_" % pkg):]):
            side.append(t)
        else:
            sequential.append(t)
    return parallel, side, sequential


def slowest(results_dir, n=8):
    """The n slowest suites (gtest binaries and rostests, by their result files' time): one
    line, for keeping `./vsnav test` within its budget."""
    times = []
    for path in glob.glob(os.path.join(results_dir, "**", "*.xml"), recursive=True):
        base = os.path.basename(path)
        if not (base.startswith("rostest-") or base.startswith("gtest-")):
            continue
        try:
            root = ET.parse(path).getroot()
            t = float(root.get("time") or sum(float(c.get("time") or 0) for c in root.iter("testcase")))
        except (ET.ParseError, ValueError):
            continue
        name = base[:-len(".xml")].replace("rostest-test_", "").replace("rostest-", "").replace("gtest-", "")
        if "install_space" in path:
            name = "install_space"
        times.append((t, name))
    times.sort(reverse=True)
    return ", ".join("%s %.0f s" % (name, t) for t, name in times[:n])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--root", required=True)
    ap.add_argument("--build", required=True)
    ap.add_argument("--jobs", default="2")
    args = ap.parse_args()
    results = os.path.join(args.build, "build", "test_results")
    shutil.rmtree(results, ignore_errors=True)
    t0 = time.time()
    if catkin_make(args.root, args.build, ["tests", "-j" + args.jobs]) != 0:
        print("vsnav test: building the tests failed")
        print("0 passed, 1 failed")
        return 1
    t1 = time.time()
    parallel, side, sequential = test_targets(args.root, args.build)
    if parallel or side or sequential:
        # the marked rostests (mostly waiting on messages) one at a time beside the parallel ones
        # (make itself, not catkin_make: the build is done, nothing to configure beside the other make)
        side_run = subprocess.Popen(["make", "-C", os.path.join(args.build, "build"), "-j1"] + side) if side else None
        if parallel:
            catkin_make(args.root, args.build, parallel + ["-j" + args.jobs])
        if side_run:
            side_run.wait()
        if sequential:
            catkin_make(args.root, args.build, sequential + ["-j1"])
    else:  # no per-test targets found (make's help changed?): catkin's own, one at a time
        catkin_make(args.root, args.build, ["run_tests", "-j1"])
    # the install space on its own: `catkin_make install`, then the thesis scenario against it
    t_install = time.time()
    rc = subprocess.call([os.path.join(args.root, "tools", "install_check.sh"), args.root, args.build])
    failed_install = rc not in (0, 3)  # 3: the scenario ran and failed, its result file counts it
    if rc != 0:
        print("vsnav test: the install-space check failed")
    t2 = time.time()
    passed, failed, skipped, failures, details = count(results)
    if failed_install:
        failed += 1
        failures.append("install space: tools/install_check.sh failed (its output above)")
    # what each failure said beyond its first line (a scenario's timeline and the navigator's
    # trace): the CI log keeps only the tail, so it comes last, bounded
    for first, rest in details[:3]:
        if rest:
            print("\n%s\n%s" % (first, "\n".join("    " + l[:240] for l in rest[-80:])))
    if failures:
        print("failures:")
        for f in failures:
            print("  " + f)
    # the timing last, before the count: the CI log keeps only the tail
    print("\nvsnav test: built tests in %.0f s, ran them in %.0f s (the install-space check %.0f s of it)"
          % (t1 - t0, t2 - t1, t2 - t_install))
    print("slowest: " + slowest(results))
    line = "%d passed, %d failed" % (passed, failed)
    if skipped:
        line += ", %d skipped" % skipped
    print(line)
    return 0 if failed == 0 and passed > 0 else 1


if __name__ == "__main__":
    sys.exit(main())
