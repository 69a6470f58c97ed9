"""Moment arms of the ostrich's hip muscles over its running trial, in a notebook's style.

Rankin et al. (2016)'s OpenSim ostrich and its running kinematics (shipped in
scenes/ostrich/model, see PROVENANCE.md there), imported by Paleomech with OpenSim's wrapping
algorithms. For every frame of the trial: the virtual-work moment arm r = -dL/dq of each muscle
about the right hip's extension coordinate; the figure shows the six muscles with the largest
mean |r|, and is saved as PNG.

    python python/examples/ostrich_running_moment_arms.py [--out ostrich_hip_moment_arms.png]
"""

import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")  # a file, no window
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import paleomech  # noqa: E402

REPO = pathlib.Path(__file__).resolve().parents[2]
MODEL = REPO / "scenes/ostrich/model/Rankin2016_Ostrich.osim"
TRIAL = REPO / "scenes/ostrich/model/motions/Ostrich_Run.mot"
COORDINATE = "R_hip_extension"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="ostrich_hip_moment_arms.png")
    args = parser.parse_args()

    model = paleomech.Model.from_osim(MODEL)
    time, poses = model.read_motion(TRIAL)  # s; (frames, coordinates), rad or m
    arms = model.moment_arms(poses)  # (frames, muscles, coordinates), m, in trial order
    k = model.coordinates.index(COORDINATE)
    hip = arms[:, :, k] * 100.0  # cm
    top = np.argsort(-np.abs(hip).mean(axis=0))[:6]

    fig, ax = plt.subplots(figsize=(7, 4))
    for i in top:
        ax.plot(time, hip[:, i], label=model.muscles[i])
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.set_xlabel("time in the running trial (s)")
    ax.set_ylabel(f"moment arm about {COORDINATE} (cm)")
    ax.set_title("Ostrich (Rankin et al. 2016), running: hip muscles")
    ax.legend(fontsize=8, ncol=2)
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"{len(time)} frames, {len(model.muscles)} muscles; largest mean |r| about "
          f"{COORDINATE}: {model.muscles[top[0]]} {np.abs(hip[:, top[0]]).mean():.2f} cm")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
