"""Package layout: everything is in pyproject.toml except this mapping.

The repository's top-level ``models/`` folder (Baxter model, scenes, scenarios) ships inside the
wheel as ``drake_dmp/models`` so that a non-editable install in a fresh venv can load it.
"""

from setuptools import find_packages, setup

setup(
    packages=find_packages(include=["drake_dmp", "drake_dmp.*"]) + ["drake_dmp.models"],
    package_dir={"drake_dmp.models": "models"},
    package_data={"drake_dmp.models": ["*.xml", "**/*"]},
    include_package_data=False,
)
