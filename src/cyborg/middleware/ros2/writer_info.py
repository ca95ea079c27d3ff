"""Which writer sent a message, on a ROS 2 whose rclpy does not say (Jazzy).

The gatekeepers judge a message by the node that sent it. On ROS 2 that node is found from
the writer's gid in the message's info (`topics.SenderNames`). rclpy gives the gid from
Kilted on (`MessageInfo.publisher_gid`); Jazzy's rclpy (7.1) takes it from rmw but leaves
it out of the info it hands to the callback, so every sender would be unknown and every
gated message refused.

`executor_class()` is then an executor that takes the messages of subscriptions marked with
`want_writer()` itself, through rcl's `rcl_take_serialized_message` (ctypes, on the same
librcl the process already loaded), which fills rmw's whole `rmw_message_info_t`, and
deserializes them with rclpy. The info it passes on has the shape Kilted's rclpy gives, so
the rest of the adapter does not know the difference. Unmarked subscriptions (and every
subscription on Kilted and later) are taken by rclpy as before.

`rmw_message_info_t` and `rcutils_uint8_array_t` are mirrored below as rmw 7.3 (Jazzy) and
7.8 (Kilted) define them (the same layout in both; the gid holds 16 bytes).
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os
from typing import Any

_WANTS_WRITER = "_cyborg_wants_writer"
_TAKE_FAILED = 401
"""RCL_RET_SUBSCRIPTION_TAKE_FAILED: nothing to take (another take got it first)."""
_GID_SIZE = 16


class _Gid(ctypes.Structure):
    _fields_ = [
        ("implementation_identifier", ctypes.c_char_p),
        ("data", ctypes.c_uint8 * _GID_SIZE),
    ]


class _RmwMessageInfo(ctypes.Structure):
    _fields_ = [
        ("source_timestamp", ctypes.c_int64),
        ("received_timestamp", ctypes.c_int64),
        ("publication_sequence_number", ctypes.c_uint64),
        ("reception_sequence_number", ctypes.c_uint64),
        ("publisher_gid", _Gid),
        ("from_intra_process", ctypes.c_bool),
    ]


class _Allocator(ctypes.Structure):
    _fields_ = [
        ("allocate", ctypes.c_void_p),
        ("deallocate", ctypes.c_void_p),
        ("reallocate", ctypes.c_void_p),
        ("zero_allocate", ctypes.c_void_p),
        ("state", ctypes.c_void_p),
    ]


class _Uint8Array(ctypes.Structure):
    _fields_ = [
        ("buffer", ctypes.POINTER(ctypes.c_uint8)),
        ("buffer_length", ctypes.c_size_t),
        ("buffer_capacity", ctypes.c_size_t),
        ("allocator", _Allocator),
    ]


def rclpy_names_writers() -> bool:
    """Whether this rclpy puts the writer's gid in a message's info (Kilted and later)."""
    from rclpy import subscription

    info = getattr(subscription, "MessageInfo", None)
    return "publisher_gid" in getattr(info, "__annotations__", {})


def want_writer(subscription: Any) -> None:
    """Mark an rclpy subscription whose callback needs the writer in its info."""
    setattr(subscription, _WANTS_WRITER, True)


def _loaded_library(prefix: str) -> str:
    """The path of the shared library `prefix*` this process loaded (rclpy's own copy: a
    second copy of librcl would not know rclpy's rmw), else what the linker finds."""
    try:
        with open("/proc/self/maps") as maps:
            for line in maps:
                path = line.rsplit(None, 1)[-1]
                if os.path.basename(path).startswith(prefix):
                    return path
    except OSError:
        pass
    found = ctypes.util.find_library(prefix.removeprefix("lib").split(".")[0])
    if found is None:
        raise OSError(f"{prefix} is not loaded and not found")
    return found


class _Taker:
    """rcl's serialized take with the whole message info, through ctypes."""

    def __init__(self) -> None:
        import rclpy._rclpy_pybind11  # noqa: F401  (loads librcl and librcutils)

        rcl = ctypes.CDLL(_loaded_library("librcl.so"))
        rcutils = ctypes.CDLL(_loaded_library("librcutils"))
        self._default_allocator = rcutils.rcutils_get_default_allocator
        self._default_allocator.restype = _Allocator
        self._init = rcutils.rcutils_uint8_array_init
        self._init.argtypes = [
            ctypes.POINTER(_Uint8Array),
            ctypes.c_size_t,
            ctypes.POINTER(_Allocator),
        ]
        self._fini = rcutils.rcutils_uint8_array_fini
        self._fini.argtypes = [ctypes.POINTER(_Uint8Array)]
        self._take = rcl.rcl_take_serialized_message
        self._take.argtypes = [
            ctypes.c_void_p,
            ctypes.POINTER(_Uint8Array),
            ctypes.POINTER(_RmwMessageInfo),
            ctypes.c_void_p,
        ]
        self._take.restype = ctypes.c_int

    def take(self, subscription_pointer: int) -> tuple[bytes, dict[str, Any]] | None:
        """(the serialized message, its info as Kilted's rclpy gives it), or None."""
        buffer = _Uint8Array()
        allocator = self._default_allocator()
        if self._init(ctypes.byref(buffer), 0, ctypes.byref(allocator)) != 0:
            raise MemoryError("rcutils could not make a message buffer")
        try:
            info = _RmwMessageInfo()
            ret = self._take(subscription_pointer, ctypes.byref(buffer), ctypes.byref(info), None)
            if ret == _TAKE_FAILED:
                return None
            if ret != 0:
                raise RuntimeError(f"rcl_take_serialized_message failed (rcl_ret_t {ret})")
            data = ctypes.string_at(buffer.buffer, buffer.buffer_length)
        finally:
            self._fini(ctypes.byref(buffer))
        gid = info.publisher_gid
        identifier = gid.implementation_identifier
        return data, {
            "source_timestamp": info.source_timestamp,
            "received_timestamp": info.received_timestamp,
            "publication_sequence_number": info.publication_sequence_number,
            "reception_sequence_number": info.reception_sequence_number,
            "publisher_gid": {
                "data": bytes(gid.data),
                "implementation_identifier": identifier.decode() if identifier else "",
            },
        }


def executor_class() -> type:
    """rclpy's SingleThreadedExecutor where rclpy names writers, else one that takes the
    marked subscriptions' messages with their writer (see the module's docstring)."""
    from rclpy.executors import SingleThreadedExecutor

    if rclpy_names_writers():
        return SingleThreadedExecutor
    from rclpy.executors import InvalidHandle, await_or_execute
    from rclpy.serialization import deserialize_message

    taker = _Taker()

    class WriterInfoExecutor(SingleThreadedExecutor):
        """Takes a marked subscription's message with the writer's gid in its info."""

        def _take_subscription(self, sub: Any) -> Any:
            if not getattr(sub, _WANTS_WRITER, False):
                return super()._take_subscription(sub)
            try:
                with sub.handle:
                    taken = taker.take(sub.handle.pointer)
            except InvalidHandle:
                return None  # destroyed meanwhile: nothing to do, as rclpy's own take
            if taken is None:
                return None
            data, info = taken
            msg = deserialize_message(data, sub.msg_type)

            async def _execute() -> None:
                await await_or_execute(sub.callback, msg, info)

            return _execute

    return WriterInfoExecutor
