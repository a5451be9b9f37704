"""The sweep engine (pdnn_circuit.studies.sweep): plans, cells, storage and the Dask engine.

The closed loops are tiny (the paper's circle for 0.1 s: one sample, on the emulator), so
that the engine — not the circuit — is what these tests spend their time on. The clusters
are real: a LocalCluster of 2 worker processes shared by the module, one of 1 worker, and a
``dask scheduler`` with ``dask worker`` processes started as subprocesses on free localhost
ports (one of which is killed mid-sweep).
"""

from __future__ import annotations

import copy
import json
import math
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytest.importorskip("distributed")
pytest.importorskip("pyarrow")

from pdnn_circuit.studies.sweep import (  # noqa: E402
    SweepPlan, cell_hash, load_sweep, run_cell, run_sweep, sweep_from_mapping)

ROOT = Path(__file__).resolve().parents[2]

# 2 (r) × 2 (range) grid points × 2 draws = 8 cells; multiplier.range 0.05 on a raw
# programming cannot hold the QP's unit weights: those 4 cells raise (recorded errors)
TINY = {"scenario": "paper_circle", "duration": 0.1,
        "solver": {"backend": "emulator", "programming": "raw"},
        "axes": {"mpc.r": [0.1, 0.2], "circuit.multiplier.range": [1.0, 0.05]},
        "random": {"n": 2, "seed": 5, "circuit.seed": {"draw": 0},
                   "circuit.multiplier.gain_tol": {"uniform": [0.0, 0.01]}},
        "yield": {"target": 0.4, "x": "mpc.r"}}


def plan(**changes) -> SweepPlan:
    d = copy.deepcopy(TINY)
    d.update(changes)
    return sweep_from_mapping(d)


def table(res) -> bytes:
    """The result's table without the one column that measures the computer, as the bytes
    of its Arrow IPC stream (so NaN equals NaN only when the bits do)."""
    import pyarrow as pa

    t = res.to_arrow().drop_columns(["wall_time_s"])
    sink = pa.BufferOutputStream()
    with pa.ipc.new_stream(sink, t.schema) as w:
        w.write_table(t)
    return sink.getvalue().to_pybytes()


@pytest.fixture(scope="module")
def client2():
    from distributed import Client, LocalCluster

    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    client = Client(cluster)
    yield client
    client.close()
    cluster.close()


@pytest.fixture(scope="module")
def stored(client2, tmp_path_factory):
    """The tiny sweep run once on 2 workers, its cells stored: (result, out folder)."""
    out = tmp_path_factory.mktemp("sweep")
    return run_sweep(plan(), client=client2, out=out), out


@pytest.fixture(scope="module")
def serial():
    """The cells run one after the other in this process, no Dask: the reference."""
    p = plan()
    return p, [run_cell(c.scenario) for c in p.cells()]


# ------------------------------------------------------------------ plans (no engine)
def test_cells_enumerate_the_grid_times_the_draws():
    p = plan()
    cells = list(p.cells())
    assert p.n_cells == len(cells) == 8 and p.grid_size == 4
    assert [c.index for c in cells] == list(range(8))
    assert [c.draw for c in cells] == [0, 1] * 4
    assert [c.values["mpc.r"] for c in cells] == [0.1] * 4 + [0.2] * 4
    assert [c.values["circuit.multiplier.range"] for c in cells] == [1.0, 1.0, 0.05, 0.05] * 2
    assert [c.values["circuit.seed"] for c in cells] == [0, 1] * 4
    c = cells[5]
    assert c.scenario["mpc"]["r"] == 0.2 and c.scenario["circuit"]["multiplier"]["range"] == 1.0
    assert c.scenario["circuit"]["preset"] == "ideal" and c.scenario["duration"] == 0.1
    assert c.hash == cell_hash(c.scenario) and len({x.hash for x in cells}) == 8


def test_draws_do_not_depend_on_n_or_on_other_keys():
    a = [c.values for c in plan().cells()]
    d = copy.deepcopy(TINY)
    d["random"]["n"] = 5
    d["random"]["circuit.summer.gain_tol"] = {"loguniform": [1e-4, 1e-2]}
    b = [c.values for c in sweep_from_mapping(d).cells()]
    tol_a = [v["circuit.multiplier.gain_tol"] for v in a[:2]]
    tol_b = [v["circuit.multiplier.gain_tol"] for v in b[:2]]
    assert tol_a == tol_b and all(0 <= t < 0.01 for t in tol_a) and tol_a[0] != tol_a[1]
    assert all(1e-4 <= v["circuit.summer.gain_tol"] <= 1e-2 for v in b)


def test_grid_points_share_the_draws():
    cells = list(plan().cells())
    assert cells[0].values["circuit.multiplier.gain_tol"] == cells[6].values["circuit.multiplier.gain_tol"]


@pytest.mark.parametrize("change, key", [
    ({"axes": {"circuit.multiplier.gain_tl": [0.0]}}, "circuit.multiplier.gain_tl"),
    ({"axes": {"circuit.multiplier.gain_tol": [0.0, 1.5]}}, "circuit.multiplier.gain_tol"),
    ({"axes": {"mpc.N": []}}, "axes.\"mpc.N\""),
    ({"axes": {"robot.speed": [1]}}, "axes.\"robot.speed\""),
    ({"axes": {"mpc.N": [3, "five"]}}, "mpc.N"),
    ({"random": {"n": 0, "circuit.seed": {"draw": 0}}}, "random.n"),
    ({"random": {"n": 2, "circuit.seed": {"gauss": [0, 1]}}}, "random.\"circuit.seed\""),
    ({"random": {"n": 2, "circuit.multiplier.gain_tol": {"uniform": [0.02, 0.01]}}}, "uniform"),
    ({"yield": {"target": -1.0}}, "yield.target"),
    ({"yield": {"metric": "mean"}}, "yield.metric"),
    ({"yield": {"x": "circuit.preset"}}, "yield.x"),
    ({"durations": 3.0}, "durations"),
    ({"scenario": "no_such_scenario"}, "scenario"),
])
def test_bad_input_names_the_key(change, key):
    d = copy.deepcopy(TINY)
    d.pop("random")
    d["yield"].pop("x")
    d.update(change)
    with pytest.raises(ValueError) as exc:
        sweep_from_mapping(d)
    assert key in str(exc.value).splitlines()[0]


def test_a_sweep_file_resolves_its_scenario_beside_it(tmp_path):
    (tmp_path / "base.toml").write_text((ROOT / "sim" / "paper_circle.toml").read_text().replace(
        'preset = "ideal"', 'preset = "typical"'))
    (tmp_path / "s.toml").write_text('scenario = "base.toml"\nduration = 0.5\n[axes]\n"mpc.N" = [3, 4]\n')
    p = load_sweep(tmp_path / "s.toml")
    assert p.name == "s" and p.n_cells == 2 and p.n == 1
    c = p.cell(1)
    assert c.scenario["circuit"]["preset"] == "typical" and c.scenario["mpc"]["N"] == 4 and c.draw == -1


# ------------------------------------------------------------------ the engine
@pytest.mark.slow  # a second cluster of its own
def test_two_workers_equal_one_worker_and_a_plain_loop_bit_for_bit(stored, serial):
    from distributed import Client, LocalCluster

    p, figs = serial
    two = stored[0]
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as c1:
        one = run_sweep(p, client=c1, chunk=1)
    assert two.workers == 2 and one.workers == 1
    assert table(two) == table(one)
    assert [r["cell"] for r in two.rows] == list(range(8))
    for row, fig in zip(two.rows, figs):
        for k, v in fig.items():
            if k in row and k != "wall_time_s":
                assert row[k] == v or (isinstance(v, float) and math.isnan(v) and math.isnan(row[k])), k
    assert two.count("ok") == 4 and two.count("error") == 4


def test_a_failing_cell_is_recorded_with_its_error_and_the_sweep_goes_on(stored):
    res, out = stored
    errors = res.errors()
    assert [c for c, _ in errors] == [2, 3, 6, 7]
    assert all("ValueError" in why and "multiplier.range" in why for _, why in errors)
    row = res.rows[2]
    assert row["status"] == "error" and not row["meets_target"] and math.isnan(row["rms_position_error_m"])
    kept = json.loads(next((out / "cells").glob(f"*/{row['cell_hash']}.json")).read_text())
    assert kept["row"]["status"] == "error" and "ValueError" in kept["row"]["traceback"]
    assert kept["scenario"]["circuit"]["multiplier"]["range"] == 0.05
    # yields: per grid point over its 2 draws; an error cell never meets the target
    ys = {(y["values"]["mpc.r"], y["values"]["circuit.multiplier.range"]): y for y in res.yields()}
    assert ys[(0.1, 1.0)]["passes"] == 2 and ys[(0.1, 0.05)]["passes"] == 0 and ys[(0.1, 0.05)]["errors"] == 2


def test_resume_computes_only_the_missing_cells(client2, stored, tmp_path):
    import shutil

    p = plan()
    full = stored[0]
    shutil.copytree(stored[1] / "cells", tmp_path / "cells")
    files = sorted((tmp_path / "cells").glob("*/*.json"))
    assert len(files) == 8 and full.computed == 8
    for f in files[:3]:  # an interrupted run: three cells never stored
        f.unlink()
    again = run_sweep(p, client=client2, out=tmp_path)
    assert (again.computed, again.stored) == (3, 5)
    assert table(again) == table(full)
    done = run_sweep(p, out=tmp_path)  # all stored: no cluster at all
    assert (done.computed, done.stored, done.engine) == (0, 8, "none")
    assert table(done) == table(again)
    retry = run_sweep(p, client=client2, out=tmp_path, retry_errors=True)
    assert (retry.computed, retry.stored) == (4, 4)
    assert table(retry) == table(full)


def test_a_changed_cell_specification_is_a_new_cell():
    d = copy.deepcopy(TINY)
    d["axes"]["mpc.r"] = [0.1, 0.3]  # the r = 0.1 cells are the same, the r = 0.3 ones are new
    a = {c.hash for c in plan().cells()}
    b = [c.hash in a for c in sweep_from_mapping(d).cells()]
    assert b == [True] * 4 + [False] * 4
    d["duration"] = 0.2  # so is every cell of a changed base
    assert not {c.hash for c in sweep_from_mapping(d).cells()} & a


def test_tables_and_figures(stored, tmp_path):
    import pyarrow.parquet as pq

    res = stored[0]
    res.write_parquet(tmp_path / "t.parquet")
    res.to_csv(tmp_path / "t.csv")
    t = pq.read_table(tmp_path / "t.parquet")
    assert t.column_names == res.plan.columns and t.num_rows == 8
    assert t.column("mpc.r").type == "double" and t.column("circuit.seed").type == "int64"
    lines = (tmp_path / "t.csv").read_text().splitlines()
    assert lines[0].split(",") == res.plan.columns and len(lines) == 9
    assert res.plot_yield(tmp_path / "y.png") and res.plot_heatmap(tmp_path / "h.png")
    assert (tmp_path / "y.png").stat().st_size > 1000 and (tmp_path / "h.png").stat().st_size > 1000
    d = res.to_dict()
    json.dumps(d, allow_nan=False)
    assert d["cells"] == 8 and d["error_count"] == 4 and len(d["grid"]) == 4 and len(d["rows"]) == 8


# ------------------------------------------------------------------ a remote cluster
def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _stop(proc) -> None:
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGTERM)
        try:
            proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(timeout=10)


def _env(**more) -> dict:
    return dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT)] + sys.path), **more)


def _scheduler(port, cwd, **env):
    """A ``dask scheduler`` on ``127.0.0.1:port`` (its own session; ``env``: more variables,
    e.g. dask's configuration), once its port is open."""
    proc = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                             "--port", str(port), "--no-dashboard"], env=_env(**env), stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True, cwd=cwd)
    deadline = time.monotonic() + 60
    while True:
        try:
            socket.create_connection(("127.0.0.1", port), timeout=1).close()
            return proc
        except OSError:
            if proc.poll() is not None or time.monotonic() > deadline:
                _stop(proc)
                pytest.fail("the dask scheduler did not start")
            time.sleep(0.3)


def _worker(address, cwd, folder, nworkers=1):
    """``dask worker`` processes (one thread each, under their nanny) in a session of their own."""
    return subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", address, "--nthreads", "1",
                             "--nworkers", str(nworkers), "--no-dashboard", "--local-directory", str(folder)],
                            env=_env(), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True, cwd=cwd)


@pytest.mark.slow
def test_a_dask_scheduler_and_worker_started_apart_give_the_same_table(stored, tmp_path):
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    procs = []
    try:
        procs.append(_scheduler(port, tmp_path))
        procs.append(_worker(address, tmp_path, tmp_path / "w", nworkers=2))
        p = plan()
        remote = run_sweep(p, scheduler=address)
        local = stored[0]
        assert remote.engine == address and remote.workers >= 1
        assert table(remote) == table(local)
    finally:
        for proc in reversed(procs):
            _stop(proc)


# 3 grid points × 4 draws = 12 cells of two samples each, every one ok
LOST = {"scenario": "paper_circle", "duration": 0.2,
        "solver": {"backend": "emulator", "programming": "raw"},
        "axes": {"mpc.r": [0.1, 0.2, 0.3]},
        "random": {"n": 4, "seed": 7, "circuit.seed": {"draw": 0},
                   "circuit.multiplier.gain_tol": {"uniform": [0.0, 0.01]}}}


@pytest.mark.slow
@pytest.mark.parametrize("allowed_failures", ["3", "0"])
def test_a_worker_lost_mid_sweep_has_its_cells_rerun(tmp_path, allowed_failures):
    """Two ``dask worker`` processes; once the first cells are stored, one of them is killed
    (SIGKILL, its nanny too: gone for good) while it runs a cell. The sweep completes on the
    other with every cell, and its table is the one worker's. With dask's default
    ``allowed-failures`` (3) the scheduler runs the lost task again; with 0 it gives up on
    it at once (``KilledWorker``) and the engine submits its cells again."""
    import threading

    from distributed import Client

    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    procs = []
    try:
        procs.append(_scheduler(port, tmp_path, DASK_DISTRIBUTED__SCHEDULER__ALLOWED_FAILURES=allowed_failures))
        workers = [_worker(address, tmp_path, tmp_path / f"w{i}") for i in range(2)]
        procs += workers
        with Client(address, timeout="30s") as watch:
            watch.wait_for_workers(2, timeout=60)
            group = {w: os.getpgid(pid) for w, pid in watch.run(os.getpid).items()}  # worker → its session
            p = sweep_from_mapping(LOST)
            out = tmp_path / "out"
            box = {}

            def sweep():
                try:
                    box["res"] = run_sweep(p, scheduler=address, out=out, chunk=1)
                except BaseException as exc:  # reported below
                    box["exc"] = exc

            thread = threading.Thread(target=sweep, daemon=True)
            thread.start()
            victim, deadline = None, time.monotonic() + 60
            while victim is None and thread.is_alive() and time.monotonic() < deadline:
                if list(out.glob("cells/*/*.json")):
                    busy = [w for w, keys in watch.processing().items() if keys and w in group]
                    if busy:
                        victim = next(proc for proc in workers if proc.pid == group[busy[0]])
                        os.killpg(victim.pid, signal.SIGKILL)
                        break
                time.sleep(0.02)
            thread.join(timeout=120)
            assert victim is not None, "no worker was running a cell after the first cells were stored"
            assert not thread.is_alive(), "the sweep did not finish after a worker was lost"
            assert "exc" not in box, repr(box.get("exc"))
            res = box["res"]
            victim.wait(timeout=10)
            # the scheduler saw a task running on the lost worker (and gave it to the other)
            allowed, lost = watch.run_on_scheduler(lambda dask_scheduler: (
                dask_scheduler.allowed_failures, dask_scheduler.task_prefixes["run_cells"].suspicious))
            assert allowed == int(allowed_failures) and lost >= 1
            assert len(watch.nthreads()) == 1
            assert (res.computed, res.stored) == (12, 0) and res.count("ok") == 12, res.errors()
            assert len(list(out.glob("cells/*/*.json"))) == 12
            one = run_sweep(p, scheduler=address)  # the survivor alone: a 1-worker run
            assert one.workers == 1 and one.computed == 12
            assert table(res) == table(one)
    finally:
        for proc in reversed(procs):
            _stop(proc)


@pytest.mark.slow
def test_an_unreachable_scheduler_is_an_input_error():
    with pytest.raises(ValueError, match="scheduler"):
        run_sweep(plan(), scheduler=f"tcp://127.0.0.1:{_free_port()}", connect_timeout=1.0)
    with pytest.raises(ValueError, match="connect_timeout"):
        run_sweep(plan(), scheduler="tcp://127.0.0.1:1", connect_timeout=0)


# ------------------------------------------------------------------ the FMU backend
@pytest.mark.slow
def test_fmu_cells_of_one_board_share_an_export_and_equal_fresh_fmus(client2):
    """Two cells of one board (tolerances differ) in one task: one export serves both, every
    parameter set at instantiation, and each equals a closed loop on its own fresh FMU."""
    import numpy as np

    from pdnn_circuit.loop.backends.fmu import FMUBackend
    from pdnn_circuit.loop.cosim import run_closed_loop
    from pdnn_circuit.studies.loop_montecarlo import run_outcome

    p = sweep_from_mapping({"scenario": "paper_circle_typical", "duration": 0.3,
                            "axes": {"circuit.multiplier.gain_tol": [0.0005, 0.02],
                                     "circuit.integrator.lam": [1e-6]}})
    from pdnn_circuit.loop.scenario import scenario_from_mapping
    from pdnn_circuit.studies.sweep import worker_info

    res = run_sweep(p, client=client2, chunk=2)  # the two cells of the board in one task
    assert res.count("ok") == 2
    info = client2.run(worker_info).values()
    assert sum(i["fmu_builds"] for i in info) == 1 and sum(i["fmu_hits"] for i in info) == 1
    for row, cell in zip(res.rows, p.cells()):
        sc = scenario_from_mapping(copy.deepcopy(cell.scenario), source="test")
        b = FMUBackend(sc.circuit, seed=sc.seed, tol=sc.tol, record=False)
        try:
            fresh = run_outcome(run_closed_loop(sc.make_trajectory(), duration=sc.duration, config=sc.mpc,
                                                pose0=sc.pose0, backend=b, tol=sc.tol, keep_transients=1))
        finally:
            b.close()
        for k, v in fresh.items():
            if k != "wall_time_s":
                assert row[k] == v or (isinstance(v, float) and np.isnan(v) and np.isnan(row[k])), k
