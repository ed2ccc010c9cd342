"""Execute every notebook in notebooks/ top to bottom (they are written with short horizons).

A notebook that raises fails the test with the failing cell's error.
"""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path

import pytest

import drake_dmp

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")

NOTEBOOKS = sorted((Path(__file__).resolve().parent.parent / "notebooks").glob("*.ipynb"))


KERNEL = "drake-dmp-tests"


@pytest.fixture(scope="session")
def this_interpreter_kernel(tmp_path_factory):
    """A kernelspec for *this* interpreter, so notebooks run against the package under test
    (a user-level "python3" kernelspec may point at some other environment)."""
    root = tmp_path_factory.mktemp("jupyter")
    spec = root / "kernels" / KERNEL
    spec.mkdir(parents=True)
    (spec / "kernel.json").write_text(json.dumps({
        "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
        "display_name": "drake-dmp tests", "language": "python",
        # the same drake_dmp as this test process imports (installed, or the source tree)
        "env": {"PYTHONPATH": str(Path(drake_dmp.__file__).resolve().parent.parent)}}))
    old = os.environ.get("JUPYTER_PATH")
    os.environ["JUPYTER_PATH"] = os.pathsep.join([str(root)] + ([old] if old else []))
    yield KERNEL
    if old is None:
        os.environ.pop("JUPYTER_PATH", None)
    else:
        os.environ["JUPYTER_PATH"] = old


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_notebook_executes(path: Path, tmp_path: Path, this_interpreter_kernel):
    nb = nbformat.read(path, as_version=4)
    os.environ.setdefault("MPLBACKEND", "Agg")
    client = nbclient.NotebookClient(nb, timeout=600, kernel_name=this_interpreter_kernel,
                                     resources={"metadata": {"path": str(tmp_path)}})
    client.execute()
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])
              if o.get("output_type") == "error"]
    assert not errors, errors
    assert any(c.get("outputs") for c in nb.cells if c.cell_type == "code"), "notebook produced no output"
