"""Shared fixtures: small meshes built here (quads + triangle fans), with parts by construction."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

import segtransfer

ROOT = Path(__file__).resolve().parents[3]


@pytest.fixture(scope="session")
def cli():
    """The CLI binary ($SEGTRANSFER_BIN, else build/release/bin/segtransfer); skips without it."""
    path = os.environ.get("SEGTRANSFER_BIN") or str(ROOT / "build" / "release" / "bin" / "segtransfer")
    if not Path(path).is_file():
        pytest.skip(f"no CLI binary at {path} (set SEGTRANSFER_BIN)")
    return path

ANCHORS = np.array([[1.6, 0.0, 0.0], [-1.0, 0.8, 0.0], [-1.0, -0.8, 0.3], [0.0, 0.0, 1.2]])
NAMES = ["nose", "left", "right", "top"]


def blob(rings: int = 24, segments: int = 32, *, rotation=None, scale: float = 1.0,
         offset=(0.0, 0.0, 0.0), dtype=np.float64):
    """A lumpy, asymmetric closed UV sphere: quads with triangle fans at the poles.

    Returns (positions, indices, sizes, labels per polygon) with labels = nearest anchor of the
    polygon centre in the blob's own frame.
    """
    pts = [(0.0, 0.0, 1.0)]
    for i in range(1, rings):
        theta = np.pi * i / rings
        for j in range(segments):
            phi = 2 * np.pi * j / segments
            pts.append((np.sin(theta) * np.cos(phi), np.sin(theta) * np.sin(phi), np.cos(theta)))
    pts.append((0.0, 0.0, -1.0))
    p = np.array(pts)
    r = 1.0 + 0.45 * np.maximum(p[:, 0], 0) ** 2 + 0.15 * p[:, 1] + 0.1 * p[:, 2] ** 3
    p = p * r[:, None] * np.array([1.6, 1.0, 0.8])
    indices, sizes = [], []

    def ring(i, j):
        return 1 + (i - 1) * segments + (j % segments)

    south = len(pts) - 1
    for j in range(segments):
        indices += [0, ring(1, j), ring(1, j + 1)]
        sizes.append(3)
    for i in range(1, rings - 1):
        for j in range(segments):
            indices += [ring(i, j), ring(i + 1, j), ring(i + 1, j + 1), ring(i, j + 1)]
            sizes.append(4)
    for j in range(segments):
        indices += [ring(rings - 1, j), south, ring(rings - 1, j + 1)]
        sizes.append(3)
    indices = np.array(indices, dtype=np.int32)
    sizes = np.array(sizes, dtype=np.int32)
    starts = np.concatenate([[0], np.cumsum(sizes)[:-1]])
    centres = np.array([p[indices[s:s + n]].mean(0) for s, n in zip(starts, sizes)])
    labels = np.argmin(((centres[:, None, :] - ANCHORS[None]) ** 2).sum(-1), axis=1)
    if rotation is not None:
        p = p @ np.asarray(rotation).T
    p = p * scale + np.asarray(offset)
    return p.astype(dtype), indices, sizes, labels.astype(np.int32)


def rotation_matrix(axis, angle):
    axis = np.asarray(axis, dtype=float)
    axis /= np.linalg.norm(axis)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k


@pytest.fixture
def blob_mesh():
    p, idx, sizes, labels = blob()
    return segtransfer.Mesh(p, idx, sizes), labels


def write_off(path, positions, indices, sizes):
    """An OFF file of polygons (flat indices + sizes)."""
    lines = ["OFF", f"{len(positions)} {len(sizes)} 0"]
    lines += [" ".join(f"{c:.6f}" for c in p) for p in positions]
    at = 0
    for k in sizes:
        lines.append(" ".join(str(i) for i in [k, *indices[at:at + k]]))
        at += k
    path.write_text("\n".join(lines) + "\n")
