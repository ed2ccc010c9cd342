"""Bad input, by class, for every command: exit 2, one stderr line naming it, the file system unchanged.

The classes: unreadable files for each reader, an output that is an input, NaN/inf in each numeric
option, counts too large for memory, finite data whose DMP or rollout would not be finite, and
parser messages of several lines.  Negative values of comma-separated options are parsed.
"""

import os
import shutil

import numpy as np
import pytest

from drake_dmp.cli import FILE_OPTIONS, build_parser, main
from drake_dmp.cli._args import Parser
from drake_dmp.demonstrations import Demonstration, thesis_demo
from drake_dmp.demonstrations.io import save_demonstration

SCENARIO = "scene:\n  table:\n    size: [1.0, 1.0, 0.05]\n"  # never parsed as far as a simulation


@pytest.fixture(scope="module")
def sources(tmp_path_factory):
    """A demonstration (CSV, NPZ), a model fitted from it, and a demonstration of huge values."""
    folder = tmp_path_factory.mktemp("sources")
    demo = thesis_demo("nonlinear")
    save_demonstration(demo, folder / "demo.csv")
    save_demonstration(demo, folder / "demo.npz")
    save_demonstration(Demonstration(demo.t, demo.positions * 1e300), folder / "huge.csv")
    assert main(["fit", str(folder / "demo.csv"), "-o", str(folder / "model.json"), "--basis", "30"]) == 0
    (folder / "scene.yaml").write_text(SCENARIO)
    return folder


@pytest.fixture
def work(sources, tmp_path, monkeypatch):
    """A fresh copy of the sources as the working directory."""
    for f in sources.iterdir():
        shutil.copy(f, tmp_path / f.name)
    monkeypatch.chdir(tmp_path)
    return tmp_path


# --- unreadable files, for every reader ------------------------------------------------------
KINDS = {
    "binary": bytes(range(256)) * 4,
    "latin-1": "t,x\n0,café\n".encode("latin-1"),
    "nul bytes": b"\x00" * 64,
    "empty": b"",
}
READERS = {  # reader -> (file name, argv using it)
    "csv": ("bad.csv", ["fit", "bad.csv", "-o", "out.json"]),
    "npz": ("bad.npz", ["fit", "bad.npz", "-o", "out.json"]),
    "ros1 bag": ("bad.bag", ["fit", "bad.bag", "-o", "out.json"]),
    "ros2 bag": ("bag/metadata.yaml", ["fit", "bag", "-o", "out.json"]),
    "ros2 storage": ("bag/bag.db3", ["fit", "bag", "-o", "out.json"]),
    "model": ("bad.json", ["rollout", "bad.json", "-o", "out.csv"]),
    "scenario": ("bad.yaml", ["simulate", "reach", "--model", "model.json", "--scenario", "bad.yaml"]),
    "segments": ("demo.csv.segments.json", ["simulate", "reach", "--demo", "demo.csv"]),
    "truncated csv": ("demo.csv", ["fit", "demo.csv", "-o", "out.json"]),
    "truncated npz": ("demo.npz", ["fit", "demo.npz", "-o", "out.json"]),
    "truncated model": ("model.json", ["rollout", "model.json", "-o", "out.csv"]),
}
ROS2_METADATA = """rosbag2_bagfile_information:
  version: 5
  storage_identifier: sqlite3
  relative_file_paths: [bag.db3]
  duration: {nanoseconds: 1}
  starting_time: {nanoseconds_since_epoch: 0}
  message_count: 1
  topics_with_message_count: []
  compression_format: ''
  compression_mode: ''
"""


@pytest.mark.parametrize("kind", list(KINDS))
@pytest.mark.parametrize("reader", list(READERS))
def test_unreadable_file_for_every_reader(work, refused, reader, kind):
    name, argv = READERS[reader]
    if reader == "scenario" and kind == "empty":
        pytest.skip("an empty scenario file is the default scenario")
    path = work / name
    path.parent.mkdir(exist_ok=True)
    if reader.startswith("ros2"):
        (work / "bag" / "metadata.yaml").write_text(ROS2_METADATA)
        (work / "bag" / "bag.db3").write_bytes(b"")
    if reader.startswith("truncated"):
        data = path.read_bytes()
        content = data[: len(data) // 2] + KINDS[kind]
    else:
        content = KINDS[kind]
    path.write_bytes(content)
    # a CSV cut inside its data (and nothing appended) is text: the message names the line and column
    named = "line " if reader == "truncated csv" and kind == "empty" else name.split("/")[0]
    refused(argv, [named], work)


# --- an output that is an input --------------------------------------------------------------
SAME = {  # case -> (argv, the output option named in the message)
    "fit -o the demo": (["fit", "demo.csv", "-o", "demo.csv"], "--output"),
    "fit -o the second demo": (["fit", "demo.csv", "demo.npz", "-o", "demo.npz"], "--output"),
    "fit -o a symlink to the demo": (["fit", "demo.csv", "-o", "link.csv"], "--output"),
    "fit -o a hard link to the demo": (["fit", "demo.csv", "-o", "hard.csv"], "--output"),
    "fit -o the demo by another path": (["fit", "demo.csv", "-o", "sub/../demo.csv"], "--output"),
    "rollout -o the model": (["rollout", "model.json", "-o", "model.json"], "--output"),
    "rollout -o a symlink to the model": (["rollout", "model.json", "-o", "model_link.json"], "--output"),
    "simulate --html the model": (["simulate", "reach", "--model", "model.json", "--html", "model.json"], "--html"),
    "simulate --html the demo": (["simulate", "reach", "--demo", "demo.csv", "--html", "demo.csv"], "--html"),
    "simulate --html the scenario": (["simulate", "reach", "--scenario", "scene.yaml", "--html", "scene.yaml"],
                                     "--html"),
    "simulate --figures the model": (["simulate", "reach", "--model", "model.json", "--figures", "model.json"],
                                     "--figures"),
    "teleop --out the scenario": (["teleop", "--scenario", "scene.yaml", "--out", "scene.yaml"], "--out"),
    "teleop --html the --out": (["teleop", "--out", "rec.csv", "--html", "rec.csv"], "--html"),
    "bench --plots the --json": (["bench", "--json", "b.json", "--plots", "b.json"], "--plots"),
}


@pytest.mark.parametrize("case", list(SAME))
def test_output_equal_to_an_input(work, refused, case):
    argv, option = SAME[case]
    (work / "sub").mkdir()
    os.symlink("demo.csv", work / "link.csv")
    os.symlink("model.json", work / "model_link.json")
    os.link(work / "demo.csv", work / "hard.csv")
    refused(argv, [option, "nothing written"], work)


def test_file_options_name_real_options():
    parsers = build_parser()._subparsers._group_actions[0].choices
    for command, (inputs, outputs) in FILE_OPTIONS.items():
        dests = {a.dest for a in parsers[command]._actions}
        assert {dest for dest, _ in inputs + outputs} <= dests, command


# --- NaN and inf in every numeric option -----------------------------------------------------
NUMERIC = [  # (argv before the option, option, number of values)
    (["fit", "demo.csv", "-o", "out.json"], "--smooth", 1),
    (["rollout", "model.json", "-o", "out.csv"], "--start", 3),
    (["rollout", "model.json", "-o", "out.csv"], "--goal", 3),
    (["rollout", "model.json", "-o", "out.csv"], "--start-quat", 4),
    (["rollout", "model.json", "-o", "out.csv"], "--goal-quat", 4),
    (["rollout", "model.json", "-o", "out.csv"], "--duration", 1),
    (["simulate", "reach"], "--cube-xy", 2),
    (["simulate", "reach"], "--target-xy", 2),
    (["simulate", "reach"], "--start-offset", 3),
    (["simulate", "reach"], "--start-offset", 6),
    (["simulate", "reach"], "--obstacle", 5),
    (["teleop", "--out", "rec.csv"], "--duration", 1),
]


@pytest.mark.parametrize("value", ["nan", "inf", "-inf"])
@pytest.mark.parametrize("prefix, option, n", NUMERIC, ids=[f"{a[0]} {o} x{n}" for a, o, n in NUMERIC])
def test_non_finite_numeric_option(work, refused, prefix, option, n, value):
    text = ",".join([value] + ["0"] * (n - 1))
    refused([*prefix, option, text], [f"argument {option}:", "finite"], work)


# --- counts too large for memory -------------------------------------------------------------
HUGE = [
    (["fit", "demo.csv", "-o", "out.json", "--basis", "1000000000"], "--basis", "needs about 1 TB"),
    (["fit", "demo.csv", "-o", "out.json", "--rotation-basis", "1000000000"], "--rotation-basis", "needs about"),
    (["fit", "demo.csv", "-o", "out.json", "--orientation", "axes", "--rotation-basis", "10,1000000000,10"],
     "--rotation-basis", "needs about"),
    (["rollout", "model.json", "-o", "out.csv", "--samples", "1000000000"], "--samples", "need about 200 GB"),
    (["validate", "--seeds", "1000000000", "--out", "val"], "--seeds", "needs about"),
    (["validate", "--workers", "1000000000", "--out", "val"], "--workers", "needs about"),
]


@pytest.mark.parametrize("argv, option, estimate", HUGE, ids=[h[1] + " " + h[0][0] for h in HUGE])
def test_count_too_large_for_memory(work, refused, argv, option, estimate):
    refused(argv, [option, estimate], work)


# --- finite data, non-finite result ----------------------------------------------------------
@pytest.mark.filterwarnings("error")  # no numpy warnings either
def test_values_that_overflow_the_fit(work, refused):
    refused(["fit", "huge.csv", "-o", "out.json"], ["demos[0].positions", "not finite"], work)


@pytest.mark.filterwarnings("error")
def test_goal_that_overflows_the_rollout(work, refused):
    refused(["rollout", "model.json", "-o", "out.csv", "--goal", "1e308,0,0"], ["--goal", "not finite"], work)


# --- messages of several lines ---------------------------------------------------------------
def test_yaml_syntax_error_is_one_line(work, refused):
    (work / "bad.yaml").write_text("scene: [1, 2\ntable: {\n")
    refused(["simulate", "reach", "--model", "model.json", "--scenario", "bad.yaml"], ["bad.yaml", "YAML"], work)


def test_parser_folds_messages(capsys):
    with pytest.raises(SystemExit) as info:
        Parser(prog="p").error("first line\n  second line")
    assert info.value.code == 2
    assert capsys.readouterr().err == "p: error: first line second line\n"


# --- negative values of comma-separated options ----------------------------------------------
NEGATIVE = [
    (["simulate", "reach", "--start-offset", "-0.02,0.01,0"], "start_offset", (-0.02, 0.01, 0.0)),
    (["simulate", "reach", "--start-offset=-0.02,0.01,0"], "start_offset", (-0.02, 0.01, 0.0)),
    (["simulate", "reach", "--target-xy", "-0.1,-0.2"], "target_xy", (-0.1, -0.2)),
    (["simulate", "reach", "--cube-xy", "-0.1,0.2", "--cube-xy", "-1e-2,0"], "cube_xy",
     [(-0.1, 0.2), (-0.01, 0.0)]),
    (["simulate", "reach", "--obstacle", "0.6,-0.3,0.06,0.06,0.15", "--obstacle", "-0.6,0.3,6e-2,0.06,0.1"],
     "obstacle", [(0.6, -0.3, 0.06, 0.06, 0.15), (-0.6, 0.3, 0.06, 0.06, 0.1)]),
    (["rollout", "m.json", "-o", "o.csv", "--goal", "-1e-3,0,0"], "goal", (-0.001, 0.0, 0.0)),
    (["rollout", "m.json", "-o", "o.csv", "--start", "-1"], "start", (-1.0,)),
    (["rollout", "m.json", "-o", "o.csv", "--start-quat", "-1,0,0,0"], "start_quat", (-1.0, 0.0, 0.0, 0.0)),
    (["rollout", "m.json", "-o", "o.csv", "--duration", "-2"], "duration", -2.0),
]


@pytest.mark.parametrize("argv, dest, value", NEGATIVE, ids=[" ".join(a[2:]) for a, _, _ in NEGATIVE])
def test_negative_values_parse(argv, dest, value):
    assert getattr(build_parser().parse_args(argv), dest) == value


def test_negative_start_offset_reaches_the_handler(work, refused):
    """Parsed, then refused for its model's columns (positions x only here), not by argparse."""
    demo = thesis_demo("nonlinear")
    save_demonstration(Demonstration(demo.t, demo.positions[:, :1], position_columns=("x",)), work / "x.csv")
    assert main(["fit", "x.csv", "-o", "x.json"]) == 0
    assert main(["rollout", "x.json", "-o", "x_out.csv", "--start", "-0.5", "--goal", "-1.5"]) == 0
    refused(["rollout", "x.json", "-o", "o.csv", "--start", "-0.02,0.01,0"], ["--start='-0.02,0.01,0.0'"], work)
    assert np.isfinite(np.loadtxt(work / "x_out.csv", delimiter=",", skiprows=1)).all()
