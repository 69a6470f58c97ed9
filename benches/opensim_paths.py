"""Muscle lengths + moment arms of every muscle about every coordinate of Rajagopal2016 at N random
poses (default 1,000), OpenSim 4.6's Python API against Paleomech, timed in the same run.

OpenSim: `Muscle.getLength` and `GeometryPath.computeMomentArm` for every (muscle, coordinate) after
`realizePosition`. Paleomech: `plugins/osim/examples/paths_at_poses.rs` (release build) on the same
poses, one `PathModel::evaluate` per pose (lengths and virtual-work moment arms of all muscles about
all coordinates). Poses are uniform in the coordinate ranges (locked coordinates at their default,
coupled ones following their coupler), seed 20160035.

Usage (repository root, OpenSim 4.6 installed):
    python benches/opensim_paths.py [--poses 1000]
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import opensim as osim

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "plugins", "osim", "tests", "opensim"))
import generate_oracles as go  # noqa: E402

MODEL = "tests/data/opensim/Rajagopal2016.osim"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repo", default=os.path.join(HERE, ".."))
    ap.add_argument("--poses", type=int, default=1000)
    a = ap.parse_args()
    repo = os.path.abspath(a.repo)
    osim.Logger.setLevelString("error")
    model = osim.Model(os.path.join(repo, MODEL))
    state = model.initSystem()
    cs = model.getCoordinateSet()
    coords = [cs.get(i) for i in range(cs.getSize())]
    names = [c.getName() for c in coords]
    ms = model.getMuscles()
    muscles = [ms.get(i) for i in range(ms.getSize())]
    poses = go.random_poses(model, coords, names, a.poses, 20160035)
    t0 = time.time()
    used = []
    for q in poses:
        u, _, _, _ = go.evaluate(model, state, coords, muscles, q)
        used.append(u)
    t_osim = time.time() - t0
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
        json.dump({"coordinates": names, "poses": used}, f)
        pose_file = f.name
    target = os.environ.get("CARGO_TARGET_DIR", os.path.join(repo, "target"))
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "paleomech-osim", "--example",
                    "paths_at_poses"], cwd=repo, check=True)
    out = subprocess.run([os.path.join(target, "release", "examples", "paths_at_poses"),
                          os.path.join(repo, MODEL), pose_file], cwd=repo, check=True,
                         capture_output=True, text=True).stdout
    os.unlink(pose_file)
    ours = json.loads(out)
    print("Rajagopal2016, %d poses, %d muscles x %d coordinates" % (a.poses, len(muscles), len(coords)))
    print("OpenSim 4.6 (Python API): %.2f s (%.1f ms per pose)" % (t_osim, 1e3 * t_osim / a.poses))
    print("Paleomech: %.4f s (%.3f ms per pose)" % (ours["seconds"], 1e3 * ours["seconds"] / a.poses))
    print("ratio OpenSim / Paleomech: %.0fx" % (t_osim / ours["seconds"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
