"""Obstacles from raster maps: PNG images and ROS map_server YAML + PGM pairs."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import yaml
from numpy.typing import NDArray
from PIL import Image, UnidentifiedImageError
from shapely.geometry import Polygon, box

from drina.errors import InputError


def occupied_rectangles(occupied: NDArray[np.bool_]) -> list[tuple[int, int, int, int]]:
    """Cover the True pixels of a (rows, cols) mask with disjoint rectangles.

    Returns ``(col0, row0, col1, row1)`` half-open pixel ranges; runs along
    each row are merged, then identical runs of consecutive rows.
    """
    rects: list[tuple[int, int, int, int]] = []
    open_runs: dict[tuple[int, int], int] = {}
    rows, _ = occupied.shape
    for r in range(rows + 1):
        runs: set[tuple[int, int]] = set()
        if r < rows:
            line = np.concatenate(([False], occupied[r], [False])).astype(np.int8)
            edges = np.flatnonzero(np.diff(line))
            runs = {(int(a), int(b)) for a, b in zip(edges[::2], edges[1::2], strict=True)}
        for run in list(open_runs):
            if run not in runs:
                rects.append((run[0], open_runs.pop(run), run[1], r))
        for run in runs:
            open_runs.setdefault(run, r)
    return rects


def mask_to_polygons(occupied: NDArray[np.bool_], pixel: float, origin: tuple[float, float]) -> list[Polygon]:
    """Obstacle rectangles in map coordinates; pixel row 0 is the top of the image."""
    rows = occupied.shape[0]
    ox, oy = origin
    out = []
    for c0, r0, c1, r1 in occupied_rectangles(occupied):
        out.append(box(ox + c0 * pixel, oy + (rows - r1) * pixel, ox + c1 * pixel, oy + (rows - r0) * pixel))
    return out


def _read_gray(path: Path, field: str) -> NDArray[np.float64]:
    if not path.is_file():
        raise InputError(f"image file not found: {path}", field=field)
    try:
        with Image.open(path) as im:
            return np.asarray(im.convert("L"), dtype=float)
    except (UnidentifiedImageError, OSError) as exc:
        raise InputError(f"cannot read image {path}: {exc}", field=field) from None


def image_obstacles(path: Path, pixel: float, origin: tuple[float, float], *, field: str = "map.image") -> list[Polygon]:
    """Obstacles of a PNG (or any Pillow image): pixels darker than mid-grey (< 128)."""
    gray = _read_gray(path, f"{field}.file")
    return mask_to_polygons(gray < 128, pixel, origin)


def ros_map_obstacles(path: Path, *, field: str = "map.ros_map") -> tuple[list[Polygon], tuple[float, float], tuple[float, float]]:
    """Obstacles of a ROS map_server map, converted from metres to centimetres.

    Returns the polygons, the map's size ``(width, height)`` in cm and the ROS
    ``origin`` in cm.  map_server's origin is the world pose of the image's
    lower-left pixel; drina's map frame puts that corner at (0, 0), so a
    world point ``(X, Y)`` (cm) is ``(X - origin_x, Y - origin_y)`` in drina.
    A non-zero origin yaw is rejected: drina maps are axis-aligned.
    Cells with occupancy probability above ``occupied_thresh`` are obstacles;
    unknown cells are treated as free only if below ``free_thresh``, otherwise
    as obstacles (a planner should not drive into the unknown).
    """
    if not path.is_file():
        raise InputError(f"ROS map file not found: {path}", field=field)
    try:
        meta = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise InputError(f"malformed ROS map YAML {path}: {str(exc).splitlines()[0]}", field=field) from None
    if not isinstance(meta, dict):
        raise InputError(f"{path} is not a ROS map_server YAML mapping", field=field)
    for key in ("image", "resolution", "origin"):
        if key not in meta:
            raise InputError(f"{path} lacks the ROS map field '{key}'", field=field)
    try:
        res_cm = float(meta["resolution"]) * 100.0
        origin = [float(v) for v in list(meta["origin"])]
        ox, oy = origin[0] * 100.0, origin[1] * 100.0
        yaw = origin[2] if len(origin) > 2 else 0.0
        negate = int(meta.get("negate", 0))
        occ_t = float(meta.get("occupied_thresh", 0.65))
        free_t = float(meta.get("free_thresh", 0.196))
    except (TypeError, ValueError):
        raise InputError(f"{path} has a non-numeric resolution, origin or threshold", field=field) from None
    if abs(yaw) > 1e-9:
        raise InputError(f"{path}: a rotated origin (yaw {yaw:g}) is not supported", field=field)
    if not np.isfinite(res_cm) or res_cm <= 0:
        raise InputError(f"{path}: resolution must be positive", field=field)
    gray = _read_gray(path.parent / str(meta["image"]), f"{field}.image")
    p = gray / 255.0 if negate else (255.0 - gray) / 255.0
    occupied = (p > occ_t) | (p >= free_t) & (p <= occ_t)
    rows, cols = gray.shape
    polys = mask_to_polygons(occupied, res_cm, (0.0, 0.0))
    return polys, (cols * res_cm, rows * res_cm), (ox, oy)
