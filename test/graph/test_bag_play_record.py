"""bag_player -> scene_recorder across processes: the recorded messages equal the played ones."""
from __future__ import annotations

import numpy as np
from rosharness import Proc, processes, ros_env, wait_for

from grasp_nodes.bags import BagReader
from grasp_nodes.bags.rosbag2 import repair_bag
from grasp_nodes.bags.scenebag import SceneBagWriter, read_typed
from grasp_nodes.conversions import Intrinsics

TOPICS = ["/camera/color/image_raw", "/camera/aligned_depth_to_color/image_raw", "/camera/color/camera_info",
          "/camera/extrinsic", "/instruction", "/tf_static"]


def start(procs, layout, exe: str, env, log, **params) -> Proc:
    """Start an installed executable with ``-p name:=value`` parameters; it joins ``procs``."""
    args = [a for k, v in params.items() for a in ("-p", f"{k}:={v}")]
    p = Proc([str(layout.exe(exe)), "--ros-args", *args], env, log)
    procs.append(p)
    return p


def start_recorder(procs, layout, env, tmp_path, topics, dst, **params) -> Proc:
    topic_list = "[" + ",".join(f"'{t}'" for t in topics) + "]"
    rec = start(procs, layout, "scene_recorder", env, tmp_path / "rec.log", topics=topic_list,
                output_path=dst, **params)
    rec.wait_output("recording", timeout=30)
    return rec


def make_bag(path, n=6, size=(480, 640)):
    rng = np.random.default_rng(5)
    intr = Intrinsics(size[1], size[0], 615.0, 615.0, size[1] / 2, size[0] / 2)
    with SceneBagWriter(path) as w:
        w.write_instruction("pick up the mug by its handle", 1_000_000_000)
        for i in range(n):
            w.write_frame(1_000_000_000 + i * 100_000_000,
                          rng.integers(0, 255, size=(*size, 3), dtype=np.uint8),
                          rng.uniform(0.3, 2.0, size=size).astype(np.float32), intr, np.eye(4))


def test_play_then_record_equals(install_layout, domain_id, tmp_path):
    src, dst = tmp_path / "src", tmp_path / "rec"
    make_bag(src)
    env = ros_env(domain_id, install_layout.env())
    with processes() as procs:
        rec = start_recorder(procs, install_layout, env, tmp_path, TOPICS, dst)
        play = start(procs, install_layout, "bag_player", env, tmp_path / "play.log", bag_path=src,
                     wait_for_subscribers=1, wait_timeout_s=30.0)
        assert play.wait(60) == 0, play.output()
        # 6 frames x (colour, depth, info, extrinsic) + the instruction + /tf_static once
        assert "playback finished: 26 messages" in play.output()
        # the recorder is still running when the player is done (stopping it finalises the bag)
        wait_for(lambda: rec.p.poll() is None, 1)
        assert rec.stop() == 0, rec.output()
    # DDS pads serialized payloads to 4 bytes, so compare the decoded messages (payload + stamps).
    played = {t: [msg for _, _, msg in read_typed(src, [t])] for t in TOPICS}
    reader = BagReader(dst)
    got = {t: [msg for _, _, msg in read_typed(dst, [t])] for t in TOPICS if t in reader.topics}
    for t in TOPICS:
        assert len(got.get(t, [])) == len(played[t]), f"{t}: recorded {len(got.get(t, []))} of {len(played[t])}"
        assert got[t] == played[t], t
    assert reader.topics["/camera/color/image_raw"].type == "sensor_msgs/msg/Image"


def test_player_rate_and_offset(install_layout, domain_id, tmp_path):
    src, dst = tmp_path / "src", tmp_path / "rec"
    make_bag(src, n=10, size=(48, 64))
    env = ros_env(domain_id, install_layout.env())
    with processes() as procs:
        rec = start_recorder(procs, install_layout, env, tmp_path, ["/camera/color/image_raw"], dst)
        play = start(procs, install_layout, "bag_player", env, tmp_path / "play.log", bag_path=src, rate=4.0,
                     start_offset_s=0.5, topics="['/camera/color/image_raw']", wait_for_subscribers=1)
        assert play.wait(60) == 0, play.output()
        assert rec.stop() == 0
    msgs = list(BagReader(dst).messages())
    # frames at 1.0..1.9 s; offset 0.5 s skips the first five
    assert len(msgs) == 5, play.output()
    dt = np.diff([m.log_time_ns for m in msgs]) / 1e9
    assert np.median(dt) < 0.1  # 0.1 s of bag time at rate 4 -> ~0.025 s


def test_player_rejects_unreadable_bag(install_layout, domain_id, tmp_path):
    bad = tmp_path / "bad"
    bad.mkdir()
    (bad / "metadata.yaml").write_text("rosbag2_bagfile_information: {storage_identifier: mcap, "
                                       "relative_file_paths: [bad_0.mcap]}\n")
    secret = b"SECRET_TOKEN=hunter2\n"
    (bad / "bad_0.mcap").write_bytes(secret * 100)
    (tmp_path / "credentials").write_bytes(secret)
    env = ros_env(domain_id, install_layout.env())
    with processes() as procs:
        p = Proc([str(install_layout.exe("bag_player")), "--ros-args", "-p", f"bag_path:={bad}"], env,
                 tmp_path / "p.log")
        procs.append(p)
        assert p.wait(30) == 3
        assert "cannot play bag" in p.output() and "not a readable MCAP" in p.output()
        # a bag_path naming any readable file: the error names it, and shows none of its bytes
        p1 = Proc([str(install_layout.exe("bag_player")), "--ros-args", "-p",
                   f"bag_path:={tmp_path / 'credentials'}"], env, tmp_path / "p1.log")
        procs.append(p1)
        assert p1.wait(30) == 3
        for out in (p.output(), p1.output()):
            assert "hunter2" not in out and "SECRET" not in out, out
            assert ", ".join(str(b) for b in secret[:4]) not in out, out      # nor as byte values
        p2 = Proc([str(install_layout.exe("bag_player")), "--ros-args", "-p", "rate:=-1.0",
                   "-p", f"bag_path:={bad}"], env, tmp_path / "p2.log")
        procs.append(p2)
        assert p2.wait(30) != 0


def test_recorder_killed_mid_recording_leaves_a_readable_bag(install_layout, domain_id, tmp_path):
    """SIGKILL (no chance to finalise): rosbags and our reader still read up to the last flushed chunk."""
    import signal
    from rosbags.rosbag2 import Reader

    src, dst = tmp_path / "src", tmp_path / "rec"
    make_bag(src, n=30, size=(48, 64))
    env = ros_env(domain_id, install_layout.env())
    with processes() as procs:
        rec = start_recorder(procs, install_layout, env, tmp_path, ["/camera/color/image_raw"], dst,
                             flush_period_s=0.2)
        play = start(procs, install_layout, "bag_player", env, tmp_path / "play.log", bag_path=src,
                     topics="['/camera/color/image_raw']", wait_for_subscribers=1)
        assert play.wait(60) == 0
        wait_for(lambda: "subscribed" in rec.output(), 5)
        import time as _t
        _t.sleep(0.6)   # at least two flush periods after the last message
        assert rec.stop(signal.SIGKILL) == -signal.SIGKILL
    msgs = list(BagReader(dst).messages())
    assert len(msgs) >= 25, len(msgs)
    # the MCAP has no footer: our reader reads it linearly; `repair_bag` makes it complete again,
    # and then an independent reader (rosbags) reads every message
    assert repair_bag(dst) == len(msgs)
    with Reader(dst) as r:
        data = [raw for _, _, raw in r.messages()]
    assert data == [m.data for m in msgs]
