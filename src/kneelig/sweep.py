"""Sweep landing conditions: one simulated landing per grid point, in parallel, resumable.

:func:`sweep` runs one landing from a drop height per grid point and returns a
:class:`pandas.DataFrame` with one row per landing. It runs on all local cores by default (a
process pool) or on a Dask cluster when given a ``dask.distributed.Client``. Rows stream to a
CSV file as they finish, so an interrupted sweep loses nothing, and ``resume=True`` skips the
rows already in the file. A landing that fails gives a row with its error; it does not stop
the sweep.

Grid keys (values in SI units, angles in radians):

==========================  ==============================================================
``drop_height``             H [m]
``knee_flexion``            θ1 + θ2 at landing [rad] (θ1 kept, θ2 adjusted)
``trunk_angle``             θ3 at landing [rad]
``shank_angle``             θ1 at landing [rad] (kept from the base posture unless given)
``mass``, ``height``        the subject's body mass [kg] and height [m] (Winter's segments)
``"group.field"``           any other parameter by dotted name, e.g. ``"ligament.stiffness"``,
                            ``"muscles.damping"`` (a scalar sets all three), ``"gravity"``
==========================  ==============================================================
"""

from __future__ import annotations

import csv
import dataclasses
import hashlib
import itertools
import json
import math
import os
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from .anthropometry import winter_segments
from .errors import ParameterError
from .landing import PAPER_POSTURE, simulate_landing
from .parameters import Parameters
from .result import RECOVERY_TOLERANCE, SimulationResult

Case = dict[str, float]

POSTURE_KEYS = ("knee_flexion", "trunk_angle", "shank_angle")
SUBJECT_KEYS = ("mass", "height")
LANDING_KEYS = ("drop_height", *POSTURE_KEYS, *SUBJECT_KEYS)

OUTCOME_COLUMNS = (
    "peak_ligament_strain",
    "peak_ligament_force",
    "time_of_peak_strain",
    "peak_grf_bw",
    "recovered",
    "recovery_time",
    "final_theta1",
    "final_theta2",
    "final_theta3",
    "final_x",
    "status",
    "message",
    "error",
)
"""Outcome columns of a sweep's rows (besides ``case_id`` and the grid's own keys)."""


# -- the grid -------------------------------------------------------------------------------
def expand_grid(grid: Mapping[str, Sequence[float]] | Sequence[Mapping[str, float]]) -> list[Case]:
    """Cases of ``grid``: the product of a dict of lists, or a list of dicts as given.

    Raises
    ------
    ParameterError
        For an empty grid, an unknown key or a non-finite value (naming it).
    """
    if isinstance(grid, Mapping):
        if not grid:
            raise ParameterError("grid", "is empty; give at least one key with values")
        keys = list(grid)
        columns = []
        for key in keys:
            values = grid[key]
            if isinstance(values, str) or not isinstance(values, Iterable):
                raise ParameterError(f"grid[{key!r}]", f"must be a list of values, got {values!r}")
            values = list(values)
            if not values:
                raise ParameterError(f"grid[{key!r}]", "is empty")
            columns.append(values)
        cases = [dict(zip(keys, combo, strict=True)) for combo in itertools.product(*columns)]
    else:
        cases = [dict(case) for case in grid]
        if not cases:
            raise ParameterError("grid", "is empty; give at least one case")
    checked = []
    for case in cases:
        if not case:
            raise ParameterError("grid", "contains an empty case")
        checked.append({key: _check_value(key, value) for key, value in case.items()})
    return checked


def _check_value(key: str, value: Any) -> float:
    if not isinstance(key, str) or not (key in LANDING_KEYS or "." in key or key == "gravity"):
        raise ParameterError(
            f"grid[{key!r}]",
            f"unknown key; use one of {', '.join(LANDING_KEYS)}, 'gravity' or a dotted "
            "parameter name such as 'ligament.stiffness'",
        )
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"grid[{key!r}]", f"must be a real number, got {value!r}") from None
    if not math.isfinite(number):
        raise ParameterError(f"grid[{key!r}]", f"must be finite, got {number}")
    return number


def case_id(case: Case) -> str:
    """A stable identifier of a case (its keys and values), used to resume a sweep."""
    text = json.dumps({k: repr(float(v)) for k, v in sorted(case.items())})
    return hashlib.sha1(text.encode()).hexdigest()[:16]


def case_parameters(base: Parameters, case: Case) -> Parameters:
    """``base`` with the case's subject and dotted-name parameters applied."""
    parameters = base
    if "mass" in case or "height" in case:
        mass = case.get("mass", sum(s.mass for s in base.segments) / _WINTER_MASS_FRACTION)
        height = case.get("height", base.segments[0].length / _WINTER_SHANK_FRACTION)
        parameters = dataclasses.replace(parameters, segments=winter_segments(mass, height))
    for key, value in case.items():
        if key in LANDING_KEYS:
            continue
        parameters = _replace_dotted(parameters, key, value)
    return parameters


_WINTER_MASS_FRACTION = 2 * 0.0465 + 2 * 0.100 + 0.678
_WINTER_SHANK_FRACTION = 0.285 - 0.039


def _dotted_holder(parameters: Parameters, key: str) -> tuple[Any, str, str]:
    """The dataclass that a dotted grid key names, and the group and field names."""
    group, _, field = key.partition(".")
    holder = getattr(parameters, group, None) if group != "segments" else None
    if holder is None or not dataclasses.is_dataclass(holder) or "." in field:
        raise ParameterError(f"grid[{key!r}]", f"no parameter group {group!r} to set")
    names = {f.name for f in dataclasses.fields(holder)}
    if field not in names:
        raise ParameterError(
            f"grid[{key!r}]", f"{group} has no field {field!r}; it has {sorted(names)}"
        )
    return holder, group, field


def _replace_dotted(parameters: Parameters, key: str, value: float) -> Parameters:
    if key == "gravity":
        return dataclasses.replace(parameters, gravity=value)
    holder, group, field = _dotted_holder(parameters, key)
    current = getattr(holder, field)
    new = np.full(np.shape(current), value) if np.ndim(current) else value
    return dataclasses.replace(parameters, **{group: dataclasses.replace(holder, **{field: new})})


def case_posture(case: Case, base_posture: Sequence[float]) -> np.ndarray:
    """(θ1, θ2, θ3) [rad] of a case: the base posture with the case's posture keys applied."""
    theta1, theta2, theta3 = (float(a) for a in base_posture)
    knee = case.get("knee_flexion", theta1 + theta2)
    theta1 = case.get("shank_angle", theta1)
    return np.array([theta1, knee - theta1, case.get("trunk_angle", theta3)])


# -- one landing ----------------------------------------------------------------------------
def recovery_time(result: SimulationResult, tolerance: float = RECOVERY_TOLERANCE) -> float:
    """First time [s] from which every |θ_i| stays within ``tolerance`` [rad] (NaN if never)."""
    inside = np.all(np.abs(result.q[:, :3]) <= tolerance, axis=1)
    if not inside[-1]:
        return math.nan
    outside = np.flatnonzero(~inside)
    return float(result.t[0] if outside.size == 0 else result.t[outside[-1] + 1])


def run_case(base: Parameters, case: Case, settings: Mapping[str, Any]) -> dict[str, Any]:
    """Simulate one landing of a sweep and return its row (never raises for a failed landing)."""
    row: dict[str, Any] = {"case_id": case_id(case), **case}
    try:
        parameters = case_parameters(base, case)
        posture = case_posture(case, settings["posture"])
        height = case.get("drop_height", settings["drop_height"])
        result = simulate_landing(
            parameters,
            height,
            posture,
            knee=settings["knee"],
            initial_velocity=settings["initial_velocity"],
            t_end=settings["t_end"],
            **settings["simulate_options"],
        )
        strain = result.ligament_strain
        peak = int(np.argmax(strain))
        grf = result.ground_reaction()
        body_weight = parameters.total_mass * parameters.gravity
        row.update(
            peak_ligament_strain=float(strain[peak]),
            peak_ligament_force=float(np.max(result.ligament_force)),
            time_of_peak_strain=float(result.t[peak]),
            peak_grf_bw=float(np.max(grf[:, 1]) / body_weight),
            recovered=bool(result.recovered),
            recovery_time=recovery_time(result),
            final_theta1=float(result.q[-1, 0]),
            final_theta2=float(result.q[-1, 1]),
            final_theta3=float(result.q[-1, 2]),
            final_x=float(result.q[-1, 3]),
            status=int(result.status),
            message=result.message,
            error="",
        )
    except Exception as error:  # a failed landing becomes a row, it does not kill the sweep
        row.update({column: math.nan for column in OUTCOME_COLUMNS})
        row.update(recovered=False, status=-1, message="", error=f"{type(error).__name__}: {error}")
    return row


# -- the sweep ------------------------------------------------------------------------------
def sweep(
    base_parameters: Parameters,
    grid: Mapping[str, Sequence[float]] | Sequence[Mapping[str, float]],
    *,
    drop_height: float = 0.5,
    posture: Sequence[float] = PAPER_POSTURE,
    knee: str = "free",
    initial_velocity: str = "impulse",
    t_end: float = 1.0,
    client: Any = None,
    processes: int | None = None,
    output: str | Path | None = None,
    resume: bool = False,
    progress: Callable[[int, int], None] | None = None,
    **simulate_options: Any,
) -> pd.DataFrame:
    """Simulate a landing for each grid point and tabulate the outcomes.

    Parameters
    ----------
    base_parameters
        Parameters that each grid point modifies.
    grid
        A dict of lists (their product) or a list of dicts; keys in the module docstring.
    drop_height
        H [m] where the grid has no ``drop_height``.
    posture
        Base (θ1, θ2, θ3) at landing [rad]; the paper's (30°, 55°, 33°) by default.
    knee, initial_velocity
        As in :func:`kneelig.simulate_landing`.
    t_end
        Duration of each landing [s]; ``recovered`` is judged at its end.
    client
        A ``dask.distributed.Client``: run on its cluster (each landing retried up to 3 times if
        a worker dies). Default: a local process pool.
    processes
        Local worker processes (default: all cores; 1 runs serially in this process).
    output
        A CSV file that receives each row as it finishes.
    resume
        Skip the cases whose rows are already in ``output``.
    progress
        Called as ``progress(done, total)`` after each landing (the CLI's progress bar).
    **simulate_options
        Passed to :func:`kneelig.simulate` (``method``, ``rtol``, ``atol``, ...).

    Returns
    -------
    pandas.DataFrame
        One row per case, in grid order: ``case_id``, the grid's keys and
        :data:`OUTCOME_COLUMNS` (angles in rad, ``final_x`` in m, forces in N).
    """
    cases = expand_grid(grid)
    if not isinstance(base_parameters, Parameters):
        raise ParameterError("base_parameters", "must be a kneelig.Parameters")
    for key in dict.fromkeys(k for case in cases for k in case):
        if "." in key:
            _dotted_holder(base_parameters, key)
    if resume and output is None:
        raise ParameterError("resume", "needs an output file to resume from")
    if processes is not None and processes < 1:
        raise ParameterError("processes", f"must be >= 1, got {processes}")
    settings = {
        "drop_height": drop_height,
        "posture": tuple(float(a) for a in posture),
        "knee": knee,
        "initial_velocity": initial_velocity,
        "t_end": t_end,
        "simulate_options": simulate_options,
    }
    ids = [case_id(case) for case in cases]
    rows: dict[str, dict[str, Any]] = {}
    path = Path(output) if output is not None else None
    if path is not None and resume and path.exists():
        rows.update(_read_rows(path))
    elif path is not None and path.exists():
        path.unlink()
    pending = [case for case, cid in zip(cases, ids, strict=True) if cid not in rows]
    done, total = len(cases) - len(pending), len(cases)
    columns = ["case_id", *dict.fromkeys(k for case in cases for k in case), *OUTCOME_COLUMNS]
    for row in _execute(base_parameters, pending, settings, client, processes):
        rows[row["case_id"]] = row
        if path is not None:
            _append_row(path, row, columns)
        done += 1
        if progress is not None:
            progress(done, total)
    frame = pd.DataFrame([rows[cid] for cid in ids], columns=columns)
    return frame.reset_index(drop=True)


def _execute(
    base: Parameters,
    cases: list[Case],
    settings: Mapping[str, Any],
    client: Any,
    processes: int | None,
) -> Iterator[dict[str, Any]]:
    if not cases:
        return
    if client is not None:
        from dask.distributed import as_completed as dask_as_completed

        futures = [
            client.submit(run_case, base, case, settings, pure=False, retries=3) for case in cases
        ]
        for future in dask_as_completed(futures):  # type: ignore[no-untyped-call]
            yield future.result()
        return
    workers = processes if processes is not None else (os.cpu_count() or 1)
    if workers == 1 or len(cases) == 1:
        for case in cases:
            yield run_case(base, case, settings)
        return
    with ProcessPoolExecutor(max_workers=min(workers, len(cases))) as pool:
        futures = [pool.submit(run_case, base, case, settings) for case in cases]
        for future in as_completed(futures):
            yield future.result()


def _append_row(path: Path, row: Mapping[str, Any], columns: list[str]) -> None:
    new = not path.exists() or path.stat().st_size == 0
    with path.open("a", newline="", encoding="utf-8") as handle:
        writer = csv.DictWriter(handle, fieldnames=columns, extrasaction="ignore")
        if new:
            writer.writeheader()
        writer.writerow({k: repr(v) if isinstance(v, float) else v for k, v in row.items()})
        handle.flush()
        os.fsync(handle.fileno())


def _read_rows(path: Path) -> dict[str, dict[str, Any]]:
    """Rows of a (possibly interrupted) sweep file; a torn last line is dropped."""
    frame = pd.read_csv(path, keep_default_na=False, on_bad_lines="skip", dtype=str)
    rows = {}
    for record in frame.to_dict("records"):
        if not record.get("case_id") or len(record) != len(frame.columns):
            continue
        rows[str(record["case_id"])] = {k: _parse(k, v) for k, v in record.items()}
    return rows


def _parse(key: str, text: Any) -> Any:
    if key in ("case_id", "message", "error"):
        return "" if text is None else str(text)
    if key == "recovered":
        return str(text) == "True"
    if key == "status":
        return int(float(text))
    return float(text) if text not in ("", None) else math.nan
