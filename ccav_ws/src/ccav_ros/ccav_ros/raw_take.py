"""Raw CDR taken from an rclpy subscription with the writer's identity, through rcl's C API.

rclpy's `take_message(..., raw=True)` returns the message info without the publisher's GID, so
the per-writer `publication_sequence_number` cannot be told apart when a topic has several
publishers. `RawTaker` calls `rcl_take_serialized_message` (ctypes, on the rcl library rclpy
itself loaded) into one reused buffer and returns the whole `rmw_message_info_t`: source and
receive time, the writer's sequence number and its GID (the `endpoint_gid` that
`get_publishers_info_by_topic` reports). The structure layouts are those of the installed rmw
(Jazzy); ROS 2 keeps the ABI of its core packages stable within a distribution.

With ``max_bytes``, the buffer's allocator refuses to grow it beyond that bound: a larger message
is then taken out of the DDS reader and dropped by rmw without being copied into the buffer or
into Python (``take_bounded`` reports its size). Fast DDS has reassembled it by then (a reader
of an unbounded type cannot refuse a sample by its size), and rmw has copied it once into its
own take buffer; the two copies of rmw's and rclpy's take are saved
(scripts/bench_forged_map.py).
"""

from __future__ import annotations

import ctypes
import struct
import weakref
from collections.abc import Callable, Iterator

from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.service import Service
from rclpy.subscription import Subscription
from rclpy.waitable import NumberOfEntities, Waitable

RCL_RET_OK = 0
RCL_RET_SUBSCRIPTION_TAKE_FAILED = 401  # nothing to take
RMW_GID_STORAGE_SIZE = 16
INITIAL_BUFFER_BYTES = 4096
KEPT_BUFFER_BYTES = 1 << 20  # a larger message's buffer is shrunk back after it is taken


class TakenGroup(ReentrantCallbackGroup):
    """Its subscriptions and services stay out of the executor's wait set (their messages are
    taken by whoever drains them: a RawTaker in the recorder's waitable or the view's timer,
    ccav_ros.fair_service's waitable); their event handlers run as usual."""

    def can_execute(self, entity) -> bool:
        return not isinstance(entity, Subscription | Service) and super().can_execute(entity)


class TakenReady(Waitable):
    """Waits on one subscription or service of a TakenGroup (kept out of the executor's wait
    set) and, when it has data, runs ``take`` (which takes it), in ``group``."""

    def __init__(self, entity: Subscription | Service, take: Callable[[], None], group) -> None:
        super().__init__(group)
        self._handle = entity.handle
        self._kind = "service" if isinstance(entity, Service) else "subscription"
        self._take = take
        self._entered = False  # a destroyed entity can neither be entered nor waited on
        self._index = -1
        self._ready = False

    def __enter__(self) -> None:
        self._handle.__enter__()
        self._entered = True

    def __exit__(self, *exception) -> None:
        self._entered = False
        self._handle.__exit__(*exception)

    def add_to_wait_set(self, wait_set) -> None:
        if not self._entered:
            self._index = -1
        elif self._kind == "service":
            self._index = wait_set.add_service(self._handle)
        else:
            self._index = wait_set.add_subscription(self._handle)

    def is_ready(self, wait_set) -> bool:
        self._ready = self._index >= 0 and wait_set.is_ready(self._kind, self._index)
        return self._ready

    def take_data(self) -> bool:
        ready, self._ready = self._ready, False
        return ready

    async def execute(self, taken_data: bool) -> None:
        if taken_data:
            self._take()

    def get_num_entities(self) -> NumberOfEntities:
        if self._kind == "service":
            return NumberOfEntities(num_services=1)
        return NumberOfEntities(num_subs=1)


class _Allocator(ctypes.Structure):  # rcutils_allocator_t
    _fields_ = [
        ("allocate", ctypes.c_void_p),
        ("deallocate", ctypes.c_void_p),
        ("reallocate", ctypes.c_void_p),
        ("zero_allocate", ctypes.c_void_p),
        ("state", ctypes.c_void_p),
    ]


class _SerializedMessage(ctypes.Structure):  # rcl_serialized_message_t (rcutils_uint8_array_t)
    _fields_ = [
        ("buffer", ctypes.c_void_p),
        ("buffer_length", ctypes.c_size_t),
        ("buffer_capacity", ctypes.c_size_t),
        ("allocator", _Allocator),
    ]


class _Gid(ctypes.Structure):  # rmw_gid_t
    _fields_ = [
        ("implementation_identifier", ctypes.c_char_p),
        ("data", ctypes.c_uint8 * RMW_GID_STORAGE_SIZE),
    ]


class _MessageInfo(ctypes.Structure):  # rmw_message_info_t
    _fields_ = [
        ("source_timestamp", ctypes.c_int64),
        ("received_timestamp", ctypes.c_int64),
        ("publication_sequence_number", ctypes.c_uint64),
        ("reception_sequence_number", ctypes.c_uint64),
        ("publisher_gid", _Gid),
        ("from_intra_process", ctypes.c_bool),
    ]


# source ns, received ns, publication sequence number, writer GID (one unpack per message)
_INFO = struct.Struct(f"=qqQ{_Gid.data.offset + _MessageInfo.publisher_gid.offset - 24}x16s")
_rcl = ctypes.CDLL("librcl.so")
_rcutils = ctypes.CDLL("librcutils.so")
# subscription, serialized message, message info, allocation: addresses (plain ints convert
# fastest; a take through ctypes then costs what rclpy's own take does, about 3.5 us)
_rcl.rcl_take_serialized_message.argtypes = [ctypes.c_void_p] * 4
_rcutils.rcutils_get_default_allocator.restype = _Allocator
_rcutils.rcutils_uint8_array_init.argtypes = [
    ctypes.POINTER(_SerializedMessage),
    ctypes.c_size_t,
    ctypes.POINTER(_Allocator),
]
_rcutils.rcutils_uint8_array_resize.argtypes = [ctypes.POINTER(_SerializedMessage), ctypes.c_size_t]
_rcutils.rcutils_uint8_array_fini.argtypes = [ctypes.POINTER(_SerializedMessage)]
_rcutils.rcutils_get_error_string.restype = ctypes.c_char * 1024  # rcutils_error_string_t
# rcutils_allocator_t.reallocate
_Reallocate = ctypes.CFUNCTYPE(ctypes.c_void_p, ctypes.c_void_p, ctypes.c_size_t, ctypes.c_void_p)


class RclTakeError(RuntimeError):
    """rcl_take_serialized_message failed (other than "nothing to take")."""


def _rcl_error(what: str, code: int) -> RclTakeError:
    message = _rcutils.rcutils_get_error_string().value.decode(errors="replace")
    _rcutils.rcutils_reset_error()
    return RclTakeError(f"{what} failed ({code}): {message}")


def _free(message: _SerializedMessage) -> None:
    _rcutils.rcutils_uint8_array_fini(ctypes.byref(message))


class RawTaker:
    """Takes the serialized messages ready on one rclpy subscription, with their writer; with
    ``max_bytes`` (bytes, or a function giving them at each take), drops larger ones uncopied."""

    def __init__(
        self, subscription: Subscription, max_bytes: int | Callable[[], int] | None = None
    ) -> None:
        self._subscription = subscription
        self._message = _SerializedMessage()
        self._allocator = _rcutils.rcutils_get_default_allocator()
        self._bound = (lambda: max_bytes) if isinstance(max_bytes, int) else max_bytes
        self._limit = 0  # the bound of the take under way
        self._refused = 0  # the size rmw asked the buffer to grow to, above the bound
        if self._bound is not None:
            grow = _Reallocate(self._allocator.reallocate)

            def reallocate(pointer: int | None, size: int, state: int | None) -> int | None:
                if size > self._limit:
                    self._refused = size
                    return None  # rcutils_uint8_array_resize fails: rmw drops the message
                return grow(pointer, size, state)

            self._reallocate = _Reallocate(reallocate)  # kept alive with the buffer
            self._allocator.reallocate = ctypes.cast(self._reallocate, ctypes.c_void_p)
        code = _rcutils.rcutils_uint8_array_init(
            ctypes.byref(self._message), INITIAL_BUFFER_BYTES, ctypes.byref(self._allocator)
        )
        if code != RCL_RET_OK:
            raise _rcl_error("rcutils_uint8_array_init", code)
        self._info = _MessageInfo()
        self._free = weakref.finalize(self, _free, self._message)

    @property
    def subscription(self) -> Subscription:
        return self._subscription

    def take(self, limit: int) -> Iterator[tuple[bytes, int, int, int, bytes]]:
        """Up to `limit` ready messages as (cdr, source_ns, received_ns, sequence, writer_gid);
        none once closed. For a taker without ``max_bytes``."""
        if not self._free.alive:
            return
        take = _rcl.rcl_take_serialized_message
        message = self._message
        message_address, info_address = ctypes.addressof(message), ctypes.addressof(self._info)
        info_view = memoryview(self._info).cast("B")
        unpack, string_at = _INFO.unpack_from, ctypes._string_at  # string_at without its wrapper
        handle = self._subscription.handle
        with handle:
            pointer = handle.pointer
            for _ in range(limit):
                code = take(pointer, message_address, info_address, None)
                if code != RCL_RET_OK:
                    if code == RCL_RET_SUBSCRIPTION_TAKE_FAILED:
                        return
                    raise _rcl_error("rcl_take_serialized_message", code)
                length = message.buffer_length
                yield (string_at(message.buffer, length), *unpack(info_view))
                if length > KEPT_BUFFER_BYTES:  # do not keep a huge message's buffer
                    _rcutils.rcutils_uint8_array_resize(ctypes.byref(message), INITIAL_BUFFER_BYTES)

    def take_bounded(self, limit: int) -> Iterator[tuple[bytes | None, int]]:
        """Up to `limit` ready messages as (cdr, size), cdr None for one above ``max_bytes``
        (taken out of the reader and dropped uncopied); none once closed."""
        if not self._free.alive:
            return
        take = _rcl.rcl_take_serialized_message
        message = self._message
        message_address, info_address = ctypes.addressof(message), ctypes.addressof(self._info)
        handle = self._subscription.handle
        with handle:
            pointer = handle.pointer
            for _ in range(limit):
                self._limit, self._refused = self._bound(), 0
                code = take(pointer, message_address, info_address, None)
                if code == RCL_RET_SUBSCRIPTION_TAKE_FAILED:
                    return
                if code != RCL_RET_OK:
                    if not self._refused:
                        raise _rcl_error("rcl_take_serialized_message", code)
                    _rcutils.rcutils_reset_error()  # rmw's "failed to allocate"
                    yield None, self._refused
                    continue
                length = message.buffer_length
                yield ctypes._string_at(message.buffer, length), length
                if length > KEPT_BUFFER_BYTES:  # do not keep a huge message's buffer
                    _rcutils.rcutils_uint8_array_resize(ctypes.byref(message), INITIAL_BUFFER_BYTES)

    def close(self) -> None:
        """Free the take buffer (once; else when the taker is collected)."""
        self._free()
