"""Ordered status codes shared by every service (mirrors the constants in grasp_msgs).

The numeric values are part of the interface: they must equal the constants declared in
msg_defs/srv/*.srv (a test checks this).
"""
from __future__ import annotations

import enum


class Status(enum.IntEnum):
    SUCCESS = 0
    INVALID_REQUEST = 1
    NO_DATA = 2
    UNKNOWN_OBJECT = 3
    AMBIGUOUS = 4
    NO_PART = 5
    NO_GRASP = 6
    NO_IK = 7
    TIMEOUT = 8
    UNAVAILABLE = 9
    INTERNAL = 10


class GraspNodesError(Exception):
    """A domain error that maps onto a status code (never escapes a service callback)."""

    def __init__(self, status: Status, message: str):
        super().__init__(message)
        self.status = Status(status)
        self.message = message
