"""MCAP bags laid out the way rosbag2's MCAP storage (Jazzy) writes them; no rclpy here.

Profile `ros2`; one `ros2msg` schema per type holding the type's .msg text followed by every
dependency ("=" * 80, "MSG: pkg/Type", text) depth-first, once each; one `cdr` channel per
topic with `offered_qos_profiles` (YAML) and `topic_type_hash` metadata; log_time = receive
time and publish_time = source time, in nanoseconds. Service events (`pkg/srv/Name_Event`)
get a schema built from the .srv file, and action parts (`pkg/action/Name_FeedbackMessage`, the
goal and result services' `_SendGoal_Event` / `_GetResult_Event`) one built from the .action
file, so `rosbags`, mcap_ros2 and Foxglove can decode them.
"""

from __future__ import annotations

import datetime
import os
import pathlib
import re
import struct
from collections import Counter
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass, field, replace

import yaml
from mcap.exceptions import McapError
from mcap.reader import NonSeekingReader, make_reader
from mcap.writer import MCAP0_MAGIC, CompressionType, Writer

from ccav_core.errors import CcavError

PROFILE = "ros2"
SCHEMA_ENCODING = "ros2msg"
MESSAGE_ENCODING = "cdr"
PROGRESS_MESSAGES = 5_000  # iter_raw_messages reports its position this often
SEPARATOR = "=" * 80
PRIMITIVE_TYPES = frozenset(
    {
        "bool",
        "byte",
        "char",
        "float32",
        "float64",
        "int8",
        "uint8",
        "int16",
        "uint16",
        "int32",
        "uint32",
        "int64",
        "uint64",
        "string",
        "wstring",
        "time",
        "duration",
    }
)


class MessageDefinitionNotFound(LookupError):
    """No .msg/.srv file for a type under any prefix of AMENT_PREFIX_PATH."""


class NotAnMcapFile(CcavError):
    """The file does not start with the MCAP magic bytes."""


def check_mcap_magic(path: pathlib.Path | str) -> None:
    """Raise NotAnMcapFile unless the file starts with MCAP's 8 magic bytes (OSError if unreadable)."""
    with open(path, "rb") as stream:
        head = stream.read(len(MCAP0_MAGIC))
    if head != MCAP0_MAGIC:
        raise NotAnMcapFile(
            f"{path}: not an MCAP file ({'empty' if not head else 'no MCAP magic bytes at its start'})"
        )


def _prefixes() -> list[pathlib.Path]:
    return [pathlib.Path(p) for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]


def _interface_file(package: str, kind: str, name: str, prefixes: Sequence[pathlib.Path]) -> str:
    for prefix in prefixes:
        path = prefix / "share" / package / kind / f"{name}.{kind}"
        if path.is_file():
            return path.read_text()
    raise MessageDefinitionNotFound(
        f"{package}/{kind}/{name}: no {name}.{kind} in AMENT_PREFIX_PATH"
    )


def _split_type(type_name: str) -> tuple[str, str, str]:
    """'pkg/msg/Name' or 'pkg/Name' -> (pkg, kind, Name)."""
    parts = type_name.split("/")
    if len(parts) == 3:
        return parts[0], parts[1], parts[2]
    if len(parts) == 2:
        return parts[0], "msg", parts[1]
    raise ValueError(f"not a ROS interface type name: {type_name!r}")


def _field_types(text: str, package: str) -> list[str]:
    """Fully qualified names of the non-primitive field types of a .msg text, in order."""
    found = []
    for line in text.splitlines():
        tokens = line.split("#", 1)[0].split()
        if len(tokens) < 2:
            continue
        base = re.sub(r"\[.*\]$", "", tokens[0])
        base = re.sub(r"<=\d+$", "", base)
        if base in PRIMITIVE_TYPES:
            continue
        if base == "Header":
            base = "std_msgs/Header"
        found.append(base if "/" in base else f"{package}/{base}")
    return found


def _service_parts(package: str, service: str, prefixes: Sequence[pathlib.Path]) -> dict[str, str]:
    request, _, response = _interface_file(package, "srv", service, prefixes).partition("\n---")
    return {"Request": request.strip("\n"), "Response": response.strip("\n")}


ACTION_PART_INDEX = {"Goal": 0, "Result": 1, "Feedback": 2}  # the three parts of a .action file


def _action_text(package: str, name: str, prefixes: Sequence[pathlib.Path]) -> str | None:
    """The text of an action part, as rosidl generates it: `Name_Goal`, `_Result`, `_Feedback`,
    `_FeedbackMessage` (the feedback topic), `_SendGoal_Request|Response|Event` and
    `_GetResult_Request|Response|Event` (the goal and result services and their introspection
    events, which rosbag2 records); None when `name` is not such a part."""
    action, _, part = name.partition("_")
    if part in ACTION_PART_INDEX:
        text = _interface_file(package, "action", action, prefixes)
        return re.split(r"^---\s*$", text, flags=re.M)[ACTION_PART_INDEX[part]].strip("\n")
    prefix = f"{package}/{action}"
    service, _, service_part = part.partition("_")
    parts = {
        "FeedbackMessage": f"unique_identifier_msgs/UUID goal_id\n{prefix}_Feedback feedback",
        "SendGoal_Request": f"unique_identifier_msgs/UUID goal_id\n{prefix}_Goal goal",
        "SendGoal_Response": "bool accepted\nbuiltin_interfaces/Time stamp",
        "GetResult_Request": "unique_identifier_msgs/UUID goal_id",
        "GetResult_Response": f"int8 status\n{prefix}_Result result",
    }
    if part in parts:
        _interface_file(package, "action", action, prefixes)  # MessageDefinitionNotFound if none
        return parts[part]
    if service in ("SendGoal", "GetResult") and service_part == "Event":
        _interface_file(package, "action", action, prefixes)
        return (
            f"service_msgs/ServiceEventInfo info\n{prefix}_{service}_Request[<=1] request\n"
            f"{prefix}_{service}_Response[<=1] response\n"
        )
    return None


def _definition_text(type_name: str, prefixes: Sequence[pathlib.Path]) -> str:
    """The interface text of one type: a message, a service part, a service event, or an
    action part (`_action_text`).

    Service and action parts are also accepted as 'pkg/Name_Request' (the two-part form that
    ros2msg field types use, and that mcap_ros2 requires).
    """
    package, kind, name = _split_type(type_name)
    service, _, part = name.rpartition("_")
    if kind == "action" or (kind == "msg" and "_" in name):
        try:
            text = _action_text(package, name, prefixes)
        except MessageDefinitionNotFound:
            if kind == "action":
                raise
            text = None
        if text is not None:
            return text
    if kind == "msg" and part in ("Request", "Response"):
        try:
            return _interface_file(package, "msg", name, prefixes)
        except MessageDefinitionNotFound:
            kind = "srv"
    if kind == "msg":
        return _interface_file(package, "msg", name, prefixes)
    if kind == "srv" and part in ("Request", "Response"):
        return _service_parts(package, service, prefixes)[part]
    if kind == "srv" and part == "Event":
        return (
            f"service_msgs/ServiceEventInfo info\n{package}/{service}_Request[<=1] request\n"
            f"{package}/{service}_Response[<=1] response\n"
        )
    raise MessageDefinitionNotFound(f"unsupported interface type {type_name!r}")


def message_definition(type_name: str, prefixes: Sequence[pathlib.Path] | None = None) -> str:
    """The complete ros2msg definition of `type_name` (rosbag2's message_definition_encoding)."""
    prefixes = _prefixes() if prefixes is None else prefixes
    text = _definition_text(type_name, prefixes)
    package = _split_type(type_name)[0]
    parts = [text.rstrip("\n")]
    seen: set[str] = set()

    def add_dependencies(body: str, owner_package: str) -> None:
        for dependency in _field_types(body, owner_package):
            pkg, kind, name = _split_type(dependency)
            key = f"{pkg}/{kind}/{name}"
            if key in seen:
                continue
            seen.add(key)
            dep_text = _definition_text(key, prefixes)
            parts.append(f"{SEPARATOR}\nMSG: {pkg}/{name}\n{dep_text.rstrip(chr(10))}")
            add_dependencies(dep_text, pkg)

    add_dependencies(text, package)
    return "\n".join(parts) + "\n"


def qos_profiles_yaml(profiles: Iterable[dict]) -> str:
    """offered_qos_profiles metadata: a YAML list of QoS maps, enums spelled as Jazzy does."""
    return yaml.safe_dump(list(profiles), sort_keys=False, default_flow_style=False)


@dataclass
class BagWriter:
    """Writes raw CDR messages to one MCAP file; flush() bounds what a kill -9 can lose."""

    path: pathlib.Path
    chunk_size_bytes: int = 1024 * 1024
    compression: CompressionType = CompressionType.ZSTD
    _writer: Writer = field(init=False)
    _channels: dict[str, int] = field(init=False, default_factory=dict)
    _schemas: dict[str, int] = field(init=False, default_factory=dict)
    _sequence: Counter = field(init=False, default_factory=Counter)
    message_count: int = field(init=False, default=0)

    def __post_init__(self) -> None:
        self.path = pathlib.Path(self.path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._stream = open(self.path, "wb")
        self._writer = Writer(
            self._stream, chunk_size=self.chunk_size_bytes, compression=self.compression
        )
        self._writer.start(profile=PROFILE, library="ccav_recorder")

    def has_topic(self, topic: str) -> bool:
        return topic in self._channels

    def add_topic(
        self,
        topic: str,
        type_name: str,
        offered_qos_yaml: str = "",
        type_hash: str = "",
        definition: str | None = None,
    ) -> None:
        if topic in self._channels:
            return
        if type_name not in self._schemas:
            text = message_definition(type_name) if definition is None else definition
            self._schemas[type_name] = self._writer.register_schema(
                name=type_name, encoding=SCHEMA_ENCODING, data=text.encode()
            )
        self._channels[topic] = self._writer.register_channel(
            topic=topic,
            message_encoding=MESSAGE_ENCODING,
            schema_id=self._schemas[type_name],
            metadata={"offered_qos_profiles": offered_qos_yaml, "topic_type_hash": type_hash},
        )

    def write(self, topic: str, data: bytes, log_time_ns: int, publish_time_ns: int) -> None:
        channel_id = self._channels[topic]
        self._writer.add_message(
            channel_id=channel_id,
            log_time=log_time_ns,
            data=data,
            publish_time=publish_time_ns,
            sequence=self._sequence[channel_id],
        )
        self._sequence[channel_id] += 1
        self.message_count += 1

    def flush(self) -> None:
        """Close the open chunk and push it to the OS (survives a kill -9 of this process)."""
        self._writer.flush()
        self._stream.flush()

    def close(self) -> None:
        """Write the summary, indexes and footer (what a clean stop must do)."""
        self._writer.finish()
        self._stream.close()


@dataclass(frozen=True)
class TopicInfo:
    topic: str
    type_name: str
    message_count: int
    serialization_format: str = MESSAGE_ENCODING
    offered_qos_yaml: str = ""  # the channel's offered_qos_profiles metadata

    @property
    def offered_qos_profiles(self) -> list[dict]:
        try:
            profiles = yaml.safe_load(self.offered_qos_yaml) if self.offered_qos_yaml else []
        except yaml.YAMLError:
            return []
        return [p for p in profiles if isinstance(p, dict)] if isinstance(profiles, list) else []


@dataclass(frozen=True)
class BagInfo:
    path: pathlib.Path
    complete: bool  # summary and footer present (a clean stop)
    size_bytes: int
    message_count: int
    start_ns: int
    end_ns: int
    topics: tuple[TopicInfo, ...]  # natural order of topic names (bs_2 before bs_10)
    ros_distro: str = ""  # from rosbag2's "rosbag2" metadata record, when the file has one

    @property
    def duration_s(self) -> float:
        return (self.end_ns - self.start_ns) / 1e9 if self.message_count else 0.0


def natural_key(text: str) -> tuple:
    """Sort key that orders embedded numbers by value: /ccav/bs_2 before /ccav/bs_10."""
    return tuple(int(part) if part.isdigit() else part for part in re.split(r"(\d+)", text))


def _iter_records(stream) -> Iterator[tuple]:
    """(schema, channel, message) records in file order, stopping at a torn end.

    A killed writer leaves no summary or footer: every message of the complete chunks is
    yielded, then the partial record at the end is dropped.
    """
    try:
        yield from NonSeekingReader(stream).iter_messages(log_time_order=False)
    except (McapError, EOFError, struct.error):
        return


def iter_raw_messages(
    path: pathlib.Path | str, on_bytes_read: Callable[[int], None] | None = None
) -> Iterator[tuple[str, str, bytes, int, int]]:
    """(topic, type, cdr bytes, log_time_ns, publish_time_ns) in file order (torn files too);
    `on_bytes_read(position)` is told how far into the file it has read every
    PROGRESS_MESSAGES messages and at the end. Raises NotAnMcapFile for a file that is not
    MCAP at all."""
    check_mcap_magic(path)
    with open(path, "rb") as stream:
        for count, (schema, channel, message) in enumerate(_iter_records(stream), 1):
            if on_bytes_read is not None and count % PROGRESS_MESSAGES == 0:
                on_bytes_read(stream.tell())
            yield (
                channel.topic,
                schema.name if schema else "",
                message.data,
                message.log_time,
                message.publish_time,
            )
        if on_bytes_read is not None:
            on_bytes_read(stream.tell())


def recorded_definitions(path: pathlib.Path | str) -> dict[str, str]:
    """Type name -> the ros2msg definition a recording's schemas hold (from its summary; {} for
    a torn file, which has none)."""
    try:
        with open(path, "rb") as stream:
            summary = make_reader(stream).get_summary()
    except (McapError, EOFError, ValueError, AssertionError, struct.error, OSError):
        return {}
    if summary is None:
        return {}
    return {s.name: s.data.decode("utf-8", "replace") for s in summary.schemas.values()}


def layout(definition: str) -> list[str]:
    """The lines of a ros2msg definition that decide its CDR layout: no comments, blank lines
    or constants."""
    lines = (line.split("#", 1)[0].strip() for line in definition.splitlines())
    return [line for line in lines if line and "=" not in line]


class MessageDecoder:
    """Decodes recorded CDR into ROS messages; a message that cannot be decoded as its channel's
    type (malformed, truncated, an unknown type) gives None and is counted in ``malformed`` by
    topic, so one bad message never ends a replay. With the recording's own definitions
    (``recorded_definitions``), a type whose recorded layout is not this build's (a recording
    made before a message changed) is decoded by that layout instead (mcap_ros2's dynamic
    decoder: objects with the recorded fields, slower than rclpy's)."""

    def __init__(self, definitions: dict[str, str] | None = None) -> None:
        self.malformed: Counter[str] = Counter()
        self.by_recorded_layout: Counter[str] = Counter()  # type -> messages decoded that way
        self._definitions = definitions or {}
        self._readers: dict[str, Callable[[bytes], object] | None] = {}

    def _recorded_reader(self, type_name: str) -> Callable[[bytes], object] | None:
        """The recorded layout's decoder of ``type_name``; None when it is this build's."""
        if type_name not in self._readers:
            from mcap_ros2._dynamic import generate_dynamic

            recorded, reader = self._definitions.get(type_name), None
            try:
                current = message_definition(type_name)
            except MessageDefinitionNotFound:
                current = ""
            if recorded and layout(recorded) != layout(current):
                try:
                    reader = generate_dynamic(type_name, recorded)[type_name]
                except Exception:  # a definition the dynamic decoder cannot read
                    reader = None
            self._readers[type_name] = reader
        return self._readers[type_name]

    def decode(self, topic: str, type_name: str, data: bytes) -> object | None:
        from rclpy.serialization import deserialize_message

        from ccav_ros.interfaces import interface_class

        try:
            if (reader := self._recorded_reader(type_name)) is not None:
                message = reader(data)
                self.by_recorded_layout[type_name] += 1
                return message
            return deserialize_message(data, interface_class(type_name))
        except Exception:  # RMWError, or the dynamic decoder's errors: bad CDR
            self.malformed[topic] += 1
            return None


def _ros_distro(reader) -> str:
    """The distro rosbag2 notes in its "rosbag2" metadata record ("" for our recorder's files)."""
    try:
        return next(
            (
                m.metadata.get("ROS_DISTRO") or m.metadata.get("ros_distro", "")
                for m in reader.iter_metadata()
                if m.name == "rosbag2"
            ),
            "",
        )
    except (McapError, EOFError, ValueError, AssertionError, struct.error):
        return ""


def bag_info(path: pathlib.Path | str) -> BagInfo:
    """Topics, message counts and time span; from the summary, or by scanning a torn file.
    Raises NotAnMcapFile for a file without the MCAP magic, OSError for a missing one."""
    path = pathlib.Path(path)
    size = path.stat().st_size
    check_mcap_magic(path)
    try:
        with open(path, "rb") as stream:
            reader = make_reader(stream)
            summary = reader.get_summary()
            distro = _ros_distro(reader) if summary is not None else ""
    except (McapError, EOFError, ValueError, AssertionError, struct.error):
        summary = None
    if summary is not None and summary.statistics is not None:
        stats = summary.statistics
        topics = tuple(
            sorted(
                (
                    TopicInfo(
                        ch.topic,
                        summary.schemas[ch.schema_id].name
                        if ch.schema_id in summary.schemas
                        else "",
                        stats.channel_message_counts.get(ch.id, 0),
                        ch.message_encoding,
                        ch.metadata.get("offered_qos_profiles", ""),
                    )
                    for ch in summary.channels.values()
                ),
                key=lambda t: natural_key(t.topic),
            )
        )
        return BagInfo(
            path,
            True,
            size,
            stats.message_count,
            stats.message_start_time,
            stats.message_end_time,
            topics,
            distro,
        )
    counts: Counter[str] = Counter()
    channels: dict[str, TopicInfo] = {}
    start, end = None, None
    with open(path, "rb") as stream:
        for schema, channel, message in _iter_records(stream):
            counts[channel.topic] += 1
            channels.setdefault(
                channel.topic,
                TopicInfo(
                    channel.topic,
                    schema.name if schema else "",
                    0,
                    channel.message_encoding,
                    channel.metadata.get("offered_qos_profiles", ""),
                ),
            )
            start = message.log_time if start is None else min(start, message.log_time)
            end = message.log_time if end is None else max(end, message.log_time)
    topics = tuple(
        replace(channels[t], message_count=counts[t]) for t in sorted(channels, key=natural_key)
    )
    return BagInfo(path, False, size, sum(counts.values()), start or 0, end or 0, topics)


SERVICE_EVENT_SUFFIX = "/_service_event"


def _size_text(size_bytes: int) -> str:
    """Bytes as `ros2 bag info` prints them (B, KiB, MiB, GiB)."""
    value, unit = float(size_bytes), "B"
    for unit in ("B", "KiB", "MiB", "GiB", "TiB"):
        if value < 1024 or unit == "TiB":
            break
        value /= 1024
    return f"{size_bytes} B" if unit == "B" else f"{value:.1f} {unit}"


def _time_text(stamp_ns: int) -> str:
    """'Dec 15 2026 01:23:45.123456789 (1765761825.123456789)', local time, like `ros2 bag info`."""
    seconds, nanoseconds = divmod(stamp_ns, 1_000_000_000)
    local = datetime.datetime.fromtimestamp(seconds).strftime("%b %d %Y %H:%M:%S")
    return f"{local}.{nanoseconds:09d} ({seconds}.{nanoseconds:09d})"


def _qos_text(profile: dict) -> str:
    return ", ".join(
        f"{key} {profile[key]}"
        for key in ("reliability", "durability", "history", "depth")
        if key in profile
    )


def _entry_lines(
    heading: str, entries: Sequence[TopicInfo], service: bool, verbose: bool
) -> list[str]:
    """One `ros2 bag info` block: the heading, then one line per topic (or service)."""
    indent = f"{heading} " if len(heading) >= 19 else f"{heading:<19}"
    lines = [] if entries else [heading]
    for index, topic in enumerate(entries):
        lead = indent if index == 0 else " " * len(indent)
        if service:
            lines.append(
                f"{lead}Service: {topic.topic.removesuffix(SERVICE_EVENT_SUFFIX)} | "
                f"Type: {topic.type_name.removesuffix('_Event')} | Event Count: {topic.message_count} | "
                f"Serialization Format: {topic.serialization_format}"
            )
        else:
            lines.append(
                f"{lead}Topic: {topic.topic} | Type: {topic.type_name} | Count: {topic.message_count} | "
                f"Serialization Format: {topic.serialization_format}"
            )
        if verbose:
            lines += [
                f"{' ' * len(indent)}    Offered QoS: {_qos_text(p)}"
                for p in topic.offered_qos_profiles
            ]
    return lines


def format_bag_info(info: BagInfo, verbose: bool = False) -> str:
    """`ccav bag info`: the fields of `ros2 bag info`; `verbose` adds each topic's offered QoS."""
    label = "{:<19}".format
    lines = [
        label("Files:") + info.path.name,
        label("Bag size:") + _size_text(info.size_bytes),
        label("Storage id:") + "mcap",
    ]
    if info.ros_distro:
        lines.append(label("ROS Distro:") + info.ros_distro)
    if not info.complete:
        lines.append(
            label("State:")
            + f"INCOMPLETE: no summary or footer (recorder killed?); what follows is "
            f"what a scan could read; `ccav bag recover {info.path}` rewrites it into a complete file"
        )
    lines.append(label("Duration:") + f"{info.duration_s:.9f}s")
    if info.message_count:
        lines += [
            label("Start:") + _time_text(info.start_ns),
            label("End:") + _time_text(info.end_ns),
        ]
    lines.append(label("Messages:") + str(info.message_count))
    services = [t for t in info.topics if t.topic.endswith(SERVICE_EVENT_SUFFIX)]
    lines += _entry_lines(
        "Topic information:", [t for t in info.topics if t not in services], False, verbose
    )
    lines.append(label("Service:") + str(len(services)))
    lines += _entry_lines("Service information:", services, True, verbose)
    return "\n".join(lines)


def bag_info_document(info: BagInfo) -> dict:
    """`ccav bag info --json`: the same facts as JSON-ready values."""
    return {
        "files": [str(info.path)],
        "bag_size_bytes": info.size_bytes,
        "storage_id": "mcap",
        "ros_distro": info.ros_distro or None,
        "complete": info.complete,
        "duration_s": info.duration_s,
        "start_ns": info.start_ns if info.message_count else None,
        "end_ns": info.end_ns if info.message_count else None,
        "message_count": info.message_count,
        "topics": [
            {
                "topic": t.topic,
                "type": t.type_name,
                "count": t.message_count,
                "serialization_format": t.serialization_format,
                "offered_qos_profiles": t.offered_qos_profiles,
            }
            for t in info.topics
        ],
    }


def recover(source: pathlib.Path | str, target: pathlib.Path | str) -> int:
    """Copy every readable message of a (possibly torn) bag into a complete one; return count."""
    check_mcap_magic(source)
    writer = BagWriter(pathlib.Path(target))
    with open(source, "rb") as stream:
        try:
            for schema, channel, message in _iter_records(stream):
                writer.add_topic(
                    channel.topic,
                    schema.name,
                    channel.metadata.get("offered_qos_profiles", ""),
                    channel.metadata.get("topic_type_hash", ""),
                    definition=schema.data.decode(),
                )
                writer.write(channel.topic, message.data, message.log_time, message.publish_time)
        finally:
            writer.close()
    return writer.message_count
