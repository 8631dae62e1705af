"""Shared plumbing for the thin node adapters: parameter declaration, QoS, main()."""
from __future__ import annotations

import faulthandler
import os
import signal
import sys
import threading
import traceback
from dataclasses import replace
from typing import Any, Callable

import rclpy
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, SetParametersResult
from rclpy.executors import ExternalShutdownException, MultiThreadedExecutor, SingleThreadedExecutor
from rclpy import signals
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data

from ..checkpoints import enforce_weights_only
from ..cellconfig import CameraMount, TableConfig, cell_parameters, table_from_params
from ..conversions import ConversionError
from ..status import GraspNodesError, Status

SENSOR_QOS = qos_profile_sensor_data
LATCHED_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL, history=HistoryPolicy.KEEP_LAST)
RELIABLE_QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
# Services keep up to 100 queued requests (the rmw default keeps 10: an 11th concurrent client
# of a busy node would lose its request silently).
SERVICE_QOS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.VOLATILE, history=HistoryPolicy.KEEP_LAST)
# A service that takes every request at once and answers what it cannot queue with BUSY
# (plan_grasp): the DDS queues on both sides only hold a burst between two takes, and the
# responses of that burst, so make them deep enough that DDS never drops one of a burst.
ADMISSION_QOS = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE,
                           durability=DurabilityPolicy.VOLATILE, history=HistoryPolicy.KEEP_LAST)


class ConfigError(ValueError):
    """A node's configuration is invalid: the node logs one line and exits non-zero."""


class RequestError(GraspNodesError):
    """The request itself is invalid (a field out of range, inconsistent lengths): INVALID_REQUEST.

    Raise this (or GraspNodesError(INVALID_REQUEST, ...)) for what the client got wrong; a bare
    ValueError from the core is a bug of ours and answers INTERNAL."""

    def __init__(self, message: str):
        super().__init__(Status.INVALID_REQUEST, message)


FROM_CELL = object()   # default sentinel: the value of this key in config/cell.yaml


def _descriptor(description: str, read_only: bool, float_range, int_range) -> ParameterDescriptor:
    desc = ParameterDescriptor(description=description, read_only=read_only)
    if float_range is not None:
        desc.floating_point_range = [FloatingPointRange(from_value=float(float_range[0]),
                                                        to_value=float(float_range[1]))]
    if int_range is not None:
        desc.integer_range = [IntegerRange(from_value=int(int_range[0]), to_value=int(int_range[1]), step=1)]
    return desc


def _replace_path(cfg, path: str, value):
    """A copy of the frozen dataclass ``cfg`` with the (dotted) field ``path`` set to ``value``."""
    head, _, rest = path.partition(".")
    return replace(cfg, **{head: _replace_path(getattr(cfg, head), rest, value) if rest else value})


class NodeParameters:
    """Every parameter of a node is declared here, as one of two kinds:

    * ``read_only``: read once at start; ``ros2 param set`` is refused by rclpy.
    * ``dynamic``: a ``validate(value)`` (raise ValueError to reject) runs in the on-set callback
      and a rejection answers ``SetParametersResult(successful=False, reason=...)``; ``apply(value)``
      runs in the post-set callback, once the new value is stored. ``field='x'`` is the common
      case: the parameter is field ``x`` of the node's frozen config ``node.cfg`` (a dataclass
      with ``validate()``; a dotted ``'ik.damping'`` names a field of a nested frozen config);
      the replaced config must validate and then becomes ``node.cfg`` (and ``apply``, if given
      too, runs after that).

    A parameter's default is its value in config/cell.yaml (the ``/**`` block, then the node's
    own block), so that file is the one place defaults are written down; a params file given at
    launch overrides them as usual. ``default=`` is for a parameter the file does not hold.
    """

    def __init__(self, node: Node, defaults: dict | None = None):
        self._node = node
        self._defaults = cell_parameters(node.get_name()) if defaults is None else defaults
        self._dynamic: dict[str, tuple[Callable[[Any], Any], Callable[[Any], None]]] = {}
        node.add_on_set_parameters_callback(self._on_set)
        node.add_post_set_parameters_callback(self._post_set)

    def _default(self, name: str, default):
        if default is not FROM_CELL:
            return default
        if name not in self._defaults:
            raise ConfigError(f"parameter {name} of {self._node.get_name()} has no default in "
                              f"config/cell.yaml")
        return self._defaults[name]

    def read_only(self, name: str, description: str, default=FROM_CELL, *,
                  float_range: tuple[float, float] | None = None, int_range: tuple[int, int] | None = None):
        """Declare a parameter that cannot change at run time; returns its value."""
        desc = _descriptor(description, True, float_range, int_range)
        return self._node.declare_parameter(name, self._default(name, default), desc).value

    def dynamic(self, name: str, description: str, default=FROM_CELL, *, field: str | None = None,
                apply: Callable[[Any], None] | None = None, validate: Callable[[Any], Any] | None = None,
                float_range: tuple[float, float] | None = None, int_range: tuple[int, int] | None = None):
        """Declare a parameter that takes effect when set at run time; returns its value."""
        if field is None and apply is None:
            raise TypeError(f"parameter {name}: give field=, apply= or both")
        if field is not None:
            node, check, then = self._node, validate, apply

            def validate(value):
                if check is not None:
                    check(value)
                _replace_path(node.cfg, field, value).validate()

            def apply(value):
                node.cfg = _replace_path(node.cfg, field, value)
                if then is not None:
                    then(value)
        desc = _descriptor(description, False, float_range, int_range)
        value = self._node.declare_parameter(name, self._default(name, default), desc).value
        # registered after the declaration: the callbacks run for declarations too
        self._dynamic[name] = (validate or (lambda v: None), apply)
        return value

    def _on_set(self, params) -> SetParametersResult:
        for p in params:
            if p.name not in self._dynamic:
                continue          # read-only ones never get here (rclpy refuses them first)
            try:
                self._dynamic[p.name][0](p.value)
            except ValueError as e:   # ConfigError too
                return SetParametersResult(successful=False, reason=f"{p.name}: {e}")
        return SetParametersResult(successful=True)

    def _post_set(self, params) -> None:
        for p in params:
            if p.name in self._dynamic:
                self._dynamic[p.name][1](p.value)
                self._node.get_logger().info(f"parameter {p.name} set to {p.value!r}")

    # ---- shared cell keys, read-only, as the core's dataclasses
    def table(self) -> TableConfig:
        """table.height_m / x_range_m / y_range_m (read-only) -> TableConfig; ConfigError if bad."""
        t = {k: self.read_only(f"table.{k}", d) for k, d in (
            ("height_m", "table top height in the base frame, m"),
            ("x_range_m", "table extent along base x [low, high], m"),
            ("y_range_m", "table extent along base y [low, high], m"))}
        try:
            return table_from_params(t)
        except ValueError as e:
            raise ConfigError(str(e)) from None

    def camera_mount(self) -> CameraMount:
        """camera_frame and camera.T_base_camera_xyz/_xyzw (read-only) -> CameraMount."""
        try:
            return CameraMount(
                self.read_only("camera_frame", "frame of the colour camera (optical, REP-103)"),
                tuple(self.read_only("camera.T_base_camera_xyz", "camera position in the base frame, m")),
                tuple(self.read_only("camera.T_base_camera_xyzw",
                                     "camera orientation in the base frame, quaternion xyzw"))).validate()
        except ValueError as e:
            raise ConfigError(str(e)) from None


def guarded(node: Node, response_cls, fill: Callable[[Any, Any], None]):
    """Wrap a service body so that it never raises: errors become status codes.

    ``fill(request, response)`` does the work. A GraspNodesError (RequestError included) sets
    its status; a ConversionError (a request message that does not convert) is INVALID_REQUEST;
    anything else, a bare ValueError from the core included, is INTERNAL: our bug, not the
    client's. Invalid requests are logged as warnings, internal errors with their traceback.
    """
    def callback(request, response):
        try:
            fill(request, response)
        except Exception as e:  # noqa: BLE001 - the callback boundary must answer
            answer_error(node, response, e)
        return response
    return callback


def answer_error(node: Node, response, e: Exception) -> None:
    """Set ``response.status``/``message`` for an exception caught at a callback boundary
    (the mapping of :func:`guarded`: domain error -> its status, ConversionError ->
    INVALID_REQUEST, anything else -> INTERNAL with its traceback in the log)."""
    if isinstance(e, GraspNodesError):
        response.status, response.message = int(e.status), e.message
        if e.status == Status.INVALID_REQUEST:
            node.get_logger().warning(f"invalid request: {e.message}")
    elif isinstance(e, ConversionError):
        response.status, response.message = int(Status.INVALID_REQUEST), str(e)
        node.get_logger().warning(f"invalid request: {e}")
    else:
        node.get_logger().error(f"internal error: {e}\n{''.join(traceback.format_exception(e))}")
        response.status = int(Status.INTERNAL)
        response.message = f"internal error: {type(e).__name__}: {e}"


#: Longest a node's executor waits before it checks again whether the context was shut down.
SPIN_PERIOD_S = 0.25


def run(node_factory: Callable[[], Node], multithreaded: bool | int = False, after_spin: Callable[[Node], int] | None = None,
        args=None, skip_destroy: bool = False) -> int:
    """Standard main(): init, build (ConfigError -> exit 2), spin until shutdown, clean up.
    ``multithreaded``: True for a 4-thread executor, an int for that many threads.
    ``skip_destroy``: after the executor's shutdown and the node's ``close()`` the process exits
    with its code at once, without rclpy's destroy_node and context shutdown (its DDS
    participant goes as a killed one does: its peers drop it within the 2 s lease,
    config/dds/fastdds_localhost.xml). For a node with no publisher or state of its own to hand
    over: Fast DDS has hung in destroy_node's destroy_publisher (rosout, parameter events) while
    holding the GIL, so that no Python thread, the teardown watchdog included, could run again
    (grasp_generator SIGKILLed by bringup, fresh-clone CI, sessions 16 and 18; the stacks in
    docs/reliability.md)."""
    # SIGUSR1 dumps every thread's stack to stderr (the node's log): how a node that does not
    # exit at shutdown shows where it hangs (bringup's Graph.stop sends it before SIGKILL)
    faulthandler.register(signal.SIGUSR1, all_threads=True)
    enforce_weights_only()     # no torch.load in a node process unpickles code (grasp_nodes.checkpoints)
    # SIGINT must not raise KeyboardInterrupt wherever the main thread happens to be: rclpy's
    # handler shuts the context down (which the spin loop below sees within SPIN_PERIOD_S) and
    # then calls Python's handler, whose KeyboardInterrupt landing inside rclpy's executor
    # constructor left a half-built executor whose garbage collection segfaulted (teardown
    # probe, about 1 SIGINT in 100). With this handler a SIGINT only shuts the context down.
    signal.signal(signal.SIGINT, _sigint_shuts_down_only)
    rclpy.init(args=args)
    node = executor = None
    code = 0
    exit_code = [0]           # what the teardown watchdog exits with: the node's final code
    try:
        try:
            node = node_factory()
        except ConfigError as e:
            rclpy.logging.get_logger("grasp_nodes").error(f"invalid configuration: {e}")
            code = 2
            return code
        except Exception:  # noqa: BLE001
            if rclpy.ok():
                raise
            # SIGINT while the node was being built (its next create_* call raised on the shut-
            # down context): there is nothing to tear down; the shell's code for an interrupt
            code = 130
            return code
        # the node's own exit code from here on, even when the spin never starts: a SIGINT that
        # arrives while the executor is built shuts the context down and add_node raises (fresh-
        # clone CI, session 11: the teardown probe exited 0 instead of its code 3)
        code = getattr(node, "exit_code", 0)
        try:
            executor = (MultiThreadedExecutor(num_threads=4 if multithreaded is True else int(multithreaded))
                        if multithreaded else SingleThreadedExecutor())
            executor.add_node(node)
            # spin in bounded waits, not executor.spin(): a SIGINT whose wake-up of the wait set
            # is lost left a node blocked in wait_set.wait() until bringup SIGKILLed it (seen in
            # CI; faulthandler stacks in the node logs); every 0.25 s the context is checked
            while node.context.ok():
                executor.spin_once(timeout_sec=SPIN_PERIOD_S)
        except (KeyboardInterrupt, ExternalShutdownException):
            pass
        except Exception:  # noqa: BLE001
            # SIGINT shuts the context down while the executor is built or a multithreaded
            # executor builds its wait set: rclpy raises RCLError ("the given context is not
            # valid") instead of ExternalShutdownException. That is a clean shutdown; anything
            # else is not.
            if node.context.ok():
                raise
        if after_spin is not None:
            code = after_spin(node)
        else:
            code = getattr(node, "exit_code", 0)
    finally:
        # from here the node's work is over: the teardown (executor, node, context, and the
        # interpreter's join of the executor's worker threads) gets TEARDOWN_TIMEOUT_S, then the
        # process exits with the node's code, its stacks in its log. Fast DDS has hung in
        # participant and publisher teardown (grasp_generator SIGKILLed by bringup after the
        # overload test, fresh-clone CI, session 16; destroy_publisher, session 9)
        exit_code[0] = code if sys.exc_info()[1] is None else 1
        _exit_if_teardown_hangs(exit_code)
        # rclpy's signal thread triggers every executor's SIGINT guard condition; destroying one
        # while that thread still runs after the SIGINT segfaulted about 1 run in 60 (teardown
        # probe, faulthandler: rclpy signals.destroy <- executor.shutdown). Uninstalling the
        # handlers stops that thread first; a second SIGINT during teardown then raises
        # KeyboardInterrupt here, which is what it asks for
        signals.uninstall_signal_handlers()
        if executor is not None:
            # stop the executor (its worker threads and the tasks it has taken) before the node
            # is destroyed: a service destroyed while the executor still held its handle blocked
            # in destroy_when_not_in_use until bringup SIGKILLed the generator (fresh-clone CI
            # run, session 10; faulthandler stack: rclpy service.destroy <- destroy_node)
            executor.shutdown(timeout_sec=2.0)
        if node is not None:
            close = getattr(node, "close", None)
            if close is not None:
                close()
            if skip_destroy:
                sys.stdout.flush()
                sys.stderr.flush()
                os._exit(code)
            if not _returns_within(node.destroy_node, DESTROY_TIMEOUT_S):
                # rclpy's destroy_node waits in destroy_when_not_in_use while anything still
                # holds the node's handle (fresh-clone CI, session 11: part_grounding SIGKILLed at
                # the demo's teardown, its stack there, the executor already shut down). The
                # node's own work is done (close() ran): say so, dump the stacks to the log and
                # end with the node's exit code instead of waiting for bringup's SIGKILL
                sys.stderr.write(f"destroy_node did not return within {DESTROY_TIMEOUT_S} s; exiting "
                                 f"with code {code} without it\n")
                faulthandler.dump_traceback(all_threads=True)
                sys.stdout.flush()
                sys.stderr.flush()
                os._exit(code)
        rclpy.try_shutdown()
        exit_code[0] = code
    return code


def _sigint_shuts_down_only(signum, frame) -> None:
    """Python's SIGINT handler in a node process: nothing to do (rclpy's own handler, which runs
    first, has shut the context down)."""


#: How long a node's teardown waits for rclpy's destroy_node before the process exits without it.
DESTROY_TIMEOUT_S = 5.0
#: How long the whole teardown of a node process may take, from the end of its spin to the
#: process's exit (bringup's Graph.stop waits 30 s for every process before its SIGKILL).
TEARDOWN_TIMEOUT_S = 15.0


def _exit_if_teardown_hangs(exit_code: list) -> None:
    """A daemon timer: if the process still runs TEARDOWN_TIMEOUT_S from now, say so, dump every
    thread's stack to stderr (the node's log) and exit at once with ``exit_code[0]`` (read then,
    so the code set later in the teardown is the one used). A daemon thread keeps running while
    the interpreter joins the non-daemon ones at exit, so this also bounds that join."""
    def fire():
        sys.stderr.write(f"teardown did not finish within {TEARDOWN_TIMEOUT_S} s; exiting with code "
                         f"{exit_code[0]} without it\n")
        faulthandler.dump_traceback(all_threads=True)
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(exit_code[0])
    t = threading.Timer(TEARDOWN_TIMEOUT_S, fire)
    t.daemon = True
    t.name = "teardown_watchdog"
    t.start()


def _returns_within(fn: Callable[[], object], timeout_s: float) -> bool:
    """Run ``fn`` on a daemon thread; True when it returned within ``timeout_s`` (what it
    raised is raised here), False when it is still running."""
    done = threading.Event()
    raised: list = []

    def call():
        try:
            fn()
        except BaseException as e:  # noqa: BLE001 - re-raised in the caller's thread
            raised.append(e)
        finally:
            done.set()
    threading.Thread(target=call, daemon=True, name="destroy_node").start()
    if not done.wait(timeout_s):
        return False
    if raised:
        raise raised[0]
    return True
