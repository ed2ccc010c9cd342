"""CSV and NPZ round trips, malformed files, atomic writes."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from drake_dmp.demonstrations import Demonstration
from drake_dmp.demonstrations.io import atomic_output, load_demonstration, save_demonstration
from drake_dmp.errors import DemonstrationError

T = np.linspace(0.0, 2.0, 25)
P = np.column_stack([np.cos(T), np.sin(T), 0.1 * T])
R = Rotation.from_rotvec(np.outer(T, [0.3, -0.2, 1.1])).as_matrix()


@pytest.mark.parametrize("suffix", [".csv", ".npz"])
@pytest.mark.parametrize("columns", [("x", "y", "z"), ("x",), ("y", "z"), None])
def test_round_trip(tmp_path, suffix, columns):
    if columns is None:  # orientation only
        demo = Demonstration(T, orientations=R, name="turn")
    else:
        idx = ["xyz".index(c) for c in columns]
        demo = Demonstration(T, P[:, idx], R, columns, name="turn")
    path = save_demonstration(demo, tmp_path / f"turn{suffix}")
    back = load_demonstration(path)
    assert back.name == "turn" and back.position_columns == demo.position_columns
    np.testing.assert_array_equal(back.t, demo.t)
    if demo.positions is not None:
        np.testing.assert_array_equal(back.positions, demo.positions)
    else:
        assert back.positions is None
    np.testing.assert_allclose(back.orientations, demo.orientations, atol=1e-15)


def test_csv_reads_any_column_order_comments_and_blank_lines(tmp_path):
    path = tmp_path / "d.csv"
    path.write_text("# recorded by hand\nz ,t,x\n0.5,0,1\n\n0.6,0.1,2\n0.7,0.2,3\n")
    d = load_demonstration(path)
    assert d.position_columns == ("x", "z")
    np.testing.assert_array_equal(d.positions, [[1, 0.5], [2, 0.6], [3, 0.7]])


@pytest.mark.parametrize("text, field", [
    ("t,x,w\n0,1,2\n1,2,3\n2,3,4\n", "column='w'"),
    ("x,y\n0,1\n1,2\n2,3\n", "column='t'"),
    ("t,qw,qx,qy\n0,1,0,0\n1,1,0,0\n2,1,0,0\n", "column='qz'"),
    ("t,t,x\n0,0,1\n", "column='t'"),
    ("t\n0\n1\n2\n", "column='x'"),
    ("t,x\n0,1\n1,abc\n2,3\n", "x[1]='abc'"),
    ("t,x\n0,1\n1,nan\n2,3\n", "x[1]=nan"),
    ("t,x\n0,1\n1,inf\n2,3\n", "x[1]=inf"),
    ("t,x\n0,1\n1\n2,3\n", "line 3"),
    ("t,x\n0,1\n0,2\n2,3\n", "t[1]=0.0"),
    ("t,x\n0,1\n2,2\n1,3\n", "t[2]=1.0"),
    ("t,x\n0,1\n1,2\n", "t=2"),
    ("", "header"),
    ("t,x,qw,qx,qy,qz\n0,1,1,0,0,0\n1,2,0,0,0,0\n2,3,1,0,0,0\n", "quaternions[1]"),
])
def test_bad_csv_names_field_and_value(tmp_path, text, field):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(DemonstrationError) as info:
        load_demonstration(path)
    assert field in str(info.value)


def test_bad_npz(tmp_path):
    corrupt = tmp_path / "c.npz"
    corrupt.write_bytes(b"not a zip archive")
    with pytest.raises(DemonstrationError, match=r"not a valid \.npz file \(not a zip archive\)"):
        load_demonstration(corrupt)
    np.savez(tmp_path / "o.npz", t=np.array([0.0, 1.0, 2.0], dtype=object))
    with pytest.raises(DemonstrationError, match="pickled Python objects"):
        load_demonstration(tmp_path / "o.npz")
    np.savez(tmp_path / "k.npz", t=T, positions=P, speed=T)
    with pytest.raises(DemonstrationError, match="key='speed'"):
        load_demonstration(tmp_path / "k.npz")
    np.savez(tmp_path / "m.npz", positions=P)
    with pytest.raises(DemonstrationError, match="key='t'"):
        load_demonstration(tmp_path / "m.npz")
    np.savez(tmp_path / "r.npz", t=T, orientations=R * 1.5)
    with pytest.raises(DemonstrationError, match=r"orientations\[0\]"):
        load_demonstration(tmp_path / "r.npz")
    np.savez(tmp_path / "q.npz", t=T, quaternions=np.zeros((25, 4)))
    with pytest.raises(DemonstrationError, match=r"quaternions\[0\]"):
        load_demonstration(tmp_path / "q.npz")


def test_unknown_suffix_missing_file_and_topic_on_csv(tmp_path):
    (tmp_path / "d.txt").write_text("t,x\n")
    with pytest.raises(DemonstrationError, match="format"):
        load_demonstration(tmp_path / "d.txt")
    with pytest.raises(FileNotFoundError):
        load_demonstration(tmp_path / "absent.csv")
    save_demonstration(Demonstration(T, P), tmp_path / "d.csv")
    with pytest.raises(DemonstrationError, match="topic='/pose'"):
        load_demonstration(tmp_path / "d.csv", topic="/pose")
    with pytest.raises(DemonstrationError, match=".csv or .npz"):
        save_demonstration(Demonstration(T, P), tmp_path / "d.json")


def test_atomic_output_keeps_the_old_file_and_leaves_no_temporary(tmp_path):
    target = tmp_path / "out.csv"
    target.write_text("old\n")
    with pytest.raises(RuntimeError), atomic_output(target) as f:
        f.write("half a file")
        raise RuntimeError("disk full")
    assert target.read_text() == "old\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.csv"]
    with atomic_output(target) as f:
        f.write("new\n")
    assert target.read_text() == "new\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.csv"]


def test_rollout_csv_columns_and_values(tmp_path):
    from drake_dmp.demonstrations.io import write_rollout_csv
    from drake_dmp.dmp.model import Trajectory

    w = np.tile([0.3, -0.2, 1.1], (T.size, 1))
    traj = Trajectory(t=T, positions=P[:, [0, 2]], velocities=2 * P[:, [0, 2]], orientations=R,
                      angular_velocities=w, position_columns=("x", "z"))
    path = write_rollout_csv(tmp_path / "r.csv", traj)
    lines = path.read_text().splitlines()
    assert lines[0] == "t,x,z,vx,vz,qw,qx,qy,qz,wx,wy,wz" and len(lines) == T.size + 1
    data = np.array([line.split(",") for line in lines[1:]], dtype=float)
    np.testing.assert_array_equal(data[:, :5], np.column_stack([T, P[:, [0, 2]], 2 * P[:, [0, 2]]]))
    np.testing.assert_array_equal(data[:, 5:9], traj.quaternions)
    np.testing.assert_array_equal(data[:, 9:], w)
