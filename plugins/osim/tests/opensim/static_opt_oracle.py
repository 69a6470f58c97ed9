"""Differential-test oracle from OpenSim 4.6: StaticOptimization on the Rankin et al. (2016)
ostrich at the pose and load of `scenes/ostrich/scene.rhai` (posture 0, strength variant 0), at
load factor lambda = 1 (vertical GRF = 1 BW, ordinary gravity). Compared with Paleomech's
`solve_static` by `tests/ostrich_static_opt.rs`.

The problem built here is the scene's, term by term:

* Gravity: (0, -G, 0) with G = 9.81 m/s^2, the scene's `StudySpec.gravity` (the .osim itself
  says 9.80665; it is overridden). BW = total model mass x G.
* Pose: the frame of `model/motions/Ostrich_Run.mot` nearest t = 0.335 s (degrees -> radians for
  rotational coordinates, metres kept), locked coordinates at their default (= locked) value,
  every other coordinate not in the file at its default; then R_hip_extension is turned until the
  GRF point's ground x equals the whole-body COM x, with the algorithm of Paleomech's
  `loads::balance::balance_posture` (a 360-step scan of the coordinate's range, the sign-change
  bracket whose midpoint is closest to the starting value, bisection to 1e-12 rad), here with
  OpenSim's kinematics (`findStationLocationInGround`, `calcMassCenterPosition`). The solved
  pose is written to the output so the Rust test can check it equals its own (< 1e-6). The model
  has no coordinate coupler constraints (checked below).
* GRF: a PrescribedForce on R_pes, force (0, BW, 0) in ground, applied at the body-fixed point
  [0.1336, -0.0220, -0.0043] of R_pes (scene `ground_contact`).
* Reserves/residuals: CoordinateActuators `reserve_<coordinate>` with controls in (-inf, inf)
  on pelvis_tilt, pelvis_list, pelvis_rotation, pelvis_tx, pelvis_ty, pelvis_tz and every L_*
  coordinate (all unlocked), and on R_mtp_angle with optimal_force 738 and controls in
  [-1, 1] (|tau| <= 738 N m, cost (tau/738)^2 as in Paleomech's `Reserve { optimal_force: 738,
  cost_weight: 1 }`, OpenSim's own way to bound a reserve), and on R_hip_abduction, R_hip_rotation, R_knee_varus and R_knee_rotation
  with optimal_force 1 and controls (-inf, inf) (muscles cross these, so the cost tau^2 must be
  Paleomech's). The unbounded ones get optimal_force 1000 (`--reserve-optimal-force`),
  not Paleomech's 1: no muscle crosses those coordinates (the 6 pelvis DOFs move the whole
  tree rigidly, no left-leg muscles; checked: |moment arm| <= 1e-12, else the script stops),
  so their tau is fixed by equilibrium and their cost weight changes neither the activations
  nor tau -- but with optimal_force 1 their cost (~1514) swamps the muscles' (~3) and IPOPT
  stops with "Restoration failed" at most frames (activations off by up to 7e-3, 80 s); with
  1000 every frame converges at criterion 1e-8 in < 1 s.
* The model's own 9 CoordinateActuators (L_hip_ext ... L_mtp_ext, optimal_force 300, controls
  +-inf) are REMOVED: left in, they would add (tau/300)^2-cost actuators that Paleomech does not
  have. (No muscle crosses a left-leg joint, so the left-leg generalised forces are fixed by
  equilibrium and they would not change the activations, but they would split the reserve
  forces differently.) The model has no other non-muscle forces; this is checked.
* Muscles: the model's 34 Millard2012EquilibriumMuscles with their own max_isometric_force.
  StaticOptimization with use_muscle_physiology = false: muscle force = a x Fmax (no
  force-length/-velocity, no passive force), activation exponent 2, cost sum a^2 + sum x^2.
  Activation bounds are each muscle's min_control..max_control. NOTE: this model sets
  minimum_activation = 0.02 (and min_control = 0.02) on every muscle, not OpenSim's default
  0.01; the bound actually used is written to the output (`min_control`) so the Rust side can
  use the same one.
* Static pose: a coordinates file of 11 identical frames (t = 0 .. 0.1 s, radians; GCVSpline needs >= 6), no low-pass
  filter, so OpenSim's splined speeds and accelerations are 0. Locked coordinates are constrained
  in OpenSim and excluded from the acceleration constraints, as Paleomech drops them.
  Optimizer: convergence criterion 1e-8 (`--convergence`), 1000 iterations max. The middle
  frame is reported; `frame_spread` is the largest difference between frames (0 when every
  frame converged to the same point).
* Diagnostics, for the Rust test: OpenSim's moment arms (computeMomentArm) about every unlocked
  coordinate, the applied generalised forces (gravity + GRF, from InverseDynamicsSolver with
  only those two applying force) and OpenSim's own equilibrium residual of its answer.

Usage: python static_opt_oracle.py --repo /path/to/repo --out DIR/ostrich_static_opt.json

Output (JSON): opensim_version, gravity, body_weight, grf_point, balance_coordinate, coordinates
({name: value in rad or m}, every model coordinate), grf_com_offset (m), activations ({muscle:
a}), min_control / max_control ({muscle: bound}), fmax, reserve_forces ({reserve_<coordinate>:
tau in N m or N}), reserve_controls, moment_arms ({coordinate: [m per muscle, `muscles`
order]}), applied_generalised_force ({coordinate: N m or N}), opensim_equilibrium_residual,
seconds (wall time of the whole script), so_seconds (AnalyzeTool run only).
"""

import argparse
import json
import math
import os
import shutil
import sys
import tempfile
import time

import opensim as osim

MODEL = "scenes/ostrich/model/Rankin2016_Ostrich.osim"
MOTION = "scenes/ostrich/model/motions/Ostrich_Run.mot"
TIME = 0.335
GRAVITY = 9.81
CONTACT_BODY = "R_pes"
CONTACT_POINT = (0.1336, -0.0220, -0.0043)
BALANCE = "R_hip_extension"
UNBOUNDED_RESERVES = [
    "pelvis_tilt", "pelvis_list", "pelvis_rotation", "pelvis_tx", "pelvis_ty", "pelvis_tz",
    "L_hip_extension", "L_hip_abduction", "L_hip_rotation", "L_knee_angle", "L_knee_varus",
    "L_knee_rotation", "L_ankle_angle", "L_ankle_abduction", "L_mtp_angle",
]
# Locked by the scene (`lock(...)` in scenes/ostrich/scene.rhai), so locked here too (none since
# the rapier plugin maps two-rotation joints; L_ankle_abduction was locked before).
SCENE_LOCKED = []
BOUNDED_RESERVES = {"R_mtp_angle": 738.0}
# Unbounded reserves on the stance limb's non-sagittal coordinates (Rankin et al. 2016's setup;
# scenes/ostrich/scene.rhai). Muscles cross them, so their cost weight matters: optimal force 1
# and controls (-inf, inf), cost tau^2, as Paleomech's `Reserve { optimal_force: 1, cost_weight: 1 }`.
CROSSED_RESERVES = ["R_hip_abduction", "R_hip_rotation", "R_knee_varus", "R_knee_rotation"]
FRAMES = 11
DT = 0.01
CONVERGENCE = 1e-8
DECOUPLED_OPTIMAL_FORCE = 1000.0


def read_mot(path):
    """Returns (in_degrees, column names, rows) of an OpenSim storage file."""
    with open(path) as f:
        lines = f.read().splitlines()
    end = next(i for i, l in enumerate(lines) if l.strip().lower() == "endheader")
    in_degrees = any(l.strip().lower().startswith("indegrees=yes") for l in lines[:end])
    header = [h.strip() for h in lines[end + 1].strip().split("\t")]
    rows = [[float(v) for v in l.strip().split("\t")] for l in lines[end + 2:] if l.strip()]
    return in_degrees, header, rows


def nearest_row(times, t):
    """Index of the sample nearest t, the first of equally near ones (as the Rust SceneIo)."""
    best = 0
    for i, x in enumerate(times):
        if abs(x - t) < abs(times[best] - t):
            best = i
    return best


def build_model(repo, decoupled_force):
    """The .osim with gravity, GRF and reserves of the scene (see the module docs); the
    unbounded reserves get optimal force `decoupled_force`."""
    model = osim.Model(os.path.join(repo, MODEL))
    model.setGravity(osim.Vec3(0.0, -GRAVITY, 0.0))
    for name in SCENE_LOCKED:
        model.updCoordinateSet().get(name).setDefaultLocked(True)
    cs = model.getConstraintSet()
    enforced = [cs.get(i).getName() for i in range(cs.getSize())]
    if enforced:
        raise SystemExit("the model has constraints %s; the pose code assumes none" % enforced)
    fs = model.updForceSet()
    removed = []
    for i in reversed(range(fs.getSize())):
        f = fs.get(i)
        kind = f.getConcreteClassName()
        if kind == "CoordinateActuator":
            removed.append(f.getName())
            fs.remove(i)
        elif kind != "Millard2012EquilibriumMuscle":
            raise SystemExit("unexpected force %s (%s) in the model" % (f.getName(), kind))
    mass = sum(model.getBodySet().get(i).getMass() for i in range(model.getBodySet().getSize()))
    bw = mass * GRAVITY
    grf = osim.PrescribedForce("grf", model.getBodySet().get(CONTACT_BODY))
    grf.setForceIsInGlobalFrame(True)
    grf.setPointIsInGlobalFrame(False)
    grf.setForceFunctions(osim.Constant(0.0), osim.Constant(bw), osim.Constant(0.0))
    grf.setPointFunctions(*(osim.Constant(c) for c in CONTACT_POINT))
    model.addForce(grf)
    reserves = [(c, None, decoupled_force) for c in UNBOUNDED_RESERVES]
    reserves += [(c, None, 1.0) for c in CROSSED_RESERVES]
    # A bounded reserve as OpenSim sets one up: optimal_force = the bound, controls in [-1, 1]
    # (|tau| <= bound, cost (tau/bound)^2), as Paleomech's `ReserveSpec::effective_optimal_force`.
    reserves += [(c, 1.0, b) for c, b in BOUNDED_RESERVES.items()]
    for coord, bound, optimal_force in reserves:
        a = osim.CoordinateActuator(coord)
        a.setName("reserve_" + coord)
        a.setOptimalForce(optimal_force)
        a.setMinControl(-bound if bound is not None else -math.inf)
        a.setMaxControl(bound if bound is not None else math.inf)
        model.addForce(a)
    return model, mass, bw, sorted(removed), [("reserve_" + c) for c, _, _ in reserves]


def grf_com_offset(model, state, body, point):
    model.realizePosition(state)
    p = body.findStationLocationInGround(state, point)
    return p.get(0) - model.calcMassCenterPosition(state).get(0)


def balance(model, state, coord, body, point):
    """Paleomech's balance_posture with OpenSim kinematics; returns (value, offset)."""
    lo, hi = coord.getRangeMin(), coord.getRangeMax()
    start = coord.getValue(state)

    def f(x):
        coord.setValue(state, x, False)
        return grf_com_offset(model, state, body, point)

    def sign(v):
        return math.copysign(1.0, v)

    steps = 360
    best = None
    prev = (lo, f(lo))
    for i in range(1, steps + 1):
        x = lo + (hi - lo) * i / steps
        fx = f(x)
        if prev[1] == 0.0 or sign(prev[1]) != sign(fx):
            mid = 0.5 * (prev[0] + x)
            if best is None or abs(mid - start) < abs(0.5 * (best[0] + best[1]) - start):
                best = (prev[0], x)
        prev = (x, fx)
    if best is None:
        raise SystemExit("balance: no root of the GRF-COM offset over %s's range" % coord.getName())
    a, b = best
    fa = f(a)
    while b - a > 1e-12:
        m = 0.5 * (a + b)
        fm = f(m)
        if fm == 0.0:
            a = b = m
            break
        if sign(fm) == sign(fa):
            a, fa = m, fm
        else:
            b = m
    value = 0.5 * (a + b)
    return value, f(value)


def solve_pose(repo, model, state):
    """The scene's posture 0: coordinate values (model order) and the remaining offset."""
    cs = model.getCoordinateSet()
    coords = [cs.get(i) for i in range(cs.getSize())]
    names = [c.getName() for c in coords]
    in_deg, header, rows = read_mot(os.path.join(repo, MOTION))
    row = rows[nearest_row([r[0] for r in rows], TIME)]
    q = [c.getDefaultValue() for c in coords]
    for j, h in enumerate(header):
        if h in names:
            i = names.index(h)
            if coords[i].getDefaultLocked():
                continue  # a locked coordinate keeps its locked value, as in OpenSim
            v = row[j]
            if in_deg and coords[i].getMotionType() == 1:  # Rotational
                v = math.radians(v)
            q[i] = v
    for c, v in zip(coords, q):
        if not c.getDefaultLocked():
            c.setValue(state, v, False)
    body = model.getBodySet().get(CONTACT_BODY)
    point = osim.Vec3(*CONTACT_POINT)
    value, offset = balance(model, state, cs.get(BALANCE), body, point)
    q[names.index(BALANCE)] = value
    return names, q, offset, row[0]


def problem_matrices(model, state, names, q, muscles):
    """OpenSim's own view of the static problem at the pose, for diagnosis: for every unlocked
    coordinate, each muscle's moment arm (computeMomentArm, m) and the generalised force of the
    applied loads (gravity + GRF at lambda = 1; N m or N) = -tau of InverseDynamicsSolver at
    zero speeds and accelerations with only gravity and the GRF applying force. The latter is
    Paleomech's `tau_per_load` (sign convention of engine/src/optimize/problem.rs)."""
    cs = model.getCoordinateSet()
    coords = [cs.get(i) for i in range(cs.getSize())]
    for c, v in zip(coords, q):
        if not c.getDefaultLocked():
            c.setValue(state, v, False)
        c.setSpeedValue(state, 0.0)

    def uindex(c):
        c.setSpeedValue(state, 1.0)
        u = state.getU()
        hits = [j for j in range(u.size()) if u.get(j) != 0.0]
        c.setSpeedValue(state, 0.0)
        if len(hits) != 1:
            raise SystemExit("cannot find the mobility of %s" % c.getName())
        return hits[0]

    free = [c for c in coords if not c.getDefaultLocked()]
    u_of = {c.getName(): uindex(c) for c in free}
    model.realizePosition(state)
    arms = {c.getName(): [m.getGeometryPath().computeMomentArm(state, c) for m in muscles]
            for c in free}
    fs = model.getForceSet()
    for i in range(fs.getSize()):
        if fs.get(i).getName() != "grf":
            fs.get(i).setAppliesForce(state, False)
    model.realizeDynamics(state)
    tau = osim.InverseDynamicsSolver(model).solve(state, osim.Vector(state.getNU(), 0.0))
    applied = {n: -tau.get(u) for n, u in u_of.items()}
    for i in range(fs.getSize()):
        fs.get(i).setAppliesForce(state, True)
    return arms, applied


def write_coordinates(path, names, q):
    with open(path, "w") as f:
        f.write("static_pose\nversion=1\nnRows=%d\nnColumns=%d\ninDegrees=no\nendheader\n"
                % (FRAMES, len(names) + 1))
        f.write("time\t" + "\t".join(names) + "\n")
        for k in range(FRAMES):
            f.write("%.6f\t" % (k * DT) + "\t".join("%.17g" % v for v in q) + "\n")


def read_sto(path):
    """(column names, rows) of an OpenSim .sto result."""
    _, header, rows = read_mot(path)
    return header, rows


def run_static_optimization(model, names, q, workdir, convergence):
    coords_file = os.path.join(workdir, "static_pose.mot")
    write_coordinates(coords_file, names, q)
    t_end = (FRAMES - 1) * DT
    so = osim.StaticOptimization()
    so.setName("StaticOptimization")
    so.setStartTime(0.0)
    so.setEndTime(t_end)
    so.setUseModelForceSet(True)
    so.setActivationExponent(2.0)
    so.setUseMusclePhysiology(False)
    so.setConvergenceCriterion(convergence)
    so.setMaxIterations(1000)
    tool = osim.AnalyzeTool()
    tool.setName("ostrich")
    tool.getAnalysisSet().cloneAndAppend(so)
    tool.setModel(model)  # adds the tool's analyses to the model
    tool.setLowpassCutoffFrequency(-1)
    tool.setInitialTime(0.0)
    tool.setFinalTime(t_end)
    tool.setResultsDir(workdir)
    state = model.initSystem()
    tool.setStatesFromMotion(state, osim.Storage(coords_file), False)
    t0 = time.time()
    if not tool.run():
        raise SystemExit("AnalyzeTool.run() failed")
    seconds = time.time() - t0
    header, rows = read_sto(os.path.join(workdir, "ostrich_StaticOptimization_activation.sto"))
    fheader, frows = read_sto(os.path.join(workdir, "ostrich_StaticOptimization_force.sto"))
    if len(rows) != FRAMES or len(frows) != FRAMES:
        raise SystemExit("expected %d frames of results, got %d / %d" % (FRAMES, len(rows), len(frows)))
    mid = FRAMES // 2
    # Every frame is the same problem: they must agree (a sanity check of the static set-up).
    spread = max(abs(r[j] - rows[mid][j]) for r in rows for j in range(1, len(header)))
    return dict(zip(header[1:], rows[mid][1:])), dict(zip(fheader[1:], frows[mid][1:])), seconds, spread


def main():
    t_start = time.time()
    ap = argparse.ArgumentParser()
    ap.add_argument("--repo", default=os.path.join(os.path.dirname(__file__), "../../../.."))
    ap.add_argument("--out", required=True, help="output JSON file")
    ap.add_argument("--keep", help="keep OpenSim's working files in this folder")
    ap.add_argument("--reserve-optimal-force", type=float, default=DECOUPLED_OPTIMAL_FORCE,
                    help="optimal force of the unbounded reserves (default %(default)g)")
    ap.add_argument("--convergence", type=float, default=CONVERGENCE,
                    help="StaticOptimization optimizer_convergence_criterion")
    a = ap.parse_args()
    repo = os.path.abspath(a.repo)
    osim.Logger.setLevelString("warn")
    model, mass, bw, removed, reserve_names = build_model(repo, a.reserve_optimal_force)
    state = model.initSystem()
    names, q, offset, row_time = solve_pose(repo, model, state)
    ms = model.getMuscles()
    muscles = [ms.get(i) for i in range(ms.getSize())]
    arms, applied = problem_matrices(model, state, names, q, muscles)
    for c in UNBOUNDED_RESERVES:
        worst = max(abs(r) for r in arms[c])
        if worst > 1e-12:
            raise SystemExit("a muscle has a moment arm of %g m about %s: its reserve is not "
                             "decoupled, run with --reserve-optimal-force 1" % (worst, c))
    workdir = a.keep or tempfile.mkdtemp(prefix="paleomech_so_")
    os.makedirs(workdir, exist_ok=True)
    try:
        act, force, so_seconds, spread = run_static_optimization(model, names, q, workdir, a.convergence)
    finally:
        if not a.keep:
            shutil.rmtree(workdir, ignore_errors=True)
    activations = {m.getName(): act[m.getName()] for m in muscles}
    reserve_forces = {r: force[r] for r in reserve_names}
    reserve_controls = {r: act[r] for r in reserve_names if r in act}
    out = {
        "opensim_version": osim.GetVersionAndDate(),
        "model": MODEL,
        "motion": MOTION,
        "motion_time": row_time,
        "gravity": GRAVITY,
        "total_mass": mass,
        "body_weight": bw,
        "load_factor": 1.0,
        "grf_body": CONTACT_BODY,
        "grf_point": list(CONTACT_POINT),
        "balance_coordinate": BALANCE,
        "coordinates": dict(zip(names, q)),
        "coordinate_order": names,
        "grf_com_offset": offset,
        "activation_exponent": 2.0,
        "use_muscle_physiology": False,
        "removed_model_actuators": removed,
        "muscles": [m.getName() for m in muscles],
        "fmax": {m.getName(): m.getMaxIsometricForce() for m in muscles},
        "min_control": {m.getName(): m.getMinControl() for m in muscles},
        "max_control": {m.getName(): m.getMaxControl() for m in muscles},
        "activations": activations,
        "reserve_forces": reserve_forces,
        "reserve_controls": reserve_controls,
        "reserve_bounds": {("reserve_" + c): b for c, b in BOUNDED_RESERVES.items()},
        "frame_spread": spread,
        "convergence_criterion": a.convergence,
        "unbounded_reserve_optimal_force": a.reserve_optimal_force,
        "so_seconds": so_seconds,
        "seconds": time.time() - t_start,
    }
    # OpenSim's own equilibrium residual of its answer (N m or N per coordinate).
    fmax = [m.getMaxIsometricForce() for m in muscles]
    residual = {}
    for c, row in arms.items():
        r = applied[c] + sum(x * activations[m.getName()] * f for x, m, f in zip(row, muscles, fmax))
        r += reserve_forces.get("reserve_" + c, 0.0)
        residual[c] = r
    out["moment_arms"] = arms
    out["applied_generalised_force"] = applied
    out["opensim_equilibrium_residual"] = residual
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump(out, f, indent=1)
    worst = max(residual, key=lambda c: abs(residual[c]))
    print("ostrich static optimisation: %d muscles, R_hip_extension = %.6f deg, offset %.2e m, "
          "max activation %.4f, own max |residual| %.3e (%s), SO %.2f s, total %.2f s"
          % (len(muscles), math.degrees(q[names.index(BALANCE)]), offset,
             max(activations.values()), abs(residual[worst]), worst, so_seconds, out["seconds"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
