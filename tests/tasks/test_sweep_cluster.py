"""A sweep on a real Dask cluster: a scheduler and two workers started as processes, each in its
own empty working directory; one worker is killed mid-sweep; every case is reported once, with the
outcomes of the local run."""

import csv
import shutil
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from drake_dmp.cli import main

from .conftest import child_env, kill

pytestmark = pytest.mark.slow


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def dask_command(name: str) -> list[str]:
    exe = Path(sys.executable).with_name("dask")
    return [str(exe) if exe.exists() else "dask", name]


def rows_by_key(folder: Path) -> dict:
    rows = list(csv.DictReader((folder / "results.csv").open()))
    by_key = {(r["task"], r["set"], int(r["seed"])): r for r in rows}
    assert len(by_key) == len(rows), "a case reported twice"
    return by_key


def kill_busy_worker(address: str, proc: subprocess.Popen, name: str, killed: dict) -> None:
    """Kill worker ``name`` (process ``proc``) one second after it started a case."""
    from distributed import Client

    with Client(address, timeout=60) as client:
        deadline = time.monotonic() + 240
        while time.monotonic() < deadline:
            addrs = [a for a, w in client.scheduler_info()["workers"].items() if w["name"] == name]
            busy = addrs and client.processing(workers=addrs).get(addrs[0])
            if busy:
                time.sleep(1.0)
                kill(proc)
                killed["keys"] = list(busy)
                return
            time.sleep(0.1)


def test_cluster_sweep_survives_a_killed_worker(prepared_sweep, local_sweep, tmp_path):
    from distributed import Client

    local_dir, _, _ = local_sweep
    folder = tmp_path / "client" / "sweep"
    shutil.copytree(prepared_sweep, folder)
    address = f"tcp://127.0.0.1:{free_port()}"
    procs = {}
    killed: dict = {}
    try:
        (tmp_path / "scheduler").mkdir()
        procs["scheduler"] = subprocess.Popen(
            [*dask_command("scheduler"), "--host", "127.0.0.1", "--port", address.rsplit(":", 1)[1],
             "--no-dashboard"], cwd=tmp_path / "scheduler", env=child_env(),
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        for name in ("w0", "w1"):
            (tmp_path / name).mkdir()
            procs[name] = subprocess.Popen(
                [*dask_command("worker"), address, "--name", name, "--nthreads", "1", "--no-nanny",
                 "--host", "127.0.0.1", "--no-dashboard", "--local-directory", str(tmp_path / name)],
                cwd=tmp_path / name, env=child_env(), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        with Client(address, timeout=60) as client:
            client.wait_for_workers(2, timeout=120)
        killer = threading.Thread(target=kill_busy_worker, args=(address, procs["w0"], "w0", killed), daemon=True)
        killer.start()
        code = main(["validate", "--resume", str(folder), "--scheduler", address])
        killer.join(timeout=10)
    finally:
        for proc in procs.values():
            kill(proc)
    print(f"killed w0 running {killed.get('keys')}")
    assert code == 0 and killed.get("keys"), "w0 was not killed mid-sweep"
    assert procs["w0"].returncode != 0
    cluster, local = rows_by_key(folder), rows_by_key(local_dir)
    assert sorted(cluster) == sorted(local) and len(cluster) == 3
    for key, a in local.items():
        b = cluster[key]
        print(key, a["success"], b["success"], a["reach_position_error"], b["reach_position_error"])
        assert (a["success"], a["reason"], a["error"]) == (b["success"], b["reason"], b["error"])
        assert b["error"] == ""
        for col in ("reach_position_error", "reach_pointing_error_deg", "sim_seconds"):
            assert (a[col] == "") == (b[col] == "")
            if a[col]:
                assert abs(float(a[col]) - float(b[col])) < 1e-6, col
