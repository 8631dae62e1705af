"""Shared plumbing for the thin node adapters: parameter declaration, QoS, main()."""
from __future__ import annotations

import sys
import traceback
from typing import Any, Callable

import rclpy
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.executors import ExternalShutdownException, MultiThreadedExecutor, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data

from ..status import GraspNodesError, Status

ARM_NAMES = {0: "left", 1: "right"}   # grasp_msgs/Grasp.LEFT, Grasp.RIGHT -> arm name

SENSOR_QOS = qos_profile_sensor_data
LATCHED_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL, history=HistoryPolicy.KEEP_LAST)
RELIABLE_QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
# Services keep up to 100 queued requests (the rmw default keeps 10: an 11th concurrent client
# of a busy node would lose its request silently).
SERVICE_QOS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.VOLATILE, history=HistoryPolicy.KEEP_LAST)


class ConfigError(ValueError):
    """A node's configuration is invalid: the node logs one line and exits non-zero."""


def declare(node: Node, name: str, default: Any, description: str, *, read_only: bool = False,
            float_range: tuple[float, float] | None = None, int_range: tuple[int, int] | None = None):
    """Declare a parameter with a descriptor and return its value."""
    desc = ParameterDescriptor(description=description, read_only=read_only)
    if float_range is not None:
        desc.floating_point_range = [FloatingPointRange(from_value=float(float_range[0]),
                                                        to_value=float(float_range[1]))]
    if int_range is not None:
        desc.integer_range = [IntegerRange(from_value=int(int_range[0]), to_value=int(int_range[1]), step=1)]
    return node.declare_parameter(name, default, desc).value


def guarded(node: Node, response_cls, fill: Callable[[Any, Any], None]):
    """Wrap a service body so that it never raises: domain errors become status codes.

    ``fill(request, response)`` does the work; a GraspNodesError sets its status, any other
    exception sets INTERNAL (and is logged with its traceback).
    """
    def callback(request, response):
        try:
            fill(request, response)
        except GraspNodesError as e:
            response.status = int(e.status)
            response.message = e.message
        except ValueError as e:  # ConversionError and validation errors from the core
            response.status = int(Status.INVALID_REQUEST)
            response.message = str(e)
        except Exception as e:  # noqa: BLE001 - the callback boundary must answer
            node.get_logger().error(f"internal error: {e}\n{traceback.format_exc()}")
            response.status = int(Status.INTERNAL)
            response.message = f"internal error: {type(e).__name__}: {e}"
        return response
    return callback


def run(node_factory: Callable[[], Node], multithreaded: bool = False, after_spin: Callable[[Node], int] | None = None,
        args=None) -> int:
    """Standard main(): init, build (ConfigError -> exit 2), spin until shutdown, clean up."""
    rclpy.init(args=args)
    node = None
    code = 0
    try:
        try:
            node = node_factory()
        except ConfigError as e:
            rclpy.logging.get_logger("grasp_nodes").error(f"invalid configuration: {e}")
            return 2
        executor = MultiThreadedExecutor(num_threads=4) if multithreaded else SingleThreadedExecutor()
        executor.add_node(node)
        try:
            executor.spin()
        except (KeyboardInterrupt, ExternalShutdownException):
            pass
        except Exception:  # noqa: BLE001
            # SIGINT shuts the context down while a multithreaded executor builds its wait
            # set: rclpy raises RCLError ("the given context is not valid") instead of
            # ExternalShutdownException. That is a clean shutdown; anything else is not.
            if node.context.ok():
                raise
        if after_spin is not None:
            code = after_spin(node)
        else:
            code = getattr(node, "exit_code", 0)
    finally:
        if node is not None:
            close = getattr(node, "close", None)
            if close is not None:
                close()
            node.destroy_node()
        rclpy.try_shutdown()
    return code


def exit_with(code: int) -> None:
    sys.exit(code)
