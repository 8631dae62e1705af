"""Status codes and the arm encoding shared by every interface (mirrors grasp_msgs/Status and
grasp_msgs/Arm, where each code's meaning is documented once).

The numeric values and the retry advice are part of the interface: they must equal the
constants and the "retry: yes|no" notes of msg_defs/msg/Status.msg and msg/Arm.msg (a test
checks this).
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
    CANCELED = 11
    BUSY = 12

    @property
    def retryable(self) -> bool:
        """Whether sending the same request again can help (a transient condition)."""
        return self in _RETRYABLE


_RETRYABLE = frozenset({Status.NO_DATA, Status.NO_GRASP, Status.TIMEOUT, Status.UNAVAILABLE, Status.CANCELED,
                        Status.BUSY})


class Arm(enum.IntEnum):
    """grasp_msgs/Arm: Grasp.arm, GenerateGrasps.arm, SolveIK.arms, ParsedInstruction.arm."""
    LEFT = 0
    RIGHT = 1
    ANY = 2


ARM_NAME = {Arm.LEFT: "left", Arm.RIGHT: "right"}      # wire value -> the core's arm name
ARM_ID = {name: arm for arm, name in ARM_NAME.items()}  # the core's arm name -> wire value


class GraspNodesError(Exception):
    """A domain error that maps onto a status code (never escapes a service callback)."""

    def __init__(self, status: Status, message: str):
        super().__init__(message)
        self.status = Status(status)
        self.message = message
