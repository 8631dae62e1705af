"""The cell's camera, table and workspace, read from config/cell.yaml (`/**: ros__parameters`).

Core module: no rclpy. Nodes build the same dataclasses from their declared parameters;
scripts, tests and the synthetic-data tools call :func:`load_cell_config`.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from .paths import config_dir


def quat_xyzw_to_matrix(q) -> np.ndarray:
    """(4,) quaternion xyzw (any norm > 0) -> (3,3) rotation matrix."""
    x, y, z, w = np.asarray(q, dtype=np.float64) / np.linalg.norm(q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def _range_ok(name: str, r) -> None:
    if len(r) != 2 or not all(np.isfinite(r)) or not r[0] < r[1]:
        raise ValueError(f"{name} must be [low, high] with low < high, got {list(r)}")


@dataclass(frozen=True)
class CameraConfig:
    """Pinhole colour camera with depth aligned to it.

    Optical frame: z forward, x right, y down; pixels, metres."""
    width: int = 640
    height: int = 480
    fx: float = 615.0
    fy: float = 615.0
    cx: float = 320.0
    cy: float = 240.0
    depth_min_m: float = 0.2
    depth_max_m: float = 3.0
    T_base_camera_xyz: tuple[float, float, float] = (0.0, 0.0, 0.0)
    T_base_camera_xyzw: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)

    @property
    def K(self) -> np.ndarray:
        """(3,3) intrinsic matrix."""
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])

    @property
    def T_base_camera(self) -> np.ndarray:
        """(4,4) pose of the camera optical frame in the base frame, metres."""
        T = np.eye(4)
        T[:3, :3] = quat_xyzw_to_matrix(self.T_base_camera_xyzw)
        T[:3, 3] = self.T_base_camera_xyz
        return T

    def validate(self) -> "CameraConfig":
        if int(self.width) != self.width or int(self.height) != self.height \
                or self.width <= 0 or self.height <= 0:
            raise ValueError(f"camera width/height must be positive integers, got "
                             f"{self.width}x{self.height}")
        for k in ("fx", "fy"):
            v = getattr(self, k)
            if not np.isfinite(v) or v <= 0:
                raise ValueError(f"camera {k} must be a positive focal length in pixels, got {v}")
        for k, lim in (("cx", self.width), ("cy", self.height)):
            v = getattr(self, k)
            if not np.isfinite(v) or not 0 <= v <= lim:
                raise ValueError(f"camera {k} must lie in [0, {lim}], got {v}")
        if not (np.isfinite(self.depth_min_m) and np.isfinite(self.depth_max_m)
                and 0 < self.depth_min_m < self.depth_max_m):
            raise ValueError(f"camera depth range must be 0 < min < max, got "
                             f"[{self.depth_min_m}, {self.depth_max_m}]")
        if len(self.T_base_camera_xyz) != 3 or not np.all(np.isfinite(self.T_base_camera_xyz)):
            raise ValueError("T_base_camera_xyz must be 3 finite numbers, got "
                             f"{self.T_base_camera_xyz}")
        q = np.asarray(self.T_base_camera_xyzw, dtype=float)
        if q.shape != (4,) or not np.all(np.isfinite(q)) or abs(np.linalg.norm(q) - 1.0) > 1e-3:
            raise ValueError(f"T_base_camera_xyzw must be a unit quaternion xyzw, got {list(q)}")
        return self


@dataclass(frozen=True)
class TableConfig:
    """Table top plane z = height_m in the base frame and its extent."""
    height_m: float = -0.18
    x_range_m: tuple[float, float] = (0.45, 1.05)
    y_range_m: tuple[float, float] = (-0.5, 0.5)

    def validate(self) -> "TableConfig":
        if not np.isfinite(self.height_m):
            raise ValueError(f"table height_m must be finite, got {self.height_m}")
        _range_ok("table x_range_m", self.x_range_m)
        _range_ok("table y_range_m", self.y_range_m)
        return self


@dataclass(frozen=True)
class WorkspaceConfig:
    """Area of the table (base frame) where scene objects are placed."""
    x_range_m: tuple[float, float] = (0.55, 0.85)
    y_range_m: tuple[float, float] = (-0.28, 0.28)

    def validate(self) -> "WorkspaceConfig":
        _range_ok("workspace x_range_m", self.x_range_m)
        _range_ok("workspace y_range_m", self.y_range_m)
        return self


@dataclass(frozen=True)
class CellConfig:
    camera: CameraConfig = field(default_factory=CameraConfig)
    table: TableConfig = field(default_factory=TableConfig)
    workspace: WorkspaceConfig = field(default_factory=WorkspaceConfig)
    base_frame: str = "base"
    camera_frame: str = "camera_color_optical_frame"

    def validate(self) -> "CellConfig":
        self.camera.validate()
        self.table.validate()
        self.workspace.validate()
        t, w = self.table, self.workspace
        if not (t.x_range_m[0] <= w.x_range_m[0] and w.x_range_m[1] <= t.x_range_m[1]
                and t.y_range_m[0] <= w.y_range_m[0] and w.y_range_m[1] <= t.y_range_m[1]):
            raise ValueError("workspace must lie inside the table extent")
        return self


def _tuple(v, n: int, name: str) -> tuple:
    try:
        out = tuple(float(x) for x in v)
    except TypeError as exc:
        raise ValueError(f"{name} must be a list of {n} numbers, got {v!r}") from exc
    if len(out) != n:
        raise ValueError(f"{name} must have {n} numbers, got {len(out)}")
    return out


def cell_config_from_params(p: dict) -> CellConfig:
    """Build and validate a CellConfig from the `ros__parameters` mapping; raises ValueError."""
    try:
        c, t, w = p["camera"], p["table"], p["workspace"]
        cam = CameraConfig(
            width=int(c["width"]), height=int(c["height"]),
            fx=float(c["fx"]), fy=float(c["fy"]), cx=float(c["cx"]), cy=float(c["cy"]),
            depth_min_m=float(c["depth_min_m"]), depth_max_m=float(c["depth_max_m"]),
            T_base_camera_xyz=_tuple(c["T_base_camera_xyz"], 3, "camera.T_base_camera_xyz"),
            T_base_camera_xyzw=_tuple(c["T_base_camera_xyzw"], 4, "camera.T_base_camera_xyzw"))
        table = TableConfig(float(t["height_m"]), _tuple(t["x_range_m"], 2, "table.x_range_m"),
                            _tuple(t["y_range_m"], 2, "table.y_range_m"))
        ws = WorkspaceConfig(_tuple(w["x_range_m"], 2, "workspace.x_range_m"),
                             _tuple(w["y_range_m"], 2, "workspace.y_range_m"))
    except (KeyError, TypeError) as exc:
        raise ValueError(f"cell config is missing or has a malformed key: {exc}") from exc
    return CellConfig(cam, table, ws, str(p.get("base_frame", "base")),
                      str(p.get("camera_frame", "camera_color_optical_frame"))).validate()


def load_cell_config(path: str | Path | None = None) -> CellConfig:
    """Read config/cell.yaml (or `path`) -> validated CellConfig; raises ValueError."""
    p = Path(path) if path else config_dir() / "cell.yaml"
    with open(p, encoding="utf-8") as fh:
        data = yaml.safe_load(fh)
    try:
        params = data["/**"]["ros__parameters"]
    except (KeyError, TypeError) as exc:
        raise ValueError(f"{p}: expected a '/**: ros__parameters' block") from exc
    return cell_config_from_params(params)
