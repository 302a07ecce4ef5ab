"""What to write on a target, computed from plain arrays: vertex groups, seams, colours."""

from __future__ import annotations

import colorsys

import numpy as np

BOTH = "BOTH"  # a vertex shared by several parts is in each of their groups
LARGER = "LARGER"  # ... only in the group of the part with most of its faces (ties: larger part)


def face_of_corner(sizes) -> np.ndarray:
    """Polygon index of every corner (loop), from the corners per polygon."""
    sizes = np.asarray(sizes, dtype=np.int64)
    return np.repeat(np.arange(sizes.shape[0]), sizes)


def vertex_group_members(labels, corner_verts, sizes, part_count: int, vertex_count: int,
                         shared: str = BOTH) -> list[np.ndarray]:
    """Per part, the sorted vertex indices of its faces (weight 1 in the part's group)."""
    labels = np.asarray(labels, dtype=np.int64)
    corner_verts = np.asarray(corner_verts, dtype=np.int64)
    corner_part = labels[face_of_corner(sizes)]
    ok = corner_part >= 0
    verts, parts = corner_verts[ok], corner_part[ok]
    if shared == BOTH:
        pairs = np.unique(verts * max(part_count, 1) + parts)
        v, p = pairs // max(part_count, 1), pairs % max(part_count, 1)
        return [v[p == k] for k in range(part_count)]
    if shared != LARGER:
        raise ValueError(f"unknown shared-vertex mode '{shared}'")
    # incident faces per (vertex, part); the part with most wins, ties go to the larger part
    counts = np.zeros((vertex_count, part_count), dtype=np.int64)
    np.add.at(counts, (verts, parts), 1)
    size = np.bincount(labels[labels >= 0], minlength=part_count).astype(np.float64)
    score = counts + (size / (size.max() + 1.0))[None, :] * (counts > 0)
    best = np.argmax(score, axis=1)
    has = counts.sum(axis=1) > 0
    return [np.nonzero(has & (best == k))[0] for k in range(part_count)]


def border_edges(labels, corner_edges, sizes, edge_count: int) -> np.ndarray:
    """True for every edge between faces of different parts (a face with no part counts as a
    part of its own); open-boundary edges are not borders."""
    labels = np.asarray(labels, dtype=np.int64)
    corner_edges = np.asarray(corner_edges, dtype=np.int64)
    corner_label = labels[face_of_corner(sizes)]
    lo = np.full(edge_count, np.iinfo(np.int64).max)
    hi = np.full(edge_count, np.iinfo(np.int64).min)
    np.minimum.at(lo, corner_edges, corner_label)
    np.maximum.at(hi, corner_edges, corner_label)
    used = np.zeros(edge_count, dtype=bool)
    used[corner_edges] = True
    return used & (lo != hi)


def part_colour(index: int) -> tuple[float, float, float, float]:
    """A distinct, stable colour per part index (golden-ratio hues), RGBA in 0..1, linear."""
    if index < 0:
        return (0.5, 0.5, 0.5, 1.0)
    hue = (0.13 + index * 0.618033988749895) % 1.0
    sat = 0.65 if index % 2 == 0 else 0.5
    r, g, b = colorsys.hsv_to_rgb(hue, sat, 0.95)
    return (r, g, b, 1.0)


def part_colours(names: list[str]) -> list[tuple[float, float, float, float]]:
    return [part_colour(i) for i in range(len(names))]


def corner_colours(labels, sizes, part_count: int) -> np.ndarray:
    """Per corner RGBA (float32, flat), the colour of its face's part (grey for none)."""
    labels = np.asarray(labels, dtype=np.int64)
    palette = np.array([part_colour(i) for i in range(part_count)] + [part_colour(-1)],
                       dtype=np.float32)
    corner_label = labels[face_of_corner(sizes)]
    corner_label = np.where(corner_label < 0, part_count, corner_label)
    return palette[corner_label].reshape(-1)
