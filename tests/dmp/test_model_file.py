"""Save/load round trip and every ModelFileError case."""

import json

import numpy as np
import pytest

from drake_dmp.demonstrations.thesis import thesis_demo
from drake_dmp.demonstrations.types import Demonstration
from drake_dmp.dmp import model as model_mod
from drake_dmp.dmp import model_file
from drake_dmp.dmp.learn import fit
from drake_dmp.errors import ModelFileError


def pose_demo():
    p, r = thesis_demo("nonlinear", 100), thesis_demo("euler_sine", 100)
    return Demonstration(p.t, p.positions, orientations=r.orientations)


@pytest.mark.parametrize("kind", ["matrix", "quaternion", "axes"])
def test_round_trip_gives_the_same_rollout(tmp_path, kind):
    model = fit(pose_demo(), n_basis=20, rotation_basis=(10, 12, 14) if kind == "axes" else 15,
                orientation=kind, preset="thesis")
    path = model.save(tmp_path / "m.json")
    assert json.loads(path.read_text())["format_version"] == model_file.FORMAT_VERSION
    assert not list(tmp_path.glob(".*tmp"))  # the temporary file was renamed away
    back = model_mod.load(path)
    assert back.to_dict() == model.to_dict()
    a, b = model.rollout(goal=[1, 2, 3]), back.rollout(goal=[1, 2, 3])
    # the file holds the exact floats; BLAS may round differently on differently aligned copies
    np.testing.assert_allclose(a.positions, b.positions, rtol=0, atol=1e-12)
    np.testing.assert_allclose(a.orientations, b.orientations, rtol=0, atol=1e-12)
    if kind == "axes":
        assert [ax.basis.size for ax in back.orientation.axes] == [10, 12, 14]


def _write(tmp_path, data) -> str:
    path = tmp_path / "bad.json"
    path.write_text(data if isinstance(data, str) else json.dumps(data))
    return path


@pytest.fixture(scope="module")
def good():
    return fit(pose_demo(), n_basis=5, rotation_basis=5).to_dict()


def _edit(d, dotted, value=None, delete=False):
    d = json.loads(json.dumps(d))
    node = d
    keys = dotted.split(".")
    for k in keys[:-1]:
        node = node[k]
    if delete:
        del node[keys[-1]]
    else:
        node[keys[-1]] = value
    return d


@pytest.mark.parametrize("dotted, value, delete, field", [
    ("format_version", 99, False, "format_version"),
    ("format", "other", False, "format"),
    ("duration", None, True, "duration"),
    ("duration", -1.0, False, "duration"),
    ("n_samples", 1.5, False, "n_samples"),
    ("translation.weights", [[1.0, 2.0]], False, "translation.weights"),
    ("translation.weights", None, True, "translation.weights"),
    ("translation.basis.centers", "abc", False, "translation.basis.centers"),
    ("translation.scaling", "warp", False, "translation.scaling"),
    ("translation.basis.placement", "spiral", False, "translation.basis.placement='spiral'"),
    ("orientation.basis.placement", 3, False, "orientation.basis.placement"),
    ("orientation.goal", [[1, 0, 0], [0, 1, 0], [0, 0, 2]], False, "orientation.goal"),
    ("orientation.kind", "euler", False, "orientation.kind"),
    ("orientation.gains.alpha_x", "NaN", False, "orientation.gains.alpha_x"),
])
def test_bad_files_name_the_field(tmp_path, good, dotted, value, delete, field):
    with pytest.raises(ModelFileError, match=field.replace(".", r"\.")):
        model_mod.load(_write(tmp_path, _edit(good, dotted, value, delete)))


def test_corrupt_and_non_json_files(tmp_path, good):
    text = json.dumps(good)
    with pytest.raises(ModelFileError, match="not valid JSON"):
        model_mod.load(_write(tmp_path, text[: len(text) // 2]))
    with pytest.raises(ModelFileError, match="JSON object"):
        model_mod.load(_write(tmp_path, "[1, 2]"))
    nan = text.replace(str(good["translation"]["weights"][0][0]), "NaN", 1)
    with pytest.raises(ModelFileError, match="translation.weights"):
        model_mod.load(_write(tmp_path, nan))
    binary = tmp_path / "bin.json"
    binary.write_bytes(b"\xff\xfe\x00\x81")
    with pytest.raises(ModelFileError):
        model_mod.load(binary)
