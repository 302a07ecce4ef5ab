"""tools/resolution_check.py: the midpoint subdivision, the fine-to-coarse label map and a run on
a benchmark-shaped folder made of generated shapes (no ../shared needed)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[3]
sys.path.insert(0, str(ROOT / "tools"))
import resolution_check as rc  # noqa: E402


def tetrahedron():
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    f = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]], dtype=np.int64)
    return v, f


def areas(v, f):
    return 0.5 * np.linalg.norm(np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]]), axis=1)


def normals(v, f):
    n = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    return n / np.linalg.norm(n, axis=1, keepdims=True)


def test_subdivision_keeps_the_surface_and_numbers_children_after_their_parent():
    v, f = tetrahedron()
    v2, f2 = rc.subdivide(v, f)
    assert len(f2) == 4 * len(f)
    assert len(v2) == len(v) + 6  # one new vertex per edge, shared by both faces
    child_area = areas(v2, f2).reshape(len(f), 4)
    np.testing.assert_allclose(child_area.sum(axis=1), areas(v, f))
    np.testing.assert_allclose(child_area, np.repeat(areas(v, f)[:, None] / 4, 4, axis=1))
    # Children of face i are faces 4i..4i+3, facing the same way as their parent.
    parent_normal = np.repeat(normals(v, f), 4, axis=0)
    np.testing.assert_allclose(np.sum(normals(v2, f2) * parent_normal, axis=1), 1.0)
    # Closed and consistently oriented: every directed edge once, its reverse once.
    edges = {(int(a), int(b)) for tri in f2 for a, b in zip(tri, np.roll(tri, -1))}
    assert len(edges) == 3 * len(f2)
    assert all((b, a) in edges for a, b in edges)


def test_each_coarse_face_takes_the_label_most_of_its_children_carry():
    fine = np.array([2, 2, 1, 2, 5, 5, 5, 1, 0, 3, 3, 0], dtype=np.int32)
    np.testing.assert_array_equal(rc.coarse_from_fine(fine, 3), [2, 5, 0])


def test_option_overrides_are_nested_and_typed():
    assert rc.parse_set(["analysis.msp_guided=true", "proxy.mode=volume", "jobs=2"]) == {
        "analysis": {"msp_guided": True}, "proxy": {"mode": "volume"}, "jobs": 2}


def test_two_resolutions_of_a_generated_target(tmp_path):
    shapes = Path(os.environ.get("SEGTRANSFER_SHAPES",
                                 ROOT / "build" / "release" / "bin" / "segtransfer_shapes"))
    if not shapes.exists():
        pytest.skip(f"no shape generator at {shapes} (set SEGTRANSFER_SHAPES)")
    (tmp_path / "off").mkdir()
    labels = tmp_path / "labels" / "Biped"
    labels.mkdir(parents=True)
    for model, seed in ((1, 0), (2, 5)):
        out = tmp_path / f"m{model}.off"
        subprocess.run([str(shapes), "--faces", "2000", "--seed", str(seed), "--pose", "0.3",
                        "--out", str(out)], check=True, capture_output=True)
        out.rename(tmp_path / "off" / f"{model}.off")
        (tmp_path / f"m{model}_labels.txt").rename(labels / f"{model}_labels.txt")
    rows_file = tmp_path / "rows.json"
    assert rc.main(["--psb", str(tmp_path), "--categories", "Biped", "--method", "nearest",
                    "--json", str(rows_file), "--markdown", str(tmp_path / "t.md")]) == 0
    (row,) = json.loads(rows_file.read_text())
    assert (row["source"], row["target"]) == (1, 2)
    # Nearest-surface labels on the same surface at 4x the faces: the same parts, so the
    # fine result mapped back agrees almost everywhere (a broken child order would not).
    assert row["same"] >= 0.95
    assert row["cd"] <= 0.05
    assert abs(row["accuracy_coarse"] - row["accuracy_fine"]) <= 0.03
    assert "| Biped | 1 |" in (tmp_path / "t.md").read_text()
