"""Shared test settings: headless plotting and a bounded hypothesis profile; the CLI refusal check."""

import hashlib
import os

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")

try:
    from hypothesis import HealthCheck, settings

    settings.register_profile("ci", max_examples=50, deadline=None,
                              suppress_health_check=[HealthCheck.too_slow])
    settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))
except ImportError:  # pragma: no cover
    pass


def _snapshot(folder):
    state = {}
    for root, dirs, files in os.walk(folder):
        for name in dirs + files:
            path = os.path.join(root, name)
            rel = os.path.relpath(path, folder)
            if os.path.islink(path):
                state[rel] = "-> " + os.readlink(path)
            elif os.path.isdir(path):
                state[rel] = "dir"
            else:
                with open(path, "rb") as f:
                    state[rel] = hashlib.sha256(f.read()).hexdigest()
    return state


@pytest.fixture
def refused(capsys):
    """``refused(argv, fragments, folder=None)`` runs the CLI and checks a refusal: exit 2, one
    stderr line holding every fragment, no traceback, nothing changed in ``folder``."""
    from drake_dmp.cli import main

    def check(argv, fragments, folder=None):
        before = None if folder is None else _snapshot(folder)
        capsys.readouterr()
        try:
            code = main(argv)
        except SystemExit as exc:  # argument-parser errors
            code = exc.code
        err = capsys.readouterr().err
        assert code == 2, err
        assert len(err.splitlines()) == 1 and err.endswith("\n"), err
        assert "Traceback" not in err
        for fragment in fragments:
            assert fragment in err, err
        if folder is not None:
            assert _snapshot(folder) == before

    return check
