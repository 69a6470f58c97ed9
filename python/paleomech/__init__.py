"""Paleomech from Python: musculoskeletal models of extinct (and living) animals.

The numbers are the Rust engine's, bit for bit (the same code as the ``paleomech`` command):

>>> import paleomech
>>> model = paleomech.Model.from_osim("scenes/ostrich/model/Rankin2016_Ostrich.osim")
>>> q = model.default_pose                      # (n_coords,), rad or m
>>> model.lengths(q).shape                      # (n_muscles,), m
>>> model.moment_arms(model.random_poses(1000)).shape   # (1000, n_muscles, n_coords), m
>>> results = paleomech.run_study("scenes/coelophysis")   # results.json as dicts
>>> paleomech.to_pandas(results)                # one row per posture × strength variant

Units are SI throughout: coordinates in radians (rotations) or metres (translations), lengths
and moment arms in metres, forces in newtons, loads in body weights. Coordinates, muscles and
bodies are in ``model.coordinates``, ``model.muscles`` and ``model.bodies`` order.
"""

from __future__ import annotations

import csv
import json
import os
import tempfile
from dataclasses import dataclass
from typing import Any, Sequence

from ._native import (
    InputError,
    Model,
    ModelError,
    PaleomechError,
    SceneError,
    StudyError,
    __version__,
    run_study,
)
from ._native import sweep as _sweep

__all__ = [
    "InputError",
    "Model",
    "ModelError",
    "PaleomechError",
    "SceneError",
    "StudyError",
    "SweepResult",
    "__version__",
    "run_study",
    "sweep",
    "to_pandas",
]

#: Columns of ``to_pandas(results)``, after ``posture`` and ``variant``.
COMBINATION_COLUMNS = (
    "max_vertical_grf_bw",
    "weak_link",
    "weak_link_by_activation",
    "speed_m_s",
    "error",
)


def _pandas():
    try:
        import pandas
    except ImportError as e:  # pragma: no cover - exercised only without pandas
        raise ImportError(
            "to_pandas needs pandas: pip install pandas (or pip install 'paleomech[pandas]')"
        ) from e
    return pandas


def to_pandas(results: dict[str, Any] | list[dict[str, Any]]):
    """One row per study combination (posture × strength variant) as a pandas DataFrame.

    ``results`` is what ``run_study`` returns (its ``combinations`` are used) or the list that
    ``Model.max_load`` returns. Columns: ``posture``, ``variant``, then ``COMBINATION_COLUMNS``
    (missing values as None/NaN), then one ``activation/<muscle>`` column per muscle.
    """
    pandas = _pandas()
    combinations = results["combinations"] if isinstance(results, dict) else results
    rows = []
    for c in combinations:
        row = {"posture": c.get("posture"), "variant": c.get("variant")}
        for k in COMBINATION_COLUMNS:
            row[k] = c.get(k)
        for muscle, a in (c.get("activations") or {}).items():
            row[f"activation/{muscle}"] = a
        rows.append(row)
    return pandas.DataFrame(rows)


@dataclass(frozen=True)
class SweepResult:
    """The files of a sweep, read back.

    ``out`` is the folder ``paleomech sweep`` wrote (samples.csv, summary.json, sweep.json and
    the SVG plots); ``summary`` is summary.json (``{scene_hash, seed, design, n_samples,
    outputs: {name: {mean, sd, q05, q50, q95, n}}, failures, sobol}``); ``rows`` are the rows of
    samples.csv as dicts of strings (one per sample: every parameter and every output of every
    combination, named ``<posture>/<variant>/<output>``).
    """

    out: str
    summary: dict[str, Any]
    rows: list[dict[str, str]]

    def to_pandas(self):
        """samples.csv as a pandas DataFrame (numbers parsed, empty cells as NaN)."""
        return _pandas().read_csv(os.path.join(self.out, "samples.csv"))


def sweep(
    scene: str | os.PathLike[str],
    *,
    samples: int = 100,
    design: str = "lhs",
    seed: int = 1,
    out: str | os.PathLike[str] | None = None,
    params: Sequence[str] = (),
    combinations: Sequence[str] = (),
    grid: Sequence[str] = (),
    bootstrap: int = 200,
) -> SweepResult:
    """Runs ``paleomech sweep SCENE --samples N --design D --seed S`` in this process.

    The arguments are the command's flags (``grid`` entries as ``name=lo:hi:n``; ``params`` and
    ``combinations`` restrict what varies and what is solved). The files go to ``out`` (default:
    a new temporary folder, kept) and are read back into a ``SweepResult``. The same seed gives
    bit-identical samples for any thread count, as with the command. Raises StudyError (the
    command's message) when the sweep cannot run.
    """
    folder = os.fspath(out) if out is not None else tempfile.mkdtemp(prefix="paleomech-sweep-")
    done = _sweep(
        os.fspath(scene),
        folder,
        samples=samples,
        design=design,
        seed=seed,
        params=list(params),
        combinations=list(combinations),
        grid=list(grid),
        bootstrap=bootstrap,
    )
    folder = os.fspath(done)
    with open(os.path.join(folder, "summary.json"), encoding="utf-8") as f:
        summary = json.load(f)
    with open(os.path.join(folder, "samples.csv"), encoding="utf-8", newline="") as f:
        rows = list(csv.DictReader(f))
    return SweepResult(out=folder, summary=summary, rows=rows)
