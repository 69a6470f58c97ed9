"""Moment arms of Rajagopal 2016 (80 muscles x 39 coordinates) at N poses: Paleomech through
Python against the Rust API, and against OpenSim 4.6's Python API, timed in the same run.

- Python: `paleomech.Model.from_osim(...).lengths_and_moment_arms(poses)` on one batch of N
  poses (one thread, the poses in order with one wrap history, as `paleomech moment-arms`
  evaluates a motion); then `parallel=True` on 2 threads (a subprocess with
  RAYON_NUM_THREADS=2).
- Rust: `plugins/osim/examples/paths_at_poses.rs` (release; built here) on the same poses
  (`uniform_poses(model, N, seed)`, which `Model.random_poses` exposes): `--api values` (the
  same sequential `evaluate_values` loop) and `--api batch --threads 2`. The example's checksum
  (sum of every length and moment arm, in pose and muscle order) is compared with the same sum
  over the Python arrays: equal means the same numbers.
- OpenSim: `Muscle.getLength` and `GeometryPath.computeMomentArm` of every (muscle,
  coordinate) after `realizePosition`, at the first `--opensim-poses` poses (it is ~1,000x
  slower), reported per pose. Skipped with a message when `opensim` is not importable.

Each timing is the minimum over `--repetitions`; the overhead line is (Python - Rust) / Rust.
The wheel must be installed (release build for timings: `pip install ./python`).

Usage (repository root): python python/benches/moment_arms.py [--poses 1000] [--repetitions 5]
"""

import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np

import paleomech

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.abspath(os.path.join(HERE, "..", ".."))
MODEL = os.path.join(REPO, "tests/data/opensim/Rajagopal2016.osim")
SEED = 20160035


def rust_example():
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "paleomech-osim", "--example",
                    "paths_at_poses"], cwd=REPO, check=True)
    target = os.environ.get("CARGO_TARGET_DIR", os.path.join(REPO, "target"))
    return os.path.join(target, "release", "examples", "paths_at_poses")


def time_rust(exe, n, api, threads, repetitions):
    out = subprocess.run([exe, MODEL, "--poses", str(n), "--seed", str(SEED), "--api", api,
                          "--threads", str(threads), "--repeat", str(repetitions)],
                         cwd=REPO, check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def checksum(lengths, arms):
    """The example's checksum: for every pose and muscle, in order, += length + sum(arms)."""
    total = 0.0
    for p in range(lengths.shape[0]):
        for i in range(lengths.shape[1]):
            row = 0.0
            for a in arms[p, i].tolist():
                row += a
            total += lengths[p, i] + row
    return total


def time_python(model, poses, parallel, repetitions):
    best, result = float("inf"), None
    for _ in range(repetitions):
        start = time.perf_counter()
        result = model.lengths_and_moment_arms(poses, parallel=parallel)
        best = min(best, time.perf_counter() - start)
    return best, result


def parallel_child(n, repetitions):
    """Runs in a subprocess with RAYON_NUM_THREADS set: prints the parallel batch's seconds."""
    model = paleomech.Model.from_osim(MODEL)
    poses = model.random_poses(n, seed=SEED)
    best, _ = time_python(model, poses, True, repetitions)
    print(json.dumps({"seconds": best}))


def time_opensim(poses, names, count):
    try:
        import opensim as osim
    except ImportError:
        return None
    osim.Logger.setLevelString("error")
    model = osim.Model(MODEL)
    state = model.initSystem()
    cs = model.getCoordinateSet()
    by_name = {cs.get(i).getName(): cs.get(i) for i in range(cs.getSize())}
    coords = [by_name[n] for n in names]
    ms = model.getMuscles()
    muscles = [ms.get(i) for i in range(ms.getSize())]
    start = time.perf_counter()
    for q in poses[:count]:
        for c, v in zip(coords, q):
            if not c.getLocked(state):
                c.setValue(state, float(v), False)
        model.realizePosition(state)
        for m in muscles:
            m.getLength(state)
            path = m.getGeometryPath()
            for c in coords:
                path.computeMomentArm(state, c)
    return (time.perf_counter() - start) / count


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--poses", type=int, default=1000)
    ap.add_argument("--repetitions", type=int, default=5)
    ap.add_argument("--opensim-poses", type=int, default=10)
    ap.add_argument("--parallel-child", action="store_true", help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.parallel_child:
        parallel_child(a.poses, a.repetitions)
        return 0

    exe = rust_example()
    model = paleomech.Model.from_osim(MODEL)
    poses = model.random_poses(a.poses, seed=SEED)
    n = a.poses
    print(f"Rajagopal2016: {len(model.muscles)} muscles x {len(model.coordinates)} coordinates, "
          f"{n} poses (seed {SEED}), OpenSim wrap mode, minimum of {a.repetitions} repetitions")

    rust = time_rust(exe, n, "values", 1, a.repetitions)
    py_s, (lengths, arms) = time_python(model, poses, False, a.repetitions)
    same = checksum(lengths, arms) == rust["checksum"]
    rust2 = time_rust(exe, n, "batch", 2, a.repetitions)
    child = subprocess.run([sys.executable, os.path.abspath(__file__), "--parallel-child",
                            "--poses", str(n), "--repetitions", str(a.repetitions)],
                           env=dict(os.environ, RAYON_NUM_THREADS="2"), check=True,
                           capture_output=True, text=True).stdout
    py2_s = json.loads(child)["seconds"]

    per = lambda s: 1e6 * s / n  # noqa: E731  µs per pose
    print(f"Rust API   (1 thread,  evaluate_values):  {per(rust['seconds']):8.1f} µs/pose")
    print(f"Python     (1 thread,  one batch call):   {per(py_s):8.1f} µs/pose  "
          f"(same numbers as Rust: {same})")
    print(f"Rust API   (2 threads, evaluate_many):    {per(rust2['seconds']):8.1f} µs/pose")
    print(f"Python     (2 threads, parallel=True):    {per(py2_s):8.1f} µs/pose")
    osim_s = time_opensim(poses, model.coordinates, min(a.opensim_poses, n))
    if osim_s is None:
        print("OpenSim: not importable here (pip install opensim==4.6); skipped")
    else:
        print(f"OpenSim 4.6 Python API (1 thread):        {1e6 * osim_s:8.1f} µs/pose "
              f"({min(a.opensim_poses, n)} poses); Python Paleomech is {osim_s / (py_s / n):.0f}x faster")
    print(f"overhead_python_over_rust_1_thread: {100 * (py_s - rust['seconds']) / rust['seconds']:.1f} %")
    print(f"overhead_python_over_rust_2_threads: {100 * (py2_s - rust2['seconds']) / rust2['seconds']:.1f} %")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
