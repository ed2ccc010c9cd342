"""ROS bags written here with rosbags' own writers (ROS 1 and ROS 2), then read back."""

import numpy as np
import pytest
from rosbags.rosbag1 import Writer as Writer1
from rosbags.rosbag2 import StoragePlugin
from rosbags.rosbag2 import Writer as Writer2
from rosbags.typesys import Stores, get_typestore
from scipy.spatial.transform import Rotation

from drake_dmp.demonstrations.io import load_demonstration
from drake_dmp.errors import DemonstrationError

POSE = "geometry_msgs/msg/PoseStamped"
T0 = 1_700_000_000  # an epoch stamp: times must come out relative, without precision loss
N = 20
P = np.column_stack([np.linspace(0, 1, N), np.linspace(0, 1, N) ** 2, np.full(N, 0.3)])
Q = Rotation.from_rotvec(np.outer(np.linspace(0, 1, N), [0, 0, 1.2])).as_quat()[:, [3, 0, 1, 2]]


def _pose(store, i, scale=1.0, stamped=True):
    ty = store.types
    header = {"stamp": ty["builtin_interfaces/msg/Time"](sec=T0 + i // 10 if stamped else 0,
                                                          nanosec=(i % 10) * 100_000_000 if stamped else 0),
                  "frame_id": "world"}
    if "seq" in ty["std_msgs/msg/Header"].__dataclass_fields__:
        header["seq"] = i
    w, x, y, z = Q[i]
    return ty[POSE](
        header=ty["std_msgs/msg/Header"](**header),
        pose=ty["geometry_msgs/msg/Pose"](
            position=ty["geometry_msgs/msg/Point"](x=scale * P[i, 0], y=scale * P[i, 1], z=scale * P[i, 2]),
            orientation=ty["geometry_msgs/msg/Quaternion"](x=x, y=y, z=z, w=w)))


def _write(path, ros, topics=("/hand/pose",), stamped=True, plugin=StoragePlugin.SQLITE3):
    """Write one PoseStamped stream per topic (the k-th scaled by k+1) and a String topic."""
    store = get_typestore(Stores.ROS1_NOETIC if ros == 1 else Stores.ROS2_HUMBLE)
    writer = Writer1(path) if ros == 1 else Writer2(path, version=9, storage_plugin=plugin)
    encode = store.serialize_ros1 if ros == 1 else store.serialize_cdr
    with writer as w:
        text = w.add_connection("/note", "std_msgs/msg/String", typestore=store)
        w.write(text, 1, encode(store.types["std_msgs/msg/String"](data="hello"), "std_msgs/msg/String"))
        for k, topic in enumerate(topics):
            conn = w.add_connection(topic, POSE, typestore=store)
            for i in range(N):
                w.write(conn, 5_000 + 1_000 * i, encode(_pose(store, i, k + 1.0, stamped), POSE))
    return path


BAGS = {
    "ros1": lambda d, **kw: _write(d / "demo.bag", 1, **kw),
    "ros2-sqlite": lambda d, **kw: _write(d / "demo_sqlite", 2, **kw),
    "ros2-mcap": lambda d, **kw: _write(d / "demo_mcap", 2, plugin=StoragePlugin.MCAP, **kw),
}


@pytest.mark.parametrize("kind", list(BAGS))
def test_pose_topic_becomes_a_demonstration(tmp_path, kind):
    demo = load_demonstration(BAGS[kind](tmp_path))
    assert demo.name == "hand_pose" and demo.n_samples == N
    np.testing.assert_allclose(demo.t, 0.1 * np.arange(N), atol=1e-12)
    np.testing.assert_allclose(demo.positions, P, atol=1e-15)
    np.testing.assert_allclose(demo.quaternions, Q, atol=1e-12)


@pytest.mark.parametrize("suffix", [".db3", ".mcap"])
def test_storage_file_inside_a_ros2_folder_opens_the_folder(tmp_path, suffix):
    plugin = StoragePlugin.SQLITE3 if suffix == ".db3" else StoragePlugin.MCAP
    folder = _write(tmp_path / "b", 2, plugin=plugin)
    (storage,) = folder.glob(f"*{suffix}")
    assert load_demonstration(storage).n_samples == N


@pytest.mark.parametrize("kind", ["ros1", "ros2-sqlite"])
def test_several_pose_topics_need_a_topic(tmp_path, kind):
    path = BAGS[kind](tmp_path, topics=("/left/pose", "/right/pose"))
    with pytest.raises(DemonstrationError, match="/left/pose, /right/pose"):
        load_demonstration(path)
    right = load_demonstration(path, topic="/right/pose")
    np.testing.assert_allclose(right.positions, 2.0 * P, atol=1e-15)
    with pytest.raises(DemonstrationError, match="topic='/note'"):
        load_demonstration(path, topic="/note")


def test_bag_without_pose_topic_lists_what_it_has(tmp_path):
    path = _write(tmp_path / "n.bag", 1, topics=())
    with pytest.raises(DemonstrationError, match=r"/note \(std_msgs/msg/String\)"):
        load_demonstration(path)


def test_unset_header_stamps_fall_back_to_record_time(tmp_path):
    demo = load_demonstration(_write(tmp_path / "u.bag", 1, stamped=False))
    np.testing.assert_allclose(demo.t, 1e-6 * np.arange(N), atol=1e-12)


def test_corrupt_bag_and_plain_folder(tmp_path):
    (tmp_path / "x.bag").write_bytes(b"#ROSBAG V2.0\n garbage")
    with pytest.raises(DemonstrationError, match="x.bag"):
        load_demonstration(tmp_path / "x.bag")
    (tmp_path / "folder").mkdir()
    with pytest.raises(DemonstrationError, match="metadata.yaml"):
        load_demonstration(tmp_path / "folder")


@pytest.mark.parametrize("keep", [0.5, 0.99])
@pytest.mark.parametrize("kind", list(BAGS))
def test_truncated_bag_is_a_demonstration_error(tmp_path, kind, keep):
    path = BAGS[kind](tmp_path)
    storage = path if path.is_file() else next(f for f in path.iterdir() if f.suffix in (".db3", ".mcap"))
    data = storage.read_bytes()
    storage.write_bytes(data[: int(keep * len(data))])
    with pytest.raises(DemonstrationError, match="not a readable ROS bag"):
        load_demonstration(path)
