"""The static occupancy grid, its Euclidean distance map, the map PNG, and footprints on the grid."""
from __future__ import annotations

import math
from pathlib import Path
from typing import Tuple

import numpy as np
from PIL import Image

from .spec import FREE_VALUE, OCC_VALUE, RES, Obstacle, WorldSpec


def cells(v: float) -> int:
    return int(round(v / RES))


def build_grid(spec: WorldSpec) -> np.ndarray:
    """Occupancy (True = occupied), row 0 = lowest y (map frame), column 0 = lowest x."""
    grid = np.ones((cells(spec.size[1]), cells(spec.size[0])), dtype=bool)
    for r in spec.free:
        grid[cells(r.y0):cells(r.y1), cells(r.x0):cells(r.x1)] = False
    for r in spec.solid:
        grid[cells(r.y0):cells(r.y1), cells(r.x0):cells(r.x1)] = True
    return grid


def distance_map(occ: np.ndarray, chunk: int = 8) -> np.ndarray:
    """Exact Euclidean distance (m) from each cell centre to the nearest occupied cell centre."""
    h, w = occ.shape
    rows = np.repeat(np.arange(h, dtype=float)[:, None], w, axis=1)
    before = np.maximum.accumulate(np.where(occ, rows, -np.inf), axis=0)
    after = np.minimum.accumulate(np.where(occ, rows, np.inf)[::-1], axis=0)[::-1]
    g2 = np.minimum(np.minimum(rows - before, after - rows), float(h + w)) ** 2
    xs = np.arange(w, dtype=float)
    dx2 = (xs[:, None] - xs[None, :]) ** 2
    d2 = np.empty((h, w))
    for r0 in range(0, h, chunk):
        d2[r0:r0 + chunk] = (g2[r0:r0 + chunk, None, :] + dx2[None, :, :]).min(axis=2)
    return np.sqrt(d2) * RES


def clearance_at(dist: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """Conservative distance (m) from points to occupied space: cell-centre distance minus a
    cell diagonal (the point may sit anywhere in its cell, the obstacle anywhere in its own)."""
    pts = np.atleast_2d(pts)
    j = np.clip(np.floor(pts[:, 0] / RES).astype(int), 0, dist.shape[1] - 1)
    i = np.clip(np.floor(pts[:, 1] / RES).astype(int), 0, dist.shape[0] - 1)
    return dist[i, j] - RES * math.sqrt(2.0)


def occupied_at(grid: np.ndarray, pts: np.ndarray) -> np.ndarray:
    pts = np.atleast_2d(pts)
    j = np.floor(pts[:, 0] / RES).astype(int)
    i = np.floor(pts[:, 1] / RES).astype(int)
    outside = (i < 0) | (j < 0) | (i >= grid.shape[0]) | (j >= grid.shape[1])
    res = np.ones(len(pts), dtype=bool)
    res[~outside] = grid[i[~outside], j[~outside]]
    return res


def write_gray_png(path: Path, img: np.ndarray) -> None:
    """8-bit grayscale PNG (Pillow), img rows top first."""
    Image.fromarray(img.astype(np.uint8), mode="L").save(path, optimize=True)


def read_gray_png(path: Path) -> np.ndarray:
    return np.asarray(Image.open(path).convert("L"))


def grid_image(grid: np.ndarray) -> np.ndarray:
    return np.flipud(np.where(grid, OCC_VALUE, FREE_VALUE).astype(np.uint8))


# ----------------------------------------------------------------------------------------------
# Footprints
# ----------------------------------------------------------------------------------------------

def box_corners(x: float, y: float, yaw: float, length: float, width: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    local = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]]) * [length / 2.0, width / 2.0]
    return local @ np.array([[c, s], [-s, c]]) + [x, y]


def footprint_mask(shape: Tuple[int, int], o: Obstacle, grow: float = 0.0) -> np.ndarray:
    """Cells whose centres lie in the obstacle's footprint grown by `grow` metres."""
    h, w = shape
    yy, xx = np.mgrid[0:h, 0:w]
    px, py = (xx + 0.5) * RES - o.x, (yy + 0.5) * RES - o.y
    if o.shape == "cylinder":
        return px ** 2 + py ** 2 <= (o.radius + grow) ** 2
    c, s = math.cos(o.yaw), math.sin(o.yaw)
    u, v = c * px + s * py, -s * px + c * py
    return (np.abs(u) <= o.length / 2 + grow) & (np.abs(v) <= o.width / 2 + grow)


def body_mask(shape: Tuple[int, int], pose: Tuple[float, float, float], length: float,
              width: float, grow: float) -> np.ndarray:
    o = Obstacle("body", "box", pose[0], pose[1], yaw=pose[2], length=length, width=width)
    return footprint_mask(shape, o, grow)


def support(o: Obstacle, direction: np.ndarray) -> float:
    """Half-extent of the obstacle's footprint along a unit direction."""
    if o.shape == "cylinder":
        return o.radius
    c, s = math.cos(o.yaw), math.sin(o.yaw)
    return (abs(direction[0] * c + direction[1] * s) * o.length / 2
            + abs(-direction[0] * s + direction[1] * c) * o.width / 2)


def present_on(o: Obstacle, section: str) -> bool:
    return o.sections is None or section in o.sections


# ----------------------------------------------------------------------------------------------
