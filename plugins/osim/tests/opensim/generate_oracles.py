"""Differential-test oracles from OpenSim 4.6: muscle lengths and moment arms at many poses.

For each shared model, writes <out>/<model>.json with the coordinate and muscle names, and for every
pose (processed in file order: OpenSim's wrapping keeps a warm start from the previous pose) the
coordinate values (SI), every muscle's getLength and every (muscle, coordinate)
computeMomentArm, and for muscles with more than one PathWrap the length of OpenSim's current
path (`current_path_length`), and `wrap_defects`: for the muscles whose current path shows an
OpenSim 4.6 cylinder-wrap defect (see `cylinder_wrap_defects`), which wraps and why. Poses: `--random` poses drawn uniformly inside the coordinate
ranges with a fixed seed (locked coordinates stay at their default; coupled coordinates follow their coupler),
then, for the ostrich, every `--stride`-th frame of Ostrich_Run*.mot.

Usage: python generate_oracles.py --repo /path/to/repo --out DIR [--random 50] [--stride 5]
"""

import argparse
import json
import math
import os
import sys
import time

import numpy as np
import opensim as osim

MODELS = [
    ("Rajagopal2016", "tests/data/opensim/Rajagopal2016.osim", []),
    ("gait2392_millard2012muscle", "tests/data/opensim/gait2392_millard2012muscle.osim", []),
    ("gait2392_thelen2003muscle", "tests/data/opensim/gait2392_thelen2003muscle.osim", []),
    ("arm26", "tests/data/opensim/arm26.osim", []),
    (
        "Rankin2016_Ostrich",
        "scenes/ostrich/model/Rankin2016_Ostrich.osim",
        ["scenes/ostrich/model/motions/Ostrich_Run.mot", "scenes/ostrich/model/motions/Ostrich_Run_coordinates.mot"],
    ),
]


def read_mot(path):
    """Returns (in_degrees, column names, rows) of an OpenSim storage file."""
    with open(path) as f:
        lines = f.read().splitlines()
    end = next(i for i, l in enumerate(lines) if l.strip().lower() == "endheader")
    in_degrees = any(l.strip().lower().startswith("indegrees=yes") for l in lines[:end])
    header = lines[end + 1].strip().split("\t")
    rows = [[float(v) for v in l.strip().split("\t")] for l in lines[end + 2:] if l.strip()]
    return in_degrees, [h.strip() for h in header], rows


def couplers(model):
    """(dependent name, independent name, OpenSim function) of every enforced coupler."""
    out = []
    cs = model.getConstraintSet()
    for i in range(cs.getSize()):
        c = osim.CoordinateCouplerConstraint.safeDownCast(cs.get(i))
        if c is None or not c.get_isEnforced():
            continue
        ind = c.getIndependentCoordinateNames()
        scale = osim.PropertyHelper.getValueDouble(c.getPropertyByName("scale_factor"))
        out.append((c.getDependentCoordinateName(), ind.get(0), c.getFunction(), scale))
    return out


def current_path_length(state, muscle):
    """Length of the muscle's current path as OpenSim reports it (getCurrentPath): straight
    segments between the points' locations in their parent frames, plus the stored wrap length
    of every wrap arc (consecutive wrap points of one wrap object)."""
    cp = muscle.getGeometryPath().getCurrentPath(state)
    length, prev = 0.0, None
    for i in range(cp.getSize()):
        p = cp.get(i)
        g = p.getParentFrame().findStationLocationInGround(state, p.getLocation(state))
        g = (g[0], g[1], g[2])
        w = osim.PathWrapPoint.safeDownCast(p)
        if prev is not None:
            pg, pw = prev
            if w is not None and pw is not None and pw.getWrapObject() is not None and \
                    w.getWrapObject() is not None and \
                    pw.getWrapObject().getName() == w.getWrapObject().getName():
                length += w.getWrapLength(state)
            else:
                length += math.dist(pg, g)
        prev = (g, w)
    return length


def cylinder_wraps(muscle):
    """{wrap object name: (radius, length, WrapObject)} of the muscle's PathWraps over active
    WrapCylinders (empty when it has none)."""
    out = {}
    ws = muscle.getGeometryPath().getWrapSet()
    for i in range(ws.getSize()):
        w = ws.get(i).getWrapObject()
        c = osim.WrapCylinder.safeDownCast(w)
        if c is not None and w.get_active():
            out[w.getName()] = (c.get_radius(), c.get_length(), w)
    return out


def helix(radius, angle, dz):
    return math.hypot(radius * angle, dz)


def cylinder_wrap_defects(state, muscle, cylinders, tol=1e-6):
    """Wraps over cylinders in the muscle's current path (getCurrentPath) that show one of the
    OpenSim 4.6 defects found with the ostrich, as a list of [wrap object name, overhang, arc]
    (empty when none does):
    - overhang: the larger |z| of the wrap's two tangent points (in the cylinder's own frame)
      over half the cylinder's length; > 1 means a tangent point lies beyond the cylinder's end,
      so the path is not a path on the cylinder (OpenSim returns noWrap only when *both* are
      beyond; with several wraps its tangency refinement can diverge to metres past the ends).
    - arc: which helix the stored wrap length (the second PathWrapPoint's getWrapLength) is,
      with θ_s the angle between the radial parts of the tangent points and Δz their height
      difference: "short" sqrt((Rθ_s)² + Δz²), "long" over 2π − θ_s, "extra_turn" over 2π + θ_s
      (a long wrap with a negative signed angle gets one full turn too many), or "neither".
    A wrap is listed when overhang > 1 or arc is "extra_turn" or "neither"."""
    cp = muscle.getGeometryPath().getCurrentPath(state)
    pts = []
    for i in range(cp.getSize()):
        w = osim.PathWrapPoint.safeDownCast(cp.get(i))
        if w is not None and w.getWrapObject() is not None:
            pts.append(w)
    out = []
    for a, b in zip(pts, pts[1:]):
        name = b.getWrapObject().getName()
        if a.getWrapObject().getName() != name or name not in cylinders:
            continue
        radius, length, obj = cylinders[name]
        x = obj.getTransform()
        ta = x.shiftBaseStationToFrame(a.getLocation(state))
        tb = x.shiftBaseStationToFrame(b.getLocation(state))
        ta, tb = (ta[0], ta[1], ta[2]), (tb[0], tb[1], tb[2])
        overhang = max(abs(ta[2]), abs(tb[2])) / (0.5 * length)
        theta = abs(math.atan2(ta[0] * tb[1] - ta[1] * tb[0], ta[0] * tb[0] + ta[1] * tb[1]))
        dz = tb[2] - ta[2]
        stored = b.getWrapLength(state)
        arc = "neither"
        for label, angle in (("short", theta), ("long", 2 * math.pi - theta),
                             ("extra_turn", 2 * math.pi + theta)):
            if abs(stored - helix(radius, angle, dz)) <= tol * max(stored, 1e-3):
                arc = label
                break
        if overhang > 1.0 or arc in ("extra_turn", "neither"):
            out.append([name, round(overhang, 4), arc])
    return out


def evaluate(model, state, coords, muscles, q, multi_wrap=None):
    """Sets q (OpenSim leaves locked coordinates at their locked value) and returns the
    coordinates actually used, the lengths, the moment arms and, for the muscles flagged in
    `multi_wrap` (more than one PathWrap), the length of OpenSim's own current path (None for
    the others). getLength and that path length differ when OpenSim 4.6 measures the straight
    segments between stale tangent points of an earlier multi-wrap pass."""
    for c, v in zip(coords, q):
        if not c.getLocked(state):
            c.setValue(state, v, False)
    model.realizePosition(state)
    used = [c.getValue(state) for c in coords]
    lengths = [m.getLength(state) for m in muscles]
    path_lengths = [current_path_length(state, m) if mw else None
                    for m, mw in zip(muscles, multi_wrap or [False] * len(muscles))]
    arms = [[m.getGeometryPath().computeMomentArm(state, c) for c in coords] for m in muscles]
    return used, lengths, arms, path_lengths


def random_poses(model, coords, names, n, seed):
    """n poses uniform in the coordinate ranges (locked coordinates at their default, coupled
    coordinates following their coupler), drawn with a fixed seed."""
    coupled = couplers(model)
    rng = np.random.default_rng(seed)
    poses = []
    for _ in range(n):
        q = []
        for c in coords:
            lo, hi = c.getRangeMin(), c.getRangeMax()
            u = rng.uniform(0.0, 1.0)
            q.append(c.getDefaultValue() if c.getDefaultLocked() else lo + u * (hi - lo))
        for dep, ind, f, scale in coupled:
            x = osim.Vector(1, q[names.index(ind)])
            q[names.index(dep)] = scale * f.calcValue(x)
        poses.append(q)
    return poses


def run_model(repo, name, rel, motions, n_random, stride, seed):
    t0 = time.time()
    model = osim.Model(os.path.join(repo, rel))
    state = model.initSystem()
    cs = model.getCoordinateSet()
    coords = [cs.get(i) for i in range(cs.getSize())]
    names = [c.getName() for c in coords]
    ms = model.getMuscles()
    muscles = [ms.get(i) for i in range(ms.getSize())]
    poses = [("random %d" % k, q)
             for k, q in enumerate(random_poses(model, coords, names, n_random, seed))]
    for mot in motions:
        in_deg, header, rows = read_mot(os.path.join(repo, mot))
        for r_i, row in enumerate(rows[::stride]):
            q = [c.getDefaultValue() for c in coords]
            for j, h in enumerate(header):
                key = h.split("/")[-2] if h.endswith("/value") else h
                if key in names:
                    i = names.index(key)
                    v = row[j]
                    if in_deg and coords[i].getMotionType() == 1:  # Rotational
                        v = math.radians(v)
                    q[i] = v
            poses.append(("%s t=%g" % (os.path.basename(mot), row[0]), q))
    multi_wrap = [m.getGeometryPath().getWrapSet().getSize() > 1 for m in muscles]
    cylinders = [cylinder_wraps(m) for m in muscles]
    out_poses = []
    for label, q in poses:
        used, lengths, arms, path_lengths = evaluate(model, state, coords, muscles, q, multi_wrap)
        # computeMomentArm works on a copy of the state: the current paths are those of q.
        defects = {}
        for m, cyl in zip(muscles, cylinders):
            if cyl:
                d = cylinder_wrap_defects(state, m, cyl)
                if d:
                    defects[m.getName()] = d
        out_poses.append({"label": label, "q": used, "length": lengths, "moment_arm": arms,
                          "path_length": path_lengths, "wrap_defects": defects})
    return {
        "model": name,
        "file": rel,
        "opensim_version": osim.GetVersionAndDate(),
        "seed": seed,
        "coordinates": names,
        "muscles": [m.getName() for m in muscles],
        "poses": out_poses,
        "seconds": time.time() - t0,
    }


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repo", default=os.path.join(os.path.dirname(__file__), "../../../.."))
    ap.add_argument("--out", required=True)
    ap.add_argument("--random", type=int, default=50)
    ap.add_argument("--stride", type=int, default=5)
    ap.add_argument("--seed", type=int, default=20160035)
    ap.add_argument("--only", default="")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    osim.Logger.setLevelString("warn")
    for name, rel, motions in MODELS:
        if a.only and name not in a.only.split(","):
            continue
        d = run_model(os.path.abspath(a.repo), name, rel, motions, a.random, a.stride, a.seed)
        with open(os.path.join(a.out, name + ".json"), "w") as f:
            json.dump(d, f)
        print("%s: %d poses, %d muscles, %d coordinates, %.1f s" % (
            name, len(d["poses"]), len(d["muscles"]), len(d["coordinates"]), d["seconds"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
