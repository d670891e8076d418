"""Obstacles from raster maps: PNG images and ROS map_server YAML + PGM pairs."""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TypeVar

import numpy as np
from numpy.typing import NDArray
from PIL import Image, UnidentifiedImageError
from shapely.geometry import Polygon, box

from drina import memory_budget as budget
from drina.errors import InputError
from drina.safe_yaml import load_yaml

_T = TypeVar("_T")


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


#: The most obstacle rectangles a raster map may make (each costs about 50 us and 2 kB to build and index):
#: a checkerboard image built to be slow is refused instead of taking minutes.
MAX_RECTANGLES = 300_000


def rectangle_count(occupied: NDArray[np.bool_]) -> int:
    """How many rectangles :func:`occupied_rectangles` makes, counted without making them.

    A run of obstacle pixels starts a rectangle unless the row above holds the very same run.
    """
    occ = np.asarray(occupied, dtype=bool)
    if occ.size == 0:
        return 0
    edges = np.diff(np.pad(occ, ((0, 0), (1, 1))).astype(np.int8), axis=1)
    rows, a = np.nonzero(edges == 1)
    _, b = np.nonzero(edges == -1)
    above = rows > 0
    r, a, b = rows[above] - 1, a[above], b[above]
    cum = np.zeros((occ.shape[0], occ.shape[1] + 1), dtype=np.int64)
    np.cumsum(occ, axis=1, out=cum[:, 1:])
    same = (edges[r, a] == 1) & (edges[r, b] == -1) & (cum[r, b] - cum[r, a] == b - a)
    return int(len(rows) - np.count_nonzero(same))


def mask_to_polygons(occupied: NDArray[np.bool_], pixel: float, origin: tuple[float, float], *,
                     field: str = "") -> list[Polygon]:
    """Obstacle rectangles in map coordinates; pixel row 0 is the top of the image.

    An image that makes more than :data:`MAX_RECTANGLES` rectangles is refused (InputError naming ``field``).
    """
    count = rectangle_count(occupied)
    if count > MAX_RECTANGLES:
        raise InputError(f"the image makes {count} obstacle rectangles, more than the {MAX_RECTANGLES} drina takes "
                         "(a map built to be slow, such as a checkerboard)", field=field)
    rows = occupied.shape[0]
    ox, oy = origin
    out = []
    for c0, r0, c1, r1 in occupied_rectangles(occupied):
        out.append(box(ox + c0 * pixel, oy + (rows - r1) * pixel, ox + c1 * pixel, oy + (rows - r0) * pixel))
    return out


#: Image modes read by their true grey value (see :func:`read_gray`).
_SIXTEEN_BIT = ("I;16", "I;16L", "I;16B", "I;16N", "I")


def _pixel_cap() -> int | None:
    cap = Image.MAX_IMAGE_PIXELS
    return int(cap) if cap else None


def read_gray(path: Path, field: str, *, max_memory_gb: float = budget.DEFAULT_MAX_MEMORY_GB) -> NDArray[np.float64]:
    """An image's grey values on a 0..255 scale, by their true values.

    8-bit grey as is; 16-bit grey (PNG, PGM) scaled from 0..65535; palette
    images through their palette; RGB by luminance; an alpha channel
    composited over white (a transparent pixel is background, i.e. free).
    Images of more pixels than Pillow's ``Image.MAX_IMAGE_PIXELS`` (or whose
    arrays would pass ``max_memory_gb``) are refused before they are decoded.
    """
    return _read(path, field, max_memory_gb, _gray_values)


def _read(path: Path, field: str, max_memory_gb: float, decode: Callable[[Image.Image, Path, str], _T]) -> _T:
    """Open an image within the pixel cap and the memory budget, and ``decode`` it."""
    if not path.is_file():
        raise InputError(f"image file not found: {path}", field=field)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", Image.DecompressionBombWarning)  # the cap is checked here, in one line
            with Image.open(path) as im:
                w, h = im.size
                cap = _pixel_cap()
                if cap is not None and w * h > cap:
                    raise InputError(f"the image {path} has {w} x {h} = {w * h:.3g} pixels, more than the "
                                     f"{cap:.3g} (Pillow's MAX_IMAGE_PIXELS) drina reads", field=field)
                budget.check(w * h * 48.0, what=f"the image {path} ({w} x {h} pixels)", field=field,
                             limit_gb=max_memory_gb)
                return decode(im, path, field)
    except Image.DecompressionBombError:  # Pillow's own refusal, above twice the cap
        raise InputError(f"the image {path} has more pixels than the {_pixel_cap() or 0:.3g} (Pillow's "
                         "MAX_IMAGE_PIXELS) drina reads", field=field) from None
    except (UnidentifiedImageError, OSError, SyntaxError, ValueError) as exc:
        raise InputError(f"cannot read image {path}: {exc}", field=field) from None


def _gray_values(im: Image.Image, path: Path, field: str) -> NDArray[np.float64]:
    grey, alpha = _grey_and_alpha(im, path, field)
    return grey if alpha is None else grey * alpha + 255.0 * (1.0 - alpha)


def _grey_and_alpha(im: Image.Image, path: Path, field: str) -> tuple[NDArray[np.float64], NDArray[np.float64] | None]:
    """Grey values (0..255) and, for an image with an alpha channel, its opacity (0..1); None when it has none."""
    mode = im.mode
    if mode in _SIXTEEN_BIT:
        return np.clip(np.asarray(im, dtype=np.float64), 0, 65535) * (255.0 / 65535.0), None
    if mode == "F":
        raise InputError(f"the image {path} holds floating-point pixels: use an 8- or 16-bit image", field=field)
    if mode == "P" and "transparency" in im.info or mode in ("LA", "La", "PA", "RGBA", "RGBa"):
        rgba = np.asarray(im.convert("RGBA"), dtype=np.float64)
        grey = rgba[..., 0] * 0.299 + rgba[..., 1] * 0.587 + rgba[..., 2] * 0.114
        return grey, rgba[..., 3] / 255.0
    return np.asarray(im.convert("L"), dtype=np.float64), None


def read_grey_alpha(path: Path, field: str, *, max_memory_gb: float = budget.DEFAULT_MAX_MEMORY_GB,
                    ) -> tuple[NDArray[np.float64], NDArray[np.float64] | None]:
    """Like :func:`read_gray`, but the grey values are not composited: also the opacity (None without alpha)."""
    return _read(path, field, max_memory_gb, _grey_and_alpha)


@dataclass(frozen=True)
class Raster:
    """The obstacles a raster map makes, and what the map's checks and hints need to know of it."""

    obstacles: list[Polygon]
    #: the image's extent in map units (width, height)
    extent: tuple[float, float]
    #: the fraction of its pixels that are obstacles (a hint that an image is inverted when most are)
    occupied: float


#: The default threshold of ``map.image``: a pixel darker than this (0..255 grey) is an obstacle.
DEFAULT_THRESHOLD = 128.0


def image_obstacles(path: Path, pixel: float, origin: tuple[float, float], *, negate: bool = False,
                    threshold: float = DEFAULT_THRESHOLD, field: str = "map.image",
                    max_memory_gb: float = budget.DEFAULT_MAX_MEMORY_GB) -> Raster:
    """Obstacles of a PNG (or any Pillow image): pixels darker than ``threshold`` (lighter ones with ``negate``).

    ``pixel`` is the side of one pixel in map units; ``origin`` the map position of the image's lower-left corner.
    """
    gray = read_gray(path, f"{field}.file", max_memory_gb=max_memory_gb)
    occupied = gray > 255.0 - threshold if negate else gray < threshold
    return _raster(occupied, pixel, origin, f"{field}.file")


def _raster(occupied: NDArray[np.bool_], pixel: float, origin: tuple[float, float], field: str) -> Raster:
    rows, cols = occupied.shape
    share = float(occupied.mean()) if occupied.size else 0.0
    return Raster(mask_to_polygons(occupied, pixel, origin, field=field), (cols * pixel, rows * pixel), share)


#: map_server's modes drina reads (see :func:`ros_occupied`); ``raw`` is refused.
ROS_MODES = ("trinary", "scale")


def _ros_number(meta: dict, key: str, path: Path, field: str, default: float | None = None,
                within: tuple[float, float] = (0.0, 1.0)) -> float:
    v = meta.get(key, default)
    if isinstance(v, bool) or not isinstance(v, (int, float)) or isinstance(v, float) and not math.isfinite(v):
        raise InputError(f"{key} must be a finite number, got {v!r}"[:120], field=field, file=str(path))
    lo, hi = within
    if not lo <= v <= hi:
        raise InputError(f"{key} must be in [{lo:g}, {hi:g}], got {v!r}"[:120], field=field, file=str(path))
    return float(v)


def read_ros_meta(path: Path, field: str = "map.ros_map") -> dict:
    """A ROS map_server YAML, checked: resolution, a finite 3-number origin, negate, mode and thresholds."""
    if not path.is_file():
        raise InputError(f"ROS map file not found: {path}", field=field)
    meta = load_yaml(path, field=field)
    file = str(path)
    if not isinstance(meta, dict):
        raise InputError("is not a ROS map_server YAML mapping", field=field, file=file)
    for key in ("image", "resolution", "origin"):
        if key not in meta:
            raise InputError(f"lacks the ROS map field '{key}'", field=field, file=file)
    if not isinstance(meta["image"], str) or not meta["image"]:
        raise InputError("image must be the image file's path", field=field, file=file)
    res = _ros_number(meta, "resolution", path, field, within=(1e-6, 1e3))
    if res <= 0:
        raise InputError("resolution must be positive", field=field, file=file)
    origin = meta["origin"]
    if (not isinstance(origin, list) or len(origin) != 3
            or any(isinstance(v, bool) or not isinstance(v, (int, float)) or isinstance(v, float) and not math.isfinite(v)
                   for v in origin)):
        raise InputError(f"origin must be [x, y, yaw], three finite numbers, got {origin!r}"[:160], field=field, file=file)
    if any(abs(v) > 1e5 for v in origin):
        raise InputError("origin must lie within 100 km (|x|, |y|, |yaw| <= 1e5)", field=field, file=file)
    negate = meta.get("negate", 0)
    if negate not in (0, 1) or isinstance(negate, (bool, float)):
        raise InputError(f"negate must be 0 or 1, got {negate!r}"[:120], field=field, file=file)
    mode = meta.get("mode", "trinary")
    if mode == "raw":
        raise InputError("mode raw is not supported (its pixels are occupancy values, not grey levels): save the map "
                         "in trinary or scale mode", field=field, file=file)
    if mode not in ROS_MODES:
        raise InputError(f"mode must be one of {', '.join(ROS_MODES)}, got {mode!r}"[:120], field=field, file=file)
    occ = _ros_number(meta, "occupied_thresh", path, field, 0.65)
    free = _ros_number(meta, "free_thresh", path, field, 0.196)
    if not free < occ:
        raise InputError(f"free_thresh ({free:g}) must be below occupied_thresh ({occ:g})", field=field, file=file)
    return {"image": meta["image"], "resolution": res, "origin": [float(v) for v in origin], "negate": int(negate),
            "mode": mode, "occupied_thresh": occ, "free_thresh": free}


def ros_map_obstacles(path: Path, *, field: str = "map.ros_map", max_memory_gb: float = budget.DEFAULT_MAX_MEMORY_GB,
                      ) -> tuple[Raster, tuple[float, float]]:
    """Obstacles of a ROS map_server map, converted from metres to centimetres.

    Returns the raster (its extent is the map's size in cm) and the ROS
    ``origin`` in cm.  map_server's origin is the world pose of the image's
    lower-left pixel; drina's map frame puts that corner at (0, 0), so a
    world point ``(X, Y)`` (cm) is ``(X - origin_x, Y - origin_y)`` in drina.
    A non-zero origin yaw is rejected: drina maps are axis-aligned.
    """
    meta = read_ros_meta(path, field)
    res_cm = meta["resolution"] * 100.0
    ox, oy = meta["origin"][0] * 100.0, meta["origin"][1] * 100.0
    if abs(meta["origin"][2]) > 1e-9:
        raise InputError(f"a rotated origin (yaw {meta['origin'][2]:g}) is not supported", field=field, file=str(path))
    image = path.parent / meta["image"]
    if meta["mode"] == "scale":
        grey, alpha = read_grey_alpha(image, f"{field}.image", max_memory_gb=max_memory_gb)
    else:
        grey, alpha = read_gray(image, f"{field}.image", max_memory_gb=max_memory_gb), None
    occupied = ros_occupied(grey, alpha, meta)
    return _raster(occupied, res_cm, (0.0, 0.0), f"{field}.image"), (ox, oy)


def ros_occupied(grey: NDArray[np.float64], alpha: NDArray[np.float64] | None, meta: dict) -> NDArray[np.bool_]:
    """The cells drina keeps out of: map_server's occupied (100) and unknown (-1) cells.

    As map_server reads them: ``p = (255 - grey) / 255`` (``grey / 255`` with
    ``negate``); ``p > occupied_thresh`` is occupied, ``p < free_thresh`` free.
    A cell in between is unknown in ``trinary`` mode; in ``scale`` mode it is a
    cost of 1..99 (which drina, having no costs, drives through) unless the
    pixel is not fully opaque, which makes it unknown.  In ``trinary`` mode an
    alpha channel is composited over white, as every image drina reads.
    """
    p = grey / 255.0 if meta["negate"] else (255.0 - grey) / 255.0
    occ_t, free_t = meta["occupied_thresh"], meta["free_thresh"]
    between = (p >= free_t) & (p <= occ_t)
    if meta["mode"] == "scale":
        between &= np.zeros(grey.shape, dtype=bool) if alpha is None else alpha < 1.0
    return (p > occ_t) | between
