"""The committed block diagrams in diagrams/ are what `drake-dmp diagrams` generates now."""

import argparse
import shutil
from pathlib import Path

import pytest

from drake_dmp.cli.diagrams import diagrams_command
from drake_dmp.reports.diagrams import diagram_dot, export_diagram, reference_diagrams

COMMITTED = Path(__file__).resolve().parent.parent / "diagrams"


@pytest.fixture(scope="module")
def references():
    from pydrake.systems.primitives import Adder

    [Adder(2, 1) for _ in range(7)]  # shift Drake's global system ids: the DOT must not change
    return reference_diagrams()


def test_committed_diagrams_are_fresh(references, capsys):
    assert set(references) >= {"dmp", "dmp_axes", "station"}
    stale = [stem for stem, (diagram, depth) in references.items()
             if (COMMITTED / f"{stem}.dot").read_text() != diagram_dot(diagram, depth)]
    assert not stale, f"run `drake-dmp diagrams` and commit diagrams/: stale {stale}"
    assert diagrams_command(argparse.Namespace(out=str(COMMITTED), check=True)) == 0
    assert "up to date" in capsys.readouterr().out


def test_check_names_stale_and_missing_files(tmp_path, capsys):
    shutil.copy(COMMITTED / "dmp.dot", tmp_path / "dmp.dot")
    (tmp_path / "dmp_axes.dot").write_text("digraph {}\n")
    assert diagrams_command(argparse.Namespace(out=str(tmp_path), check=True)) == 1
    err = capsys.readouterr().err
    assert "dmp_axes.dot" in err and "station.dot" in err and f"{tmp_path / 'dmp.dot'}," not in err


def test_export_writes_dot_and_svg_when_graphviz_is_present(references, tmp_path):
    diagram, depth = references["dmp"]
    written = export_diagram(diagram, tmp_path / "sub" / "dmp", depth)
    dot_text = (tmp_path / "sub" / "dmp.dot").read_text()
    assert dot_text.startswith("digraph _1 {") and "name=translation.forcing" in dot_text
    assert "dmp.pose" in dot_text and "dmp.goal_orientation" in dot_text
    if shutil.which("dot"):
        assert (tmp_path / "sub" / "dmp.svg").read_text().lstrip().startswith("<?xml")
        assert len(written) == 2
    else:
        assert written == [tmp_path / "sub" / "dmp.dot"]
