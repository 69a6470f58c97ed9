"""MuJoCo side of the live differential test of `paleomech export-mjcf`.

Usage: python evaluate.py MODEL.xml POSES.json OUT.json

POSES.json: {"coordinates": [names], "poses": [[value per coordinate], ...]} in the model's
coordinates (rad or m). Every MuJoCo joint named after a coordinate gets that value; every joint
that is `joint1` of a joint equality gets qpos0 + polycoef(u), u = its `joint2` value minus that
joint's qpos0 (the equality evaluated exactly, as the constraint solver would converge to);
other joints stay at qpos0. Then mj_kinematics, mj_comPos and mj_tendon.

OUT.json: qpos0 of every coordinate's joint; per muscle actuator its force and MuJoCo's L0 and
LT (from `lengthrange` and `range`: L0 = Δlengthrange / Δrange, LT = lengthrange0 − range0·L0);
per pose, per tendon the length (ten_length, m) and the moment arm about every
coordinate that has its own independent joint, r = -dL/dq = -(ten_J[dof(q)] + sum over the
equalities that follow q of ten_J[dof(dependent)] * dpoly/du), and the body poses (xpos, m;
xmat, row-major) of every body; per body its compiled mass, COM and inertia about the COM.
"""

import json
import sys

import mujoco
import numpy as np


def tendon_jacobian(m, d):
    """ten_J as a dense (ntendon, nv) array: MuJoCo stores it dense or in compressed rows
    (ten_J_rownnz / ten_J_rowadr / ten_J_colind, on the model in MuJoCo 4, on the data before)."""
    values = np.array(d.ten_J).ravel()
    rows = m if hasattr(m, "ten_J_rownnz") else d
    if not hasattr(rows, "ten_J_rownnz"):
        return values.reshape(m.ntendon, m.nv)
    dense = np.zeros((m.ntendon, m.nv))
    for t in range(m.ntendon):
        adr, nnz = rows.ten_J_rowadr[t], rows.ten_J_rownnz[t]
        dense[t, rows.ten_J_colind[adr:adr + nnz]] = values[adr:adr + nnz]
    return dense


def main():
    model_path, poses_path, out_path = sys.argv[1:4]
    m = mujoco.MjModel.from_xml_path(model_path)
    d = mujoco.MjData(m)
    spec = json.load(open(poses_path))
    names = spec["coordinates"]
    index = {n: i for i, n in enumerate(names)}
    joint = {mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j): j for j in range(m.njnt)}
    eqs = []
    for e in range(m.neq):
        if m.eq_type[e] != mujoco.mjtEq.mjEQ_JOINT:
            continue
        eqs.append((int(m.eq_obj1id[e]), int(m.eq_obj2id[e]), np.array(m.eq_data[e][:5])))
    dependent = {j1 for j1, _, _ in eqs}
    free = [n for n in names if n in joint and joint[n] not in dependent]
    tendons = [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_TENDON, t) for t in range(m.ntendon)]
    bodies = [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, b) for b in range(m.nbody)]
    out = {"tendons": tendons, "coordinates": free, "bodies": bodies, "poses": [],
           "qpos0": {n: float(m.qpos0[m.jnt_qposadr[joint[n]]]) for n in free},
           "muscles": []}
    for a in range(m.nu):
        if m.actuator_dyntype[a] != mujoco.mjtDyn.mjDYN_MUSCLE:
            continue
        r0, r1, force = m.actuator_gainprm[a][:3]
        lr0, lr1 = m.actuator_lengthrange[a]
        l0 = (lr1 - lr0) / (r1 - r0)
        out["muscles"].append({
            "name": mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_ACTUATOR, a),
            "force": float(force),
            "optimal_fibre_length": float(l0),
            "tendon_length": float(lr0 - r0 * l0),
        })
    for q in spec["poses"]:
        qpos = m.qpos0.copy()
        for n in free:
            qpos[m.jnt_qposadr[joint[n]]] = q[index[n]]
        slopes = []
        for j1, j2, c in eqs:
            u = qpos[m.jnt_qposadr[j2]] - m.qpos0[m.jnt_qposadr[j2]]
            qpos[m.jnt_qposadr[j1]] = m.qpos0[m.jnt_qposadr[j1]] + np.polyval(c[::-1], u)
            slopes.append(np.polyval(np.polyder(c[::-1]), u))
        d.qpos[:] = qpos
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        mujoco.mj_tendon(m, d)
        jac = tendon_jacobian(m, d)
        arms = []
        for n in free:
            col = jac[:, m.jnt_dofadr[joint[n]]].copy()
            for (j1, j2, _), s in zip(eqs, slopes):
                if j2 == joint[n]:
                    col += jac[:, m.jnt_dofadr[j1]] * s
            arms.append((-col).tolist())
        out["poses"].append({
            "lengths": np.array(d.ten_length).tolist(),
            "moment_arms": np.array(arms).T.tolist(),
            "xpos": np.array(d.xpos).tolist(),
            "xmat": np.array(d.xmat).tolist(),
        })
    # Compiled mass properties per body: mass (kg), COM in the body frame (m) and the inertia
    # about the COM in the body frame (kg m^2, row-major), from body_iquat and body_inertia.
    out["mass"] = []
    for b in range(m.nbody):
        r = np.zeros(9)
        mujoco.mju_quat2Mat(r, m.body_iquat[b])
        r = r.reshape(3, 3)
        out["mass"].append({
            "mass": float(m.body_mass[b]),
            "com": np.array(m.body_ipos[b]).tolist(),
            "inertia": (r @ np.diag(m.body_inertia[b]) @ r.T).ravel().tolist(),
        })
    json.dump(out, open(out_path, "w"))


if __name__ == "__main__":
    main()
