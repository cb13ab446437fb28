"""Parameter sweeps: grids, outcomes, a process pool, a real Dask cluster, faults and resume."""

from __future__ import annotations

import math
import os
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pandas as pd
import pytest

import kneelig
from kneelig.sweep import case_id, expand_grid, sweep

FAST = {"t_end": 0.3, "rtol": 1e-6, "atol": 1e-8}
GRID = {
    "knee_flexion": list(np.deg2rad([40.0, 85.0])),
    "trunk_angle": list(np.deg2rad([10.0, 33.0])),
    "drop_height": [0.3, 0.6],
}


@pytest.fixture(scope="module")
def base() -> kneelig.Parameters:
    return kneelig.Parameters.paper(bone_contact=True)


@pytest.fixture(scope="module")
def serial(base) -> pd.DataFrame:
    return sweep(base, GRID, processes=1, **FAST)


def test_rows_and_outcomes(serial, base) -> None:
    assert len(serial) == 8
    assert list(serial["case_id"]) == [case_id(c) for c in expand_grid(GRID)]
    assert (serial["error"] == "").all() and (serial["status"] == 0).all()
    # one row reproduced by hand with simulate_landing
    row = serial.iloc[5]
    posture = np.array([np.deg2rad(30.0), row.knee_flexion - np.deg2rad(30.0), row.trunk_angle])
    result = kneelig.simulate_landing(base, row.drop_height, posture, **FAST)
    assert row.peak_ligament_strain == np.max(result.ligament_strain)
    assert row.final_theta2 == result.q[-1, 1]
    assert row.peak_grf_bw == pytest.approx(
        np.max(result.ground_reaction()[:, 1]) / (base.total_mass * base.gravity)
    )


def test_recovery_columns(base) -> None:
    frame = sweep(base, [{"drop_height": 0.5}], processes=1)
    assert bool(frame.recovered[0]) and 0.0 < frame.recovery_time[0] < 1.0


def test_process_pool_matches_serial(base, serial) -> None:
    parallel = sweep(base, GRID, processes=2, **FAST)
    pd.testing.assert_frame_equal(parallel, serial)


def test_dotted_parameters_and_subject(base) -> None:
    grid = [
        {"ligament.stiffness": 30_000.0, "mass": 60.0, "height": 1.60},
        {"muscles.damping": 120.0},
        {"torques.rate": -50.0},
    ]
    frame = sweep(base, grid, processes=1, **FAST)
    assert (frame["error"] == "").all()
    assert frame.loc[0, "mass"] == 60.0 and math.isnan(frame.loc[1, "mass"])


@pytest.mark.parametrize(
    ("grid", "name"),
    [
        ({}, "grid"),
        ([], "grid"),
        ({"drop_height": []}, "grid['drop_height']"),
        ({"knee_angle": [0.5]}, "grid['knee_angle']"),
        ({"drop_height": [0.5, math.nan]}, "grid['drop_height']"),
        ({"trunk_angle": [math.inf]}, "grid['trunk_angle']"),
        ({"ligament.colour": [1.0]}, "grid['ligament.colour']"),
    ],
)
def test_bad_grid(base, grid, name) -> None:
    with pytest.raises(kneelig.ParameterError) as info:
        sweep(base, grid, processes=1)
    assert info.value.name == name


def test_failed_landing_gives_a_row(base) -> None:
    frame = sweep(base, [{"drop_height": 0.5}, {"drop_height": -1.0}], processes=1, **FAST)
    assert frame.loc[0, "error"] == ""
    assert "drop_height" in frame.loc[1, "error"] and frame.loc[1, "status"] == -1
    assert math.isnan(frame.loc[1, "peak_ligament_strain"])


def test_resume_skips_finished_rows(base, serial, tmp_path) -> None:
    output = tmp_path / "sweep.csv"
    cases = expand_grid(GRID)
    sweep(base, cases[:3], processes=1, output=output, **FAST)
    # mark the finished rows, so that a recomputation would show
    text = output.read_text().replace(serial.message[0], "from the first run")
    output.write_text(text)
    calls = []
    resumed = sweep(
        base,
        GRID,
        processes=1,
        output=output,
        resume=True,
        progress=lambda done, total: calls.append(done),
        **FAST,
    )
    assert calls == [4, 5, 6, 7, 8]  # only the five missing cases ran
    assert (resumed.message.iloc[:3] == "from the first run").all()
    numeric = resumed.drop(columns=["message"])
    pd.testing.assert_frame_equal(numeric, serial.drop(columns=["message"]))


def test_cli_sweep_interrupted_then_resumed(tmp_path) -> None:
    """A real interruption: SIGINT the CLI mid-sweep, then --resume finishes the file."""
    output = tmp_path / "sweep.csv"
    argv = [
        sys.executable,
        "-m",
        "kneelig.cli",
        "sweep",
        "--drop-height",
        "0.3,0.4,0.5,0.6",
        "--knee-flexion",
        "40,60,85",
        "--trunk-angle",
        "10,33",
        "--t-end",
        "0.3",
        "--processes",
        "1",
        "--output",
        str(output),
        "--no-progress",
    ]
    process = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        if output.exists() and len(output.read_text().splitlines()) >= 4:
            break
        time.sleep(0.05)
    process.send_signal(signal.SIGINT)
    process.communicate(timeout=60)
    finished = len(output.read_text().splitlines()) - 1
    assert 3 <= finished < 24
    completed = subprocess.run([*argv, "--resume"], capture_output=True, text=True, timeout=300)
    assert completed.returncode == 0, completed.stderr
    frame = pd.read_csv(output)
    assert len(frame) == 24 and frame.case_id.is_unique
    assert f"resumed {finished} finished landings" in completed.stdout


# -- a real Dask cluster ----------------------------------------------------------------------
@pytest.fixture(scope="module")
def cluster():
    distributed = pytest.importorskip("dask.distributed")
    with (
        distributed.LocalCluster(
            n_workers=2,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,
            protocol="tcp",
        ) as local,
        distributed.Client(local) as client,
    ):
        yield client


def test_dask_cluster_matches_serial(cluster, base, serial) -> None:
    assert len(cluster.scheduler_info()["workers"]) == 2
    assert cluster.scheduler.address.startswith("tcp://127.0.0.1:")
    distributed = sweep(base, GRID, client=cluster, **FAST)
    pd.testing.assert_frame_equal(distributed, serial)


def test_dask_worker_killed_mid_sweep(cluster, base) -> None:
    grid = {"drop_height": list(np.linspace(0.2, 0.8, 10)), "trunk_angle": [0.2, 0.5]}
    options = {**FAST, "t_end": 1.0}
    reference = sweep(base, grid, processes=1, **options)
    pids = cluster.run(os.getpid)
    done: list[int] = []
    outcome: dict[str, pd.DataFrame] = {}

    def run() -> None:
        progress = lambda d, t: done.append(d)  # noqa: E731
        outcome["frame"] = sweep(base, grid, client=cluster, progress=progress, **options)

    thread = threading.Thread(target=run)
    thread.start()
    deadline = time.monotonic() + 60
    while not done and time.monotonic() < deadline:
        time.sleep(0.005)
    at_kill = len(done)
    os.kill(next(iter(pids.values())), signal.SIGKILL)  # the nanny restarts the worker
    thread.join(timeout=300)
    assert not thread.is_alive()
    assert 1 <= at_kill < 20, "the worker must die while landings are still running"
    pd.testing.assert_frame_equal(outcome["frame"], reference)
