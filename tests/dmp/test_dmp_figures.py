"""The thesis-style figures render and save PNG files."""

import numpy as np
import pytest

from drake_dmp.demonstrations.thesis import thesis_demo
from drake_dmp.demonstrations.types import Demonstration
from drake_dmp.dmp.learn import fit
from drake_dmp.errors import ParameterError
from drake_dmp.reports import dmp_figures


def test_all_figure_kinds(tmp_path):
    p, r = thesis_demo("nonlinear", 100), thesis_demo("euler_nonlinear", 100)
    demo = Demonstration(p.t, p.positions, orientations=r.orientations)
    traj = fit(demo, n_basis=30, rotation_basis=30).rollout()
    figs = dmp_figures.thesis_figures(demo, traj, stem=tmp_path / "case", title="nonlinear")
    assert set(figs) == {"path", "xyz", "rotation", "euler"}
    for kind, fig in figs.items():
        png = tmp_path / f"case_{kind}.png"
        assert png.stat().st_size > 5000 and png.read_bytes()[:4] == b"\x89PNG"
        lines = [ln for ax in fig.axes for ln in ax.get_lines()]
        assert lines and all(np.all(np.isfinite(ln.get_ydata())) for ln in lines)
    fig = dmp_figures.euler_over_time([("a", demo), ("b", traj), ("c", traj)], degrees=True)
    assert len(fig.axes[0].get_lines()) == 3
    flat = Demonstration(p.t, p.positions[:, :2], position_columns=("x", "z"))
    assert dmp_figures.path_3d({"2-D": flat}).axes
    with pytest.raises(ParameterError, match="curves"):
        dmp_figures.positions_over_time({})
