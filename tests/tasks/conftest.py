"""A small reach sweep shared by the sweep tests: prepared once, run locally once (interrupted
by killing its process after its first row, then resumed), so the cluster test can compare with it."""

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import drake_dmp
from drake_dmp.cli import main
from drake_dmp.station.scenario import load_scenario


@pytest.fixture(scope="module")
def scenario():
    """The default scene, loaded once per test module."""
    return load_scenario("default")


#: The sweep: three short reach cases (the cheapest task), each deterministic.
SWEEP = ("--tasks", "reach", "--sets", "start", "--seeds", "3")


def child_env() -> dict:
    """This environment with the package's tree first on PYTHONPATH (for the child processes)."""
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1")
    root = str(Path(drake_dmp.__file__).resolve().parents[1])
    env["PYTHONPATH"] = os.pathsep.join([root] + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p])
    return env


def data_rows(folder: Path) -> list[str]:
    path = folder / "results.csv"
    return path.read_text().splitlines()[1:] if path.exists() else []


def kill(proc: subprocess.Popen) -> None:
    if proc.poll() is None:
        proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=30)


@pytest.fixture(scope="session")
def prepared_sweep(tmp_path_factory) -> Path:
    """A sweep directory with its parameters and inputs and no results (a copy per use)."""
    from drake_dmp.tasks.sweep_store import SweepParams, prepare

    folder = tmp_path_factory.mktemp("sweep") / "prepared"
    prepare(folder, SweepParams(("reach",), ("start",), 3))
    return folder


@pytest.fixture(scope="session")
def local_sweep(prepared_sweep, tmp_path_factory):
    """The sweep run locally: a ``drake-dmp validate`` process killed once its first row is in the
    CSV, then resumed in this process.  Returns (folder, CSV rows at the kill, exit code of the resume)."""
    folder = tmp_path_factory.mktemp("local") / "sweep"
    shutil.copytree(prepared_sweep, folder)
    proc = subprocess.Popen([sys.executable, "-m", "drake_dmp.cli", "validate", "--resume", str(folder),
                             "--workers", "1"], env=child_env(), cwd=tmp_path_factory.mktemp("client"),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 300
        while not data_rows(folder) and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.2)
    finally:
        kill(proc)
    at_kill = data_rows(folder)
    code = main(["validate", "--resume", str(folder), "--workers", "1"])
    return folder, at_kill, code
