"""A rogue participant's service requests: raw bytes written on a service's DDS request topic.

A client built from ccav_msgs cannot send a request above its type's bounds (rclpy and the type
support refuse it); a rogue participant writes whatever bytes it likes. `RawRequestWriter` does
so from an rclpy node through rmw's C API (ctypes): a publisher of the request type on the DDS
topic `rq<service>Request` (ROS's topic-name conventions set aside, so the name is the service's
request topic itself) that publishes serialized bytes, which the service's request reader takes
as a request. `route_batch_cdr` makes such bytes: a GetRoutes request whose first column holds
as many entries as fit the size asked for (for tests/test_bounded_services.py and
scripts/bench_oversized_request.py). The rmw structure layouts are Jazzy's.

``rclpy_implementation`` is imported for its side effect: rclpy's extension loads rcl and
rmw_fastrtps, whose symbols ctypes then finds by library name.
"""

from __future__ import annotations

import ctypes
import struct

from rclpy.impl.implementation_singleton import rclpy_implementation  # noqa: F401 (loads rmw)

RMW_RET_OK = 0
KEEP_LAST, RELIABLE, VOLATILE, AUTOMATIC = 1, 1, 2, 1  # rmw_qos_*_policy_t values
CDR_LITTLE_ENDIAN = b"\x00\x01\x00\x00"  # encapsulation header
ROUTE_REQUEST_COLUMNS = 14  # RouteRequests' sequences (the first holds the entries)


class _Time(ctypes.Structure):  # rmw_time_t
    _fields_ = [("sec", ctypes.c_uint64), ("nsec", ctypes.c_uint64)]


class _Qos(ctypes.Structure):  # rmw_qos_profile_t
    _fields_ = [
        ("history", ctypes.c_int),
        ("depth", ctypes.c_size_t),
        ("reliability", ctypes.c_int),
        ("durability", ctypes.c_int),
        ("deadline", _Time),
        ("lifespan", _Time),
        ("liveliness", ctypes.c_int),
        ("liveliness_lease_duration", _Time),
        ("avoid_ros_namespace_conventions", ctypes.c_bool),
    ]


class _PublisherOptions(ctypes.Structure):  # rmw_publisher_options_t
    _fields_ = [
        ("rmw_specific_publisher_payload", ctypes.c_void_p),
        ("require_unique", ctypes.c_int),
    ]


class _Bytes(ctypes.Structure):  # rmw_serialized_message_t, its allocator unused by a publish
    _fields_ = [
        ("buffer", ctypes.c_void_p),
        ("buffer_length", ctypes.c_size_t),
        ("buffer_capacity", ctypes.c_size_t),
        ("allocator", ctypes.c_void_p * 5),
    ]


_rcl = ctypes.CDLL("librcl.so")
_rmw = ctypes.CDLL("librmw_fastrtps_cpp.so")  # the one rmw of these wheels, which rcl links
_rcl.rcl_node_get_rmw_handle.restype = ctypes.c_void_p
_rcl.rcl_node_get_rmw_handle.argtypes = [ctypes.c_void_p]
_rmw.rmw_create_publisher.restype = ctypes.c_void_p
_rmw.rmw_create_publisher.argtypes = [ctypes.c_void_p] * 5
_rmw.rmw_publish_serialized_message.argtypes = [ctypes.c_void_p] * 3
_rmw.rmw_destroy_publisher.argtypes = [ctypes.c_void_p] * 2
_rmw.rmw_publisher_count_matched_subscriptions.argtypes = [ctypes.c_void_p] * 2
_capsule_name = ctypes.pythonapi.PyCapsule_GetName
_capsule_name.restype, _capsule_name.argtypes = ctypes.c_char_p, [ctypes.py_object]
_capsule_pointer = ctypes.pythonapi.PyCapsule_GetPointer
_capsule_pointer.restype = ctypes.c_void_p
_capsule_pointer.argtypes = [ctypes.py_object, ctypes.c_char_p]


class RawRequestWriter:
    """Writes raw bytes as requests of ``srv_type`` on the request topic of ``service`` (its
    full name, e.g. /ccav/get_routes), from ``node``'s participant (reliable, volatile)."""

    def __init__(self, node, srv_type, service: str) -> None:
        capsule = srv_type.Request._TYPE_SUPPORT
        type_support = _capsule_pointer(capsule, _capsule_name(capsule))
        with node.handle:
            self._rmw_node = _rcl.rcl_node_get_rmw_handle(node.handle.pointer)
        qos = _Qos(
            history=KEEP_LAST,
            depth=10,
            reliability=RELIABLE,
            durability=VOLATILE,
            liveliness=AUTOMATIC,
            avoid_ros_namespace_conventions=True,
        )
        topic = f"rq{service}Request".encode()
        self._publisher = _rmw.rmw_create_publisher(
            self._rmw_node,
            type_support,
            topic,
            ctypes.byref(qos),
            ctypes.byref(_PublisherOptions()),
        )
        if not self._publisher:
            raise RuntimeError(f"rmw_create_publisher failed on {topic.decode()}")

    def write(self, data: bytes) -> None:
        buffer = ctypes.create_string_buffer(data, len(data))
        message = _Bytes(ctypes.addressof(buffer), len(data), len(data))
        code = _rmw.rmw_publish_serialized_message(self._publisher, ctypes.byref(message), None)
        if code != RMW_RET_OK:
            raise RuntimeError(f"rmw_publish_serialized_message failed ({code})")

    def matched(self) -> int:
        """How many request readers this writer has matched."""
        count = ctypes.c_size_t()
        _rmw.rmw_publisher_count_matched_subscriptions(self._publisher, ctypes.byref(count))
        return count.value

    def close(self) -> None:
        if self._publisher:
            _rmw.rmw_destroy_publisher(self._rmw_node, self._publisher)
            self._publisher = None


def route_batch_cdr(size_bytes: int) -> bytes:
    """A well-formed little-endian CDR GetRoutes request of about ``size_bytes``: its
    start_intersection column holds (size_bytes - 64) / 8 entries, every other column none,
    anonymous and unsigned."""
    entries = max(0, (size_bytes - 64) // 8)
    body = struct.pack("<I4x", entries) + bytes(8 * entries)  # the int64 column, 8-aligned
    body += struct.pack("<I", 0) * (ROUTE_REQUEST_COLUMNS - 1)  # every other column empty
    body += b"\x00\x00\x00\x00" + struct.pack("<I", 1) + b"\x00"  # omit_paths; key_id ""
    body += bytes(-(len(body)) % 8) + struct.pack("<Q", 0)  # sequence
    body += struct.pack("<I", 0)  # signature
    return CDR_LITTLE_ENDIAN + body
