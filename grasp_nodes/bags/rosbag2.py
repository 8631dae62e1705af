"""Standard rosbag2 bags (a folder: metadata.yaml + <name>_0.mcap) at the level of CDR bytes.

Written with the ``mcap`` library alone, so no ROS install is needed; the layout, schemas
(``ros2msg`` text with dependencies, as rosbag2 writes them) and metadata (version 9) are the
ones ``ros2 bag play`` and independent readers (rosbags) accept. Message (de)serialisation is
the caller's business (see :mod:`grasp_nodes.bags.scenebag`).
"""
from __future__ import annotations

import json
import shutil
import struct
import os
import re
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterator

import yaml
from mcap.exceptions import McapError
from mcap.reader import make_reader
from mcap.records import Channel, Message, Schema
from mcap.stream_reader import StreamReader
from mcap.writer import CompressionType, Writer

METADATA_VERSION = 9
_SEP = "=" * 80 + "\n"
_BUILTIN = {"bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16", "int32",
            "uint32", "int64", "uint64", "string", "wstring"}


class _NoAliasDumper(yaml.SafeDumper):
    def ignore_aliases(self, data):
        return True


def _dump(data) -> str:
    return yaml.dump(data, Dumper=_NoAliasDumper, sort_keys=False)


def _reason(e: BaseException) -> str:
    """What went wrong reading a file, without any of its content: a parser's message can quote
    the bytes it read (MCAP's "invalid magic: (83, 69, ...)", YAML's problem snippet), and these
    messages reach logs and /rosout. The exception's type, and a YAML error's position."""
    mark = getattr(e, "problem_mark", None)
    where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
    return f"{type(e).__name__}{where}"


class BagError(RuntimeError):
    """A bag could not be read or written: missing/corrupt files, unknown schema or topic."""


# --------------------------------------------------------------------------------------------
# message definitions
def _share_dirs() -> list[Path]:
    dirs = [Path(p) / "share" for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    dirs.append(Path(sys.prefix) / "share")
    return dirs


def _msg_file(pkg: str, name: str) -> Path:
    for d in _share_dirs():
        f = d / pkg / "msg" / f"{name}.msg"
        if f.is_file():
            return f
    raise BagError(f"no message definition for {pkg}/msg/{name} (searched {', '.join(map(str, _share_dirs()))})")


def _strip_comments(text: str) -> list[str]:
    out = []
    for line in text.splitlines():
        s = line.split("#", 1)[0].strip() if not re.match(r"^\s*string\s+\w+\s*=", line) else line.strip()
        if s:
            out.append(s)
    return out


def _deps(pkg: str, text: str) -> list[str]:
    """Nested message types named by the fields of one definition (constants skipped)."""
    deps = []
    for line in _strip_comments(text):
        if re.match(r"^\S+\s+\w+\s*=", line):
            continue  # a constant
        base = re.sub(r"\[.*\]$", "", line.split()[0])
        base = re.sub(r"<=\d+", "", base)
        if base in _BUILTIN:
            continue
        if "/" in base:
            p, n = base.split("/")[0], base.split("/")[-1]
        else:
            p, n = ("std_msgs", "Header") if base == "Header" else (pkg, base)
        deps.append(f"{p}/msg/{n}")
    return deps


def message_definition(msg_type: str) -> str:
    """The ros2msg schema text of ``pkg/msg/Name`` with all nested definitions appended."""
    try:
        pkg, kind, name = msg_type.split("/")
    except ValueError:
        raise BagError(f"message type must look like 'pkg/msg/Name', got {msg_type!r}") from None
    if kind != "msg":
        raise BagError(f"only msg types can be recorded, got {msg_type!r}")
    main = _msg_file(pkg, name).read_text(encoding="utf-8")
    seen, order, stack = {msg_type}, [], list(_deps(pkg, main))
    while stack:
        t = stack.pop(0)
        if t in seen:
            continue
        seen.add(t)
        p, _, n = t.split("/")
        txt = _msg_file(p, n).read_text(encoding="utf-8")
        order.append((t, txt))
        stack.extend(_deps(p, txt))
    parts = [main.rstrip("\n") + "\n"]
    for t, txt in order:
        parts.append(_SEP + f"MSG: {t.replace('/msg/', '/')}\n" + txt.rstrip("\n") + "\n")
    return "".join(parts)


def type_hash(msg_type: str) -> str:
    """RIHS01 type description hash from the interface's .json (empty when unknown)."""
    pkg, _, name = msg_type.split("/")
    for d in _share_dirs():
        f = d / pkg / "msg" / f"{name}.json"
        if f.is_file():
            try:
                for h in json.loads(f.read_text()).get("type_hashes", []):
                    if h.get("type_name") == msg_type:
                        return h.get("hash_string", "")
            except (OSError, ValueError):
                return ""
    return ""


# --------------------------------------------------------------------------------------------
@dataclass
class TopicInfo:
    name: str
    type: str
    count: int = 0
    qos: list = field(default_factory=list)


@dataclass(frozen=True)
class BagMessage:
    topic: str
    type: str
    log_time_ns: int
    data: bytes


def sensor_qos_profile(reliability: str = "best_effort", depth: int = 5) -> dict:
    """A rosbag2 (v9) offered_qos_profiles entry."""
    zero = {"sec": 0, "nsec": 0}
    return {"history": "keep_last", "depth": depth, "reliability": reliability, "durability": "volatile",
            "deadline": zero, "lifespan": zero, "liveliness": "automatic",
            "liveliness_lease_duration": zero, "avoid_ros_namespace_conventions": False}


class BagWriter:
    """Write a rosbag2 MCAP bag. ``with BagWriter(dir) as w: w.add_topic(...); w.write(...)``.

    The folder must not exist yet. Chunks are flushed every ``chunk_size`` bytes, so a crash
    loses at most the open chunk; metadata.yaml is rewritten on :meth:`close`.
    """

    def __init__(self, path: str | os.PathLike, chunk_size: int = 1 << 20, compression: str = "zstd",
                 stem: str | None = None):
        self.path = Path(path)
        if self.path.exists():
            raise BagError(f"bag folder {self.path} already exists")
        self.path.mkdir(parents=True)
        self.file = self.path / f"{stem or self.path.name}_0.mcap"
        self._fh = open(self.file, "wb")
        comp = {"zstd": CompressionType.ZSTD, "lz4": CompressionType.LZ4, "none": CompressionType.NONE}[compression]
        self._w = Writer(self._fh, chunk_size=chunk_size, compression=comp)
        self._w.start(profile="ros2", library="grasp_nodes")
        self._topics: dict[str, TopicInfo] = {}
        self._channels: dict[str, int] = {}
        self._schemas: dict[str, int] = {}
        self._t0: int | None = None
        self._t1: int | None = None
        self._closed = False
        self._write_metadata()

    def add_topic(self, name: str, msg_type: str, qos: list | None = None) -> None:
        if name in self._topics:
            if self._topics[name].type != msg_type:
                raise BagError(f"topic {name} already recorded with type {self._topics[name].type}")
            return
        if msg_type not in self._schemas:
            self._schemas[msg_type] = self._w.register_schema(
                name=msg_type, encoding="ros2msg", data=message_definition(msg_type).encode())
        qos = list(qos or [])
        self._channels[name] = self._w.register_channel(
            topic=name, message_encoding="cdr", schema_id=self._schemas[msg_type],
            metadata={"offered_qos_profiles": _dump(qos) if qos else ""})
        self._topics[name] = TopicInfo(name, msg_type, 0, qos)

    def write(self, topic: str, data: bytes, log_time_ns: int, publish_time_ns: int | None = None) -> None:
        if self._closed:
            raise BagError("bag writer is closed")
        if topic not in self._topics:
            raise BagError(f"topic {topic} was not added")
        t = int(log_time_ns)
        info = self._topics[topic]
        self._w.add_message(self._channels[topic], log_time=t, data=bytes(data),
                            publish_time=int(publish_time_ns if publish_time_ns is not None else t),
                            sequence=info.count)
        info.count += 1
        self._t0 = t if self._t0 is None else min(self._t0, t)
        self._t1 = t if self._t1 is None else max(self._t1, t)

    def _metadata(self) -> dict:
        t0 = self._t0 or 0
        dur = (self._t1 - self._t0) if self._t0 is not None else 0
        count = sum(t.count for t in self._topics.values())
        return {"rosbag2_bagfile_information": {
            "version": METADATA_VERSION,
            "storage_identifier": "mcap",
            "duration": {"nanoseconds": dur},
            "starting_time": {"nanoseconds_since_epoch": t0},
            "message_count": count,
            "topics_with_message_count": [
                {"topic_metadata": {"name": t.name, "type": t.type, "serialization_format": "cdr",
                                    "offered_qos_profiles": t.qos, "type_description_hash": type_hash(t.type)},
                 "message_count": t.count} for t in self._topics.values()],
            "compression_format": "",
            "compression_mode": "",
            "relative_file_paths": [self.file.name],
            "files": [{"path": self.file.name, "starting_time": {"nanoseconds_since_epoch": t0},
                       "duration": {"nanoseconds": dur}, "message_count": count}],
            "custom_data": {"writer": "grasp_nodes"},
            "ros_distro": "jazzy",
        }}

    def _write_metadata(self) -> None:
        tmp = self.path / "metadata.yaml.tmp"
        tmp.write_text(_dump(self._metadata()), encoding="utf-8")
        tmp.replace(self.path / "metadata.yaml")

    def flush(self) -> None:
        """Close the open chunk so everything written so far is on disk, and update metadata.yaml."""
        self._w.flush()
        self._fh.flush()
        os.fsync(self._fh.fileno())
        self._write_metadata()

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        self._w.add_metadata("rosbag2", {"serialized_metadata": _dump(
            self._metadata()["rosbag2_bagfile_information"]), "ros_distro": "jazzy"})
        self._w.finish()
        self._fh.close()
        self._write_metadata()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


class BagReader:
    """Read a rosbag2 MCAP bag folder (or a bare .mcap file)."""

    def __init__(self, path: str | os.PathLike):
        p = Path(path)
        if not p.exists():
            raise BagError(f"bag {p} does not exist")
        if p.is_dir():
            meta = p / "metadata.yaml"
            if not meta.is_file():
                raise BagError(f"bag folder {p} has no metadata.yaml")
            try:
                info = yaml.safe_load(meta.read_text(encoding="utf-8"))["rosbag2_bagfile_information"]
                files = [p / f for f in info["relative_file_paths"]]
            except (KeyError, TypeError, yaml.YAMLError) as e:
                raise BagError(f"bag {p}: unreadable metadata.yaml ({_reason(e)})") from None
            if info.get("storage_identifier") != "mcap":
                raise BagError(f"bag {p}: its storage is not mcap (only MCAP bags are read)")
        else:
            files = [p]
        for f in files:
            if not f.is_file():
                raise BagError(f"bag {p}: data file {f.name} is missing")
        self.path = p
        self.files = files
        self.topics: dict[str, TopicInfo] = {}
        self._complete: dict[Path, bool] = {}
        self._scan_summary()

    def _scan_summary(self) -> None:
        for f in self.files:
            with open(f, "rb") as fh:
                try:
                    reader = make_reader(fh)
                    summary = reader.get_summary()
                except (McapError, ValueError, EOFError, OSError, KeyError) as e:
                    summary, err = None, e
                else:
                    err = None
                self._complete[f] = summary is not None
                if summary is None:
                    # No summary (a truncated file): fall back to a linear scan of what is there.
                    self._scan_linear(f, err)
                    continue
                for ch in summary.channels.values():
                    sch = summary.schemas.get(ch.schema_id)
                    self._add_channel(ch, sch, f)
                    self.topics[ch.topic].count += summary.statistics.channel_message_counts.get(ch.id, 0) \
                        if summary.statistics else 0

    def _add_channel(self, ch, sch, f) -> None:
        if ch.message_encoding != "cdr":
            raise BagError(f"{f.name}: topic {ch.topic} has encoding {ch.message_encoding!r}, not cdr")
        if sch is None or sch.encoding != "ros2msg":
            raise BagError(f"{f.name}: topic {ch.topic} has an unknown schema "
                           f"({sch.encoding if sch else 'none'!r}); expected ros2msg")
        if ch.topic not in self.topics:
            self.topics[ch.topic] = TopicInfo(ch.topic, sch.name, 0)

    def _scan_linear(self, f: Path, err) -> None:
        try:
            for sch, ch, _ in self._iter_file(f, None, linear=True):
                self._add_channel(ch, sch, f)
                self.topics[ch.topic].count += 1
        except BagError:
            raise
        except Exception as e:  # noqa: BLE001 - any decoder failure means a corrupt file
            if not self.topics:
                raise BagError(f"bag {self.path}: {f.name} is not a readable MCAP file "
                               f"({_reason(err or e)})") from None

    @staticmethod
    def _iter_file(f: Path, topics, linear: bool = False):
        with open(f, "rb") as fh:
            if linear:
                # Record by record, so a truncated tail still yields every complete chunk before it.
                schemas, channels = {}, {}
                for rec in StreamReader(fh, skip_magic=False).records:
                    if isinstance(rec, Schema):
                        schemas[rec.id] = rec
                    elif isinstance(rec, Channel):
                        channels[rec.id] = rec
                    elif isinstance(rec, Message):
                        ch = channels.get(rec.channel_id)
                        if ch is not None and (topics is None or ch.topic in topics):
                            yield schemas.get(ch.schema_id), ch, rec
                return
            reader = make_reader(fh)
            yield from reader.iter_messages(topics=topics, log_time_order=True)

    def messages(self, topics: list[str] | None = None) -> Iterator[BagMessage]:
        """Yield messages in log-time order; stops cleanly at a truncated tail."""
        if topics is not None:
            missing = [t for t in topics if t not in self.topics]
            if missing:
                raise BagError(f"bag {self.path} has no topic(s) {', '.join(missing)}; "
                               f"it has {', '.join(sorted(self.topics))}")
        for f in self.files:
            # A complete file is read through its index in log-time order; a truncated one
            # (no summary) linearly, up to the last readable record.
            complete = self._complete.get(f, False)
            try:
                for sch, ch, msg in self._iter_file(f, topics, linear=not complete):
                    yield BagMessage(ch.topic, sch.name if sch else "", msg.log_time, bytes(msg.data))
            except (McapError, ValueError, EOFError, KeyError, OSError, struct.error) as e:
                if complete:
                    raise BagError(f"bag {self.path}: {f.name} is corrupt ({_reason(e)})") from None
                # truncated tail: everything before it was yielded

    @property
    def message_count(self) -> int:
        return sum(t.count for t in self.topics.values())


def repair_bag(path: str | os.PathLike) -> int:
    """Rewrite a bag whose MCAP lost its tail (a killed recorder) into a complete one, in place.

    Every message that can still be read (up to the last complete chunk) is kept, with its
    topic, type and log time; returns their number. A complete bag is left as it is.
    """
    p = Path(path)
    reader = BagReader(p)
    if all(reader._complete.get(f, False) for f in reader.files):
        return reader.message_count
    tmp = p.with_name(p.name + ".repairing")
    if tmp.exists():
        raise BagError(f"{tmp} exists (an interrupted repair?); remove it first")
    n = 0
    with BagWriter(tmp, stem=p.name) as writer:
        for m in reader.messages():
            writer.add_topic(m.topic, m.type)
            writer.write(m.topic, m.data, m.log_time_ns)
            n += 1
    backup = p.with_name(p.name + ".truncated")
    p.replace(backup)
    tmp.replace(p)
    shutil.rmtree(backup)
    return n
