"""Numbers identical to the Rust API's: the wheel against the `paleomech` command built from the
same sources (lengths and moment arms of `paleomech moment-arms`, the results.json of
`paleomech run`, the samples and summary of `paleomech sweep`), compared with ==, not a
tolerance."""

import csv
import json
import subprocess

import numpy as np
import pytest

import paleomech


def write_radian_motion(path, model, poses):
    """An OpenSim storage in radians with every coordinate, values written with repr (exact)."""
    lines = ["poses", "version=1", f"nRows={len(poses)}", f"nColumns={len(model.coordinates) + 1}",
             "inDegrees=no", "endheader", "\t".join(["time", *model.coordinates])]
    for i, q in enumerate(poses):
        lines.append("\t".join([repr(0.01 * i), *(repr(float(v)) for v in q)]))
    path.write_text("\n".join(lines) + "\n")


def cli_table(paleomech_bin, model_path, motion, out, coordinates):
    subprocess.run([str(paleomech_bin), "moment-arms", str(model_path), "--motion", str(motion),
                    "--out", str(out), "--coordinates", ",".join(coordinates)],
                   check=True, capture_output=True, text=True)
    with open(out, newline="") as f:
        return list(csv.DictReader(f))


@pytest.mark.parametrize(
    "path, loader",
    [
        ("scenes/ostrich/model/Rankin2016_Ostrich.osim", paleomech.Model.from_osim),
        ("scenes/human", paleomech.Model.from_scene),
        ("scenes/examples/minimal_study", paleomech.Model.from_scene),
    ],
)
def test_lengths_and_moment_arms_equal_the_cli(paleomech_bin, repo, tmp_path, path, loader):
    model = loader(repo / path)
    poses = model.random_poses(12, seed=20)
    motion = tmp_path / "poses.sto"
    write_radian_motion(motion, model, poses)
    # The poses as the command reads them (the same reader, exposed on the model).
    _, read = model.read_motion(motion)
    np.testing.assert_array_equal(read, poses)
    # Every unlocked coordinate for every muscle (the command's default lists only those each
    # muscle crosses), so that the whole arrays are compared.
    unlocked = [c for c, locked in zip(model.coordinates, model.locked) if not locked]
    rows = cli_table(paleomech_bin, repo / path, motion, tmp_path / "ma.csv", unlocked)
    lengths, arms = model.lengths_and_moment_arms(poses)
    muscles = {m: i for i, m in enumerate(model.muscles)}
    coords = {c: k for k, c in enumerate(model.coordinates)}
    assert rows, "the command wrote no rows"
    assert len(rows) == len(poses) * len(model.muscles) * len(unlocked)
    for r in rows:
        f, i, k = int(r["frame"]), muscles[r["muscle"]], coords[r["coordinate"]]
        assert float(r["length_m"]) == lengths[f, i], r
        assert float(r["moment_arm_m"]) == arms[f, i, k], r


def test_run_study_equals_results_json(paleomech_bin, repo, tmp_path):
    scene = repo / "scenes/examples/minimal_study"
    out = tmp_path / "run"
    subprocess.run([str(paleomech_bin), "run", str(scene), "--out", str(out), "--no-recording"],
                   check=True, capture_output=True, text=True)
    expected = json.loads((out / "results.json").read_text())
    got = paleomech.run_study(scene)
    assert got == expected
    assert any(c.get("replay") for c in got["combinations"]), "replays are part of results.json"
    frame = paleomech.to_pandas(got)
    assert len(frame) == len(expected["combinations"])


def test_sweep_equals_the_command(paleomech_bin, repo, tmp_path):
    scene = repo / "scenes/examples/one_joint"
    cli_out = tmp_path / "cli"
    subprocess.run([str(paleomech_bin), "sweep", str(scene), "--samples", "16", "--design", "lhs",
                    "--seed", "5", "--out", str(cli_out)], check=True, capture_output=True, text=True)
    result = paleomech.sweep(scene, samples=16, design="lhs", seed=5, out=tmp_path / "py")
    assert (tmp_path / "py" / "samples.csv").read_bytes() == (cli_out / "samples.csv").read_bytes()
    assert result.summary == json.loads((cli_out / "summary.json").read_text())
    assert result.summary["n_samples"] == 16 and len(result.rows) == 16
    frame = result.to_pandas()
    assert frame.shape[0] == 16
    grf = [c for c in frame.columns if c.endswith("/max_vertical_grf_bw")]
    assert grf and frame[grf[0]].notna().all()


def test_sweep_errors_are_study_errors(repo, tmp_path):
    with pytest.raises(paleomech.StudyError, match="declares no parameters"):
        paleomech.sweep(repo / "scenes/examples/minimal_study", samples=4, out=tmp_path / "s")
