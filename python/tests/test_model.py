"""`paleomech.Model`: names, shapes, dtypes, units and the errors of bad input."""

import numpy as np
import pytest

import paleomech


def test_import_exposes_the_api():
    for name in ["Model", "run_study", "sweep", "to_pandas", "PaleomechError", "SceneError",
                 "ModelError", "InputError", "StudyError"]:
        assert hasattr(paleomech, name), name
    assert paleomech.__version__.count(".") == 2


def test_osim_model_names_and_shapes(ostrich):
    m = ostrich
    assert m.source == "osim" and m.wrap_mode == "opensim"
    n, k = len(m.muscles), len(m.coordinates)
    assert (n, k, len(m.bodies)) == (34, 27, 9)
    assert m.default_pose.shape == (k,) and m.default_pose.dtype == np.float64
    ranges = m.coordinate_ranges
    assert ranges.shape == (k, 2) and np.all(ranges[:, 0] <= ranges[:, 1])
    assert len(m.locked) == k
    assert m.total_mass > 0
    assert not m.has_study

    q = m.default_pose
    lengths, arms = m.lengths(q), m.moment_arms(q)
    assert lengths.shape == (n,) and lengths.dtype == np.float64
    assert arms.shape == (n, k) and arms.dtype == np.float64
    assert np.all(np.isfinite(lengths)) and np.all(lengths > 0)

    qs = m.random_poses(7, seed=3)
    assert qs.shape == (7, k)
    lb, ab = m.lengths_and_moment_arms(qs)
    assert lb.shape == (7, n) and ab.shape == (7, n, k)
    # Lists are accepted like arrays; one pose equals the first row of a batch.
    np.testing.assert_array_equal(m.lengths(list(qs[0])), lb[0])
    np.testing.assert_array_equal(m.moment_arms(qs[0]), ab[0])


def test_parallel_batch_equals_each_pose_alone(ostrich):
    qs = ostrich.random_poses(40, seed=11)
    lp, ap = ostrich.lengths_and_moment_arms(qs, parallel=True)
    for i in (0, 17, 39):
        np.testing.assert_array_equal(lp[i], ostrich.lengths(qs[i]))
        np.testing.assert_array_equal(ap[i], ostrich.moment_arms(qs[i]))


def test_moment_arms_are_the_negative_length_gradient(repo):
    # Virtual work: r = -dL/dq, checked by central differences about the right hip of the
    # Coelophysis (exact-geodesic wrapping, whose lengths are smooth; in OpenSim wrap mode,
    # lengths can have kinks where only the virtual-work value is defined).
    m = paleomech.Model.from_scene(repo / "scenes/coelophysis")
    assert m.wrap_mode == "geodesic"
    q = m.default_pose
    k = m.coordinates.index("r_hip_flexion")
    h = 1e-6
    qp, qm = q.copy(), q.copy()
    qp[k] += h
    qm[k] -= h
    fd = -(m.lengths(qp) - m.lengths(qm)) / (2 * h)
    np.testing.assert_allclose(m.moment_arms(q)[:, k], fd, atol=1e-7)
    assert np.abs(fd).max() > 1e-2


def test_scene_model_and_max_load(repo):
    m = paleomech.Model.from_scene(repo / "scenes/examples/minimal_study")
    assert m.source == "scene" and m.has_study
    combos = m.max_load()
    assert combos and all("max_vertical_grf_bw" in c for c in combos)
    first = combos[0]
    only = m.max_load(posture=first["posture"], variant=first["variant"])
    assert len(only) == 1
    assert only[0]["max_vertical_grf_bw"] == first["max_vertical_grf_bw"]
    frame = paleomech.to_pandas(combos)
    assert list(frame.columns[:3]) == ["posture", "variant", "max_vertical_grf_bw"]
    assert len(frame) == len(combos)
    with pytest.raises(paleomech.InputError, match="no posture 'nope'; the study has"):
        m.max_load(posture="nope")


def test_bad_poses_are_input_errors(ostrich):
    k = len(ostrich.coordinates)
    with pytest.raises(paleomech.InputError, match=rf"shape \(3,\); expected \({k},\)"):
        ostrich.lengths(np.zeros(3))
    with pytest.raises(paleomech.InputError, match=r"shape \(2, 2, 2\)"):
        ostrich.moment_arms(np.zeros((2, 2, 2)))
    q = ostrich.default_pose
    q[4] = np.inf
    with pytest.raises(paleomech.InputError, match=rf"q\[4\] \(coordinate {ostrich.coordinates[4]}\) is inf"):
        ostrich.lengths(q)
    qs = ostrich.random_poses(3)
    qs[2, 1] = np.nan
    with pytest.raises(paleomech.InputError, match=r"q\[2, 1\]"):
        ostrich.moment_arms(qs)
    with pytest.raises(ValueError):  # InputError is a ValueError
        ostrich.lengths("not numbers")


def test_scene_errors_carry_file_and_line(tmp_path):
    scene = tmp_path / "scene.rhai"
    scene.write_text('model("bad");\nbody("femur", #{ mass: -1.0 });\n')
    with pytest.raises(paleomech.SceneError) as e:
        paleomech.Model.from_scene(scene)
    assert f"{scene}:2:" in str(e.value)
    with pytest.raises(paleomech.SceneError, match="does not exist"):
        paleomech.Model.from_scene(tmp_path / "missing")
    with pytest.raises(paleomech.SceneError, match="use Model.from_osim"):
        paleomech.Model.from_scene(tmp_path / "x.osim")


def test_osim_errors_carry_file_and_line(tmp_path):
    bad = tmp_path / "bad.osim"
    bad.write_text('<?xml version="1.0"?>\n<OpenSimDocument Version="40000">\n<Model name="m">\n')
    with pytest.raises(paleomech.ModelError) as e:
        paleomech.Model.from_osim(bad)
    assert str(bad) in str(e.value)
    with pytest.raises(paleomech.ModelError, match="does not exist"):
        paleomech.Model.from_osim(tmp_path / "none.osim")


def test_mjcf_models_load_with_mujoco_wrapping(repo, tmp_path):
    myoleg = paleomech.Model.from_mjcf(repo / "tests/data/mujoco/myolegs.xml")
    assert myoleg.source == "mjcf"
    assert myoleg.wrap_mode == "mujoco"
    assert len(myoleg.muscles) == 80 and "knee_angle_r" in myoleg.coordinates
    r = myoleg.moment_arms(myoleg.default_pose)
    assert r.shape == (80, 28) and np.isfinite(r).all()
    assert any("glmax3_r" in w for w in myoleg.warnings)
    bad = tmp_path / "bad.xml"
    bad.write_text("<mujoco>\n  <worldbody>\n    <bdy/>\n  </worldbody>\n</mujoco>\n")
    with pytest.raises(paleomech.ModelError) as e:
        paleomech.Model.from_mjcf(bad)
    assert f"{bad}:3:5: unknown MJCF element <bdy>" in str(e.value)
    with pytest.raises(paleomech.ModelError, match="does not exist"):
        paleomech.Model.from_mjcf(tmp_path / "none.xml")


def test_a_model_without_study_has_no_max_load(ostrich):
    with pytest.raises(paleomech.StudyError, match="declares no study"):
        ostrich.max_load()
    assert issubclass(paleomech.StudyError, paleomech.PaleomechError)


def test_motion_reading_matches_the_file(ostrich, repo):
    time, poses = ostrich.read_motion(repo / "scenes/ostrich/model/motions/Ostrich_Run.mot")
    assert time.ndim == 1 and poses.shape == (time.shape[0], len(ostrich.coordinates))
    assert np.all(np.diff(time) > 0)
    with pytest.raises(paleomech.ModelError):
        ostrich.read_motion(repo / "README.md")
