"""`--record run.mcap` checked by tools no one here wrote: `rosbags` opens
the file as a rosbag2, builds its message types from the schemas the file
carries (and they must equal ROS 2 Jazzy's own), deserialises every
message, and the values equal trajectory.csv's; the `mcap` package
validates the summary and every CRC; a run killed mid-recording leaves
its finished chunks readable."""

import csv
import math
import signal
import subprocess
import time

import pytest

mcap_reader = pytest.importorskip("mcap.reader")
rosbags_highlevel = pytest.importorskip("rosbags.highlevel")
from mcap.stream_reader import StreamReader  # noqa: E402
from mcap.exceptions import RecordLengthLimitExceeded  # noqa: E402
from mcap.records import Channel, Message  # noqa: E402
from rosbags.typesys import Stores, get_typestore  # noqa: E402
from rosbags.typesys.msg import get_types_from_msg  # noqa: E402

TOPICS = {
    "/tf": "tf2_msgs/msg/TFMessage",
    "/tf_static": "tf2_msgs/msg/TFMessage",
    "/robot_description": "std_msgs/msg/String",
    "/joint_states": "sensor_msgs/msg/JointState",
    "/imu": "sensor_msgs/msg/Imu",
    "/odom": "nav_msgs/msg/Odometry",
    "/map": "nav_msgs/msg/OccupancyGrid",
    "/plan": "nav_msgs/msg/Path",
    "/waypoint": "geometry_msgs/msg/PoseStamped",
    "/scan": "sensor_msgs/msg/LaserScan",
    "/cpg_params": "slither_msgs/msg/CpgParams",
}

# trajectory.csv keeps poses and joints to 10 µm / 10 µrad (5 decimals).
CSV_ROUNDING = 0.5e-5 + 1e-9


@pytest.fixture(scope="module")
def recorded(slither_binary, tmp_path_factory):
    """A 3×3 maze driven without its map (so scans and map updates are
    recorded too), with its trajectory.csv."""
    out = tmp_path_factory.mktemp("recorded")
    path = out / "run.mcap"
    done = subprocess.run(
        [str(slither_binary), "navigate", "--maze", "3x3", "--seed", "1", "--knowledge", "none", "--out", str(out / "nav"), "--record", str(path)],
        capture_output=True,
        text=True,
    )
    assert path.exists(), done.stderr
    with open(out / "nav" / "trajectory.csv") as f:
        rows = [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]
    return path, rows


def read_all(path):
    """Every message as (topic, log time ns, message), via rosbags."""
    with rosbags_highlevel.AnyReader([path]) as reader:
        types = {c.topic: c.msgtype for c in reader.connections}
        messages = [(c.topic, t, reader.deserialize(raw, c.msgtype)) for c, t, raw in reader.messages()]
        definitions = {c.msgtype: c.msgdef.data for c in reader.connections}
    return types, messages, definitions


def test_every_topic_is_there_with_its_ros2_type(recorded):
    path, _ = recorded
    types, messages, _ = read_all(path)
    assert types == TOPICS
    assert {topic for topic, _, _ in messages} == set(TOPICS)


def test_the_file_carries_ros2_jazzys_own_definitions(recorded):
    path, _ = recorded
    _, _, definitions = read_all(path)
    jazzy = get_typestore(Stores.ROS2_JAZZY).fielddefs
    for msgtype, text in definitions.items():
        for name, fields in get_types_from_msg(text, msgtype).items():
            if name.startswith("slither_msgs/"):
                continue
            assert fields == jazzy[name], name


def test_joints_com_and_stamps_equal_trajectory_csv(recorded):
    path, rows = recorded
    _, messages, _ = read_all(path)
    joints = [(t, m) for topic, t, m in messages if topic == "/joint_states"]
    odom = [m for topic, _, m in messages if topic == "/odom"]
    tf = [m for topic, _, m in messages if topic == "/tf" and m.transforms[0].child_frame_id == "link0"]
    assert len(joints) == len(odom) == len(tf) == len(rows)
    for row, (t_ns, js), od, frames in zip(rows, joints, odom, tf):
        stamp = js.header.stamp.sec + js.header.stamp.nanosec * 1e-9
        assert abs(stamp - row["t_s"]) <= 1e-6 and abs(t_ns * 1e-9 - row["t_s"]) <= 1e-6
        assert list(js.name) == [f"joint{j}" for j in range(1, 12)]
        for j, q in enumerate(js.position, start=1):
            assert abs(q - row[f"q{j}_rad"]) <= CSV_ROUNDING
        assert len(js.velocity) == len(js.effort) == 11
        p = od.pose.pose.position
        for value, column in ((p.x, "com_x_m"), (p.y, "com_y_m"), (p.z, "com_z_m")):
            assert abs(value - row[column]) <= CSV_ROUNDING
        head = frames.transforms[0].transform.translation
        for value, column in ((head.x, "head_x_m"), (head.y, "head_y_m"), (head.z, "head_z_m")):
            assert abs(value - row[column]) <= CSV_ROUNDING
        assert [f.child_frame_id for f in frames.transforms] == [f"link{i}" for i in range(12)]


def test_imu_scan_map_plan_and_decisions_hold_sane_values(recorded):
    path, rows = recorded
    _, messages, _ = read_all(path)
    by_topic = {}
    for topic, t, m in messages:
        by_topic.setdefault(topic, []).append((t, m))
    # Lying still at the start, the IMU reads gravity up, through its attitude.
    first_imu = by_topic["/imu"][0][1]
    assert first_imu.header.frame_id == "imu"
    assert abs(math.hypot(first_imu.linear_acceleration.x, first_imu.linear_acceleration.y, first_imu.linear_acceleration.z) - 9.81) < 0.5
    q = first_imu.orientation
    assert abs(q.x**2 + q.y**2 + q.z**2 + q.w**2 - 1.0) < 1e-9
    scans = by_topic["/scan"]
    assert len(scans) > 10
    scan = scans[0][1]
    assert scan.header.frame_id == "laser" and len(scan.ranges) == 36
    assert all(math.isnan(r) or math.isinf(r) or scan.range_min <= r <= scan.range_max + 1.0 for r in scan.ranges)
    maps = by_topic["/map"]
    assert len(maps) >= 2, "the map as built is published as it grows"
    grid = maps[-1][1]
    assert len(grid.data) == grid.info.width * grid.info.height
    assert set(grid.data.tolist()) <= {-1, 0, 100} and 100 in grid.data.tolist()
    urdf = by_topic["/robot_description"][0][1].data
    assert urdf.startswith("<?xml") and all(f'<link name="link{i}">' in urdf for i in range(12))
    plan = by_topic["/plan"][0][1]
    assert len(plan.poses) >= 2 and plan.header.frame_id == "world"
    decisions = by_topic["/cpg_params"]
    assert len(decisions) >= 2
    assert all(0.0 <= m.amplitude_yaw <= 1.5 and -0.1 <= m.omega_rad_per_tick <= 0.1 for _, m in decisions)
    # Stamps run in time order on each topic and within the run.
    end_ns = rows[-1]["t_s"] * 1e9 + 1e3
    for topic, items in by_topic.items():
        stamps = [t for t, _ in items]
        assert stamps == sorted(stamps) and stamps[-1] <= end_ns, topic


def test_mcap_reader_validates_summary_and_every_crc(recorded):
    path, rows = recorded
    with open(path, "rb") as f:
        reader = mcap_reader.make_reader(f, validate_crcs=True)
        summary = reader.get_summary()
        assert summary is not None and summary.statistics is not None
        assert {c.topic for c in summary.channels.values()} == set(TOPICS)
        assert summary.statistics.message_count == sum(1 for _ in reader.iter_messages())
        assert len(summary.chunk_indexes) >= 2
    with open(path, "rb") as f:
        # Reading front to back checks the chunk CRCs and the data section's.
        streamed = sum(1 for _ in mcap_reader.NonSeekingReader(f, validate_crcs=True).iter_messages())
    assert streamed == summary.statistics.message_count


def test_a_killed_run_leaves_its_finished_chunks_readable(slither_binary, tmp_path):
    path = tmp_path / "killed.mcap"
    run = subprocess.Popen(
        [str(slither_binary), "navigate", "--maze", "12x12", "--seed", "3", "--out", str(tmp_path / "nav"), "--record", str(path)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        deadline = time.monotonic() + 120
        # Wait for two chunks of 256 KiB and part of a third.
        while time.monotonic() < deadline and run.poll() is None and (not path.exists() or path.stat().st_size < 600_000):
            time.sleep(0.05)
        assert run.poll() is None, "the run ended before it could be killed mid-recording"
        run.send_signal(signal.SIGKILL)
    finally:
        run.wait()
    # The recovery read: records front to back, each chunk expanded once
    # its CRC checks, up to the chunk the kill left unfinished.
    channels, recovered = {}, []
    with open(path, "rb") as f:
        try:
            for record in StreamReader(f, validate_crcs=True).records:
                if isinstance(record, Channel):
                    channels[record.id] = record.topic
                elif isinstance(record, Message):
                    recovered.append((channels[record.channel_id], record.data))
        except RecordLengthLimitExceeded:  # the unfinished chunk's length is not written yet
            pass
    joints = [data for topic, data in recovered if topic == "/joint_states"]
    assert len(recovered) > 500 and len(joints) > 50, len(recovered)
    last = get_typestore(Stores.ROS2_JAZZY).deserialize_cdr(joints[-1], "sensor_msgs/msg/JointState")
    assert len(last.position) == 11
