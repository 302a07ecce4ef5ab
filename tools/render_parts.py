"""Pictures of meshes coloured by part: same colour = same part name, side by side.

Software rendering with matplotlib (painter's algorithm over flat-shaded triangles), so it runs
headless without a GPU. Used by the demo and the docs' galleries.
"""

from __future__ import annotations

import colorsys
import hashlib
from dataclasses import dataclass, field

import numpy as np

UNASSIGNED = (0.62, 0.62, 0.62)


@dataclass
class View:
    """One panel: a triangle mesh with a label per triangle and the part names."""

    positions: np.ndarray  # N x 3
    triangles: np.ndarray  # M x 3
    labels: np.ndarray  # M, -1 = unassigned
    names: list[str] = field(default_factory=list)
    title: str = ""
    lines: list[np.ndarray] = field(default_factory=list)  # polylines drawn on top (K x 3 each)


def part_colour(name: str) -> tuple[float, float, float]:
    """A stable, well-separated colour per part name (the same name is the same colour everywhere)."""
    fixed = {
        "head": 0.0, "torso": 0.58, "body": 0.58, "upperarm": 0.1, "lowerarm": 0.16,
        "hand": 0.3, "upperleg": 0.75, "lowerleg": 0.83, "foot": 0.45, "tail": 0.9,
        "neck": 0.52, "ear": 0.66, "leg": 0.75, "arm": 0.1,
        "wing": 0.2, "stabilizer": 0.05, "rudder": 0.88, "engine": 0.0,
        "face": 0.07, "background": 0.58,
    }
    base = name.split("_")[0] if name not in fixed else name
    if base in fixed:
        hue = fixed[base]
    else:
        hue = int(hashlib.md5(name.encode()).hexdigest()[:6], 16) / float(0xFFFFFF)
    sat = 0.65 if "left" not in name else 0.45
    return colorsys.hsv_to_rgb(hue, sat, 0.92)


def _rotation(azimuth: float, elevation: float) -> np.ndarray:
    a, e = np.radians(azimuth), np.radians(elevation)
    rz = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
    rx = np.array([[1, 0, 0], [0, np.cos(e), -np.sin(e)], [0, np.sin(e), np.cos(e)]])
    return rx @ rz


def render(views: list[View], path: str, *, azimuth: float = 30.0, elevation: float = 15.0,
           up: str = "y", panel_size: float = 3.2, dpi: int = 110, legend: bool = True) -> None:
    """Writes a PNG with one panel per view, lit from the viewer, coloured by part name."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import PolyCollection
    from matplotlib.patches import Patch

    swap = {"y": [0, 2, 1], "z": [0, 1, 2], "x": [1, 2, 0]}[up]
    rot = _rotation(azimuth, elevation)
    fig, axes = plt.subplots(1, len(views), figsize=(panel_size * len(views), panel_size * 1.15),
                             squeeze=False)
    all_names: list[str] = []
    for ax, view in zip(axes[0], views):
        p = np.asarray(view.positions, dtype=float)[:, swap]
        if up == "y":
            p[:, 1] *= -1  # keep right-handed after the swap
        centre = 0.5 * (p.min(0) + p.max(0))
        scale = max(np.ptp(p, axis=0).max(), 1e-12)
        q = (p - centre) / scale @ rot.T  # x right, y depth, z up
        tri = np.asarray(view.triangles, dtype=int)
        a, b, c = q[tri[:, 0]], q[tri[:, 1]], q[tri[:, 2]]
        normal = np.cross(b - a, c - a)
        length = np.linalg.norm(normal, axis=1) + 1e-30
        facing = -normal[:, 1] / length  # towards the viewer (looking along +y)
        shade = 0.35 + 0.65 * np.clip(np.abs(facing), 0, 1)
        order = np.argsort(-(a[:, 1] + b[:, 1] + c[:, 1]))  # far to near
        labels = np.asarray(view.labels, dtype=int)
        colours = np.empty((len(tri), 3))
        for value in np.unique(labels):
            if value < 0 or value >= len(view.names):
                col = UNASSIGNED if value < 0 else part_colour(str(value))
            else:
                col = part_colour(view.names[value])
                if view.names[value] not in all_names:
                    all_names.append(view.names[value])
            colours[labels == value] = col
        colours = colours * shade[:, None]
        polys = np.stack([a[:, [0, 2]], b[:, [0, 2]], c[:, [0, 2]]], axis=1)[order]
        ax.add_collection(PolyCollection(polys, facecolors=colours[order], edgecolors="none",
                                         antialiased=False))
        for line in view.lines:
            lq = ((np.asarray(line, dtype=float)[:, swap] * ([1, -1, 1] if up == "y" else 1))
                  - centre) / scale @ rot.T
            ax.plot(lq[:, 0], lq[:, 2], color="black", lw=1.2)
        ax.set_xlim(-0.6, 0.6)
        ax.set_ylim(-0.6, 0.6)
        ax.set_aspect("equal")
        ax.axis("off")
        ax.set_title(view.title, fontsize=9)
    if legend and all_names:
        handles = [Patch(color=part_colour(n), label=n) for n in sorted(all_names)]
        fig.legend(handles=handles, loc="lower center", ncol=min(8, len(handles)), fontsize=7,
                   frameon=False)
    fig.tight_layout(rect=(0, 0.08 if legend and all_names else 0, 1, 1))
    fig.savefig(path, dpi=dpi)
    plt.close(fig)


def triangle_labels(mesh, polygon_labels) -> np.ndarray:
    """Per-triangle labels of a segtransfer.Mesh from per-polygon ones."""
    return np.asarray(polygon_labels)[np.asarray(mesh.triangle_polygon)]
