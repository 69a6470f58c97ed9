"""Muscle lengths and every moment arm, per pose, side by side: MyoLeg in MuJoCo and Rajagopal 2016
in Paleomech, same pose count, interleaved repetitions, timed in the same run.

MuJoCo: MyoLeg (myo-sim's bilateral legs fragment: the 80 Rajagopal muscles converted to MuJoCo,
324 wrap elements, 28 joints) at N poses uniform in the limited joint ranges, the dependent knee
joints following their joint-equality polynomials; per pose `mj_kinematics + mj_comPos +
mj_tendon` (tendon lengths and the full tendon Jacobian `ten_J`, whose rows are the moment
arms), called from Python on one thread (the three calls' binding overhead is included).

Paleomech: `plugins/osim/examples/paths_at_poses.rs` (release build, this script builds it) on
Rajagopal 2016 (80 muscles x 39 coordinates, OpenSim wrap mode as imported) at N poses uniform
in the coordinate ranges: `PathModel::evaluate_values` per pose on one thread (lengths and the
virtual-work moment arms of every muscle about every coordinate), and `PathModel::evaluate_many`
over all N poses on a rayon pool of 1 and of 2 threads. The examples' timers exclude model import.

Also Paleomech with the model switched to exact-geodesic wrapping (`--geodesic`), the algorithm
family MuJoCo uses, for reference (the ratio line is OpenSim mode, as imported), and Paleomech on
the very file MuJoCo times: `tests/data/mujoco/myolegs.xml` (myo-sim 0.2.3's MyoLeg, imported with
`import_mjcf`, MuJoCo wrap mode; its lengths and moment arms equal MuJoCo's to 1e-15 m,
plugins/mujoco/tests/import_live.rs) at N poses of its own sampler, printed as
`ratio_paleomech_myoleg_over_mujoco`.

Each repetition runs MuJoCo, then Paleomech single thread (both wrap modes), then the batch API
on 1 and 2 threads;
the summary reports the minimum over repetitions of each, and the last line is
`ratio_paleomech_over_mujoco: X` (Paleomech single thread / MuJoCo, minima).

Usage (repository root): python3 benches/mujoco_paths.py [--poses 1000] [--repetitions 7]
Without `mujoco` importable it makes a virtual environment (~/.cache/paleomech-mujoco-venv,
override with PALEOMECH_MUJOCO_VENV) with the pinned packages below and re-runs itself there.
"""

import argparse
import json
import os
import subprocess
import sys
import time

PINS = ["mujoco==4.1.0", "myo-sim==0.2.3", "numpy==2.4.6"]
HERE = os.path.dirname(os.path.abspath(__file__))
MODEL = "tests/data/opensim/Rajagopal2016.osim"
MYOLEG = "tests/data/mujoco/myolegs.xml"
SEED = 20160035


def ensure_mujoco():
    """Re-executes this script in a virtual environment with the pinned packages when the
    current interpreter lacks them (or has other versions)."""
    try:
        import mujoco  # noqa: F401
        import myo_sim  # noqa: F401
        from importlib.metadata import version

        if [f"{p.split('==')[0]}=={version(p.split('==')[0])}" for p in PINS] == PINS:
            return
    except ImportError:
        pass
    if os.environ.get("PALEOMECH_MUJOCO_REEXEC"):
        sys.exit("mujoco_paths.py: the virtual environment does not provide " + " ".join(PINS))
    venv = os.environ.get("PALEOMECH_MUJOCO_VENV",
                          os.path.expanduser("~/.cache/paleomech-mujoco-venv"))
    python = os.path.join(venv, "bin", "python")
    if not os.path.exists(python):
        subprocess.run([sys.executable, "-m", "venv", venv], check=True)
    subprocess.run([python, "-m", "pip", "install", "--quiet"] + PINS, check=True)
    env = dict(os.environ, PALEOMECH_MUJOCO_REEXEC="1")
    os.execve(python, [python, os.path.abspath(__file__)] + sys.argv[1:], env)


def myoleg():
    """The compiled MyoLeg model (bare bilateral legs fragment)."""
    import warnings

    import myo_sim

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return myo_sim.FRAGMENT_SPEC_BUILDERS["myolegs"]().compile()


def mujoco_poses(m, n, seed):
    """n qpos vectors: limited hinge and slide joints uniform in their ranges, then every joint
    equality q1 = q1ref + poly(q2 − q2ref) applied (the dependent knee joints)."""
    import mujoco
    import numpy as np

    rng = np.random.default_rng(seed)
    free = {mujoco.mjtJoint.mjJNT_HINGE, mujoco.mjtJoint.mjJNT_SLIDE}
    poses = []
    for _ in range(n):
        q = m.qpos0.copy()
        for j in range(m.njnt):
            if m.jnt_type[j] in free and m.jnt_limited[j]:
                lo, hi = m.jnt_range[j]
                q[m.jnt_qposadr[j]] = rng.uniform(lo, hi)
        for e in range(m.neq):
            if m.eq_type[e] != mujoco.mjtEq.mjEQ_JOINT or m.eq_obj2id[e] < 0:
                continue
            a1 = m.jnt_qposadr[m.eq_obj1id[e]]
            a2 = m.jnt_qposadr[m.eq_obj2id[e]]
            c = m.eq_data[e]
            x = q[a2] - m.qpos0[a2]
            q[a1] = m.qpos0[a1] + c[0] + x * (c[1] + x * (c[2] + x * (c[3] + x * c[4])))
        poses.append(q)
    return poses


def time_mujoco(m, d, poses):
    """Seconds for lengths + tendon Jacobian at every pose (one thread)."""
    import mujoco

    kin, com, ten = mujoco.mj_kinematics, mujoco.mj_comPos, mujoco.mj_tendon
    qpos = d.qpos
    start = time.perf_counter()
    for q in poses:
        qpos[:] = q
        kin(m, d)
        com(m, d)
        ten(m, d)
    return time.perf_counter() - start


def build_paleomech(repo):
    """Builds the timing example (release) and returns its path."""
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "paleomech-osim", "--example",
                    "paths_at_poses"], cwd=repo, check=True)
    target = os.environ.get("CARGO_TARGET_DIR", os.path.join(repo, "target"))
    return os.path.join(target, "release", "examples", "paths_at_poses")


def time_paleomech(exe, repo, n, api, threads=1, geodesic=False, model=MODEL):
    """The example's report for n random poses with `api`: seconds = the fastest of three passes
    in one process (model import excluded; the first pass warms caches and buffers)."""
    out = subprocess.run([exe, os.path.join(repo, model), "--poses", str(n), "--seed", str(SEED),
                          "--api", api, "--threads", str(threads), "--repeat", "3"]
                         + (["--geodesic"] if geodesic else []),
                         cwd=repo, check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repo", default=os.path.join(HERE, ".."))
    ap.add_argument("--poses", type=int, default=1000)
    ap.add_argument("--repetitions", type=int, default=7)
    a = ap.parse_args()
    ensure_mujoco()
    import mujoco

    repo = os.path.abspath(a.repo)
    exe = build_paleomech(repo)
    m = myoleg()
    d = mujoco.MjData(m)
    poses = mujoco_poses(m, a.poses, SEED)
    time_mujoco(m, d, poses[: min(100, a.poses)])  # warm-up
    print("MyoLeg (MuJoCo %s): %d tendons, %d wrap elements, %d joints; Rajagopal2016 (Paleomech): "
          "80 muscles x 39 coordinates; %d poses, %d repetitions, interleaved"
          % (mujoco.__version__, m.ntendon, m.nwrap, m.njnt, a.poses, a.repetitions))
    runs = {"mujoco": [], "paleomech": [], "geodesic": [], "batch1": [], "batch2": [],
            "myoleg": []}
    for r in range(a.repetitions):
        t = [time_mujoco(m, d, poses),
             time_paleomech(exe, repo, a.poses, "values")["seconds"],
             time_paleomech(exe, repo, a.poses, "values", geodesic=True)["seconds"],
             time_paleomech(exe, repo, a.poses, "batch", 1)["seconds"],
             time_paleomech(exe, repo, a.poses, "batch", 2)["seconds"],
             time_paleomech(exe, repo, a.poses, "values", model=MYOLEG)["seconds"]]
        for k, v in zip(runs, t):
            runs[k].append(v)
        print("rep %d: MuJoCo %.1f us/pose; Paleomech %.1f us/pose (geodesic wrapping %.1f), "
              "batch %.1f us/pose on 1 thread, %.1f on 2; MyoLeg imported in Paleomech %.1f"
              % (r, *(1e6 * v / a.poses for v in t)))
    best = {k: 1e6 * min(v) / a.poses for k, v in runs.items()}
    print("minimum over repetitions, per pose: MuJoCo %.1f us; Paleomech %.1f us single thread "
          "(%.1f us with geodesic wrapping), batch %.1f us on 1 thread, %.1f us on 2 threads; "
          "the same MyoLeg file imported into Paleomech (MuJoCo wrap mode) %.1f us single thread"
          % tuple(best[k] for k in runs))
    print("ratio_paleomech_myoleg_over_mujoco: %.2f (the same model on both sides)"
          % (best["myoleg"] / best["mujoco"]))
    print("ratio_paleomech_geodesic_over_mujoco: %.2f" % (best["geodesic"] / best["mujoco"]))
    print("ratio_paleomech_batch2_over_mujoco: %.2f" % (best["batch2"] / best["mujoco"]))
    print("ratio_paleomech_over_mujoco: %.2f" % (best["paleomech"] / best["mujoco"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
