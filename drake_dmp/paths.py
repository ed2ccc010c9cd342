"""Where the shipped models live, installed or in a source checkout.

The top-level ``models/`` folder of the repository is installed as ``drake_dmp/models`` inside
the wheel (see ``pyproject.toml``), so a non-editable install in a fresh venv finds it too.
"""

from __future__ import annotations

from functools import cache
from pathlib import Path


@cache
def models_dir() -> Path:
    """The folder holding ``package.xml``, ``baxter/``, ``scenarios/`` ..."""
    installed = Path(__file__).resolve().parent / "models"
    if (installed / "package.xml").exists():
        return installed
    source = Path(__file__).resolve().parent.parent / "models"
    if (source / "package.xml").exists():
        return source
    raise FileNotFoundError(
        f"drake_dmp models not found in {installed} nor {source}; reinstall the package"
    )


def package_xml() -> Path:
    """The ``package.xml`` that makes ``package://drake_dmp/...`` resolve."""
    return models_dir() / "package.xml"


def scenario_path(name: str) -> Path:
    """A scenario shipped in ``models/scenarios`` by its stem, e.g. ``"default"``."""
    return models_dir() / "scenarios" / f"{name}.yaml"
