"""The skeleton pictures of the CLI (`segtransfer skeleton|match --picture`): the skeleton drawn
over the translucent mesh, and no temporary file left behind."""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import pytest

from conftest import blob, write_off

ROOT = Path(__file__).resolve().parents[3]
RENDER = ROOT / "tools" / "render_skeleton.py"

matplotlib = pytest.importorskip("matplotlib")


def inked(png: Path) -> int:
    """Pixels that are not (nearly) white."""
    from matplotlib import image

    rgb = image.imread(str(png))[:, :, :3]
    return int((rgb.min(axis=2) < 0.97).sum())


@pytest.fixture(scope="module")
def mesh_file(tmp_path_factory):
    positions, indices, sizes, _ = blob()
    path = tmp_path_factory.mktemp("pictures") / "blob.off"
    write_off(path, positions, indices, sizes)
    return path


def test_skeleton_picture_shows_the_mesh_and_leaves_no_file(cli, mesh_file, tmp_path):
    before = set(Path(tempfile.gettempdir()).glob("segtransfer_backdrop_*"))
    out, png = tmp_path / "s.json", tmp_path / "s.png"
    run = subprocess.run([cli, "skeleton", str(mesh_file), "--out", str(out), "--picture", str(png)],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert "no picture" not in run.stderr, run.stderr
    assert png.is_file()
    assert set(Path(tempfile.gettempdir()).glob("segtransfer_backdrop_*")) == before
    # The same skeleton drawn without the mesh has far less ink: the backdrop is there.
    bare = tmp_path / "bare.png"
    subprocess.run([sys.executable, str(RENDER), str(out), str(bare)], check=True, timeout=120)
    assert inked(png) > 2 * inked(bare)


def test_renderer_refuses_bad_arguments(mesh_file, tmp_path):
    run = subprocess.run([sys.executable, str(RENDER), "only_one_argument.json"],
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 2 and "render_skeleton.py" in run.stderr


LABELS = ROOT / "tools" / "render_labels.py"


def test_label_pictures_colour_each_part_and_share_names(mesh_file, tmp_path):
    """tools/render_labels.py: a panel per mesh; a .seg takes the names of a _labels.txt given
    before it (or the first one), so the same part has the same colour in every panel."""
    import segtransfer

    mesh = segtransfer.read_mesh(str(mesh_file))
    n = mesh.polygon_count
    centroid_z = np.asarray(mesh.positions)[np.asarray(mesh.triangles)].mean(axis=1)[:, 2]
    polygon_z = np.zeros(n)
    polygon_z[np.asarray(mesh.triangle_polygon)] = centroid_z
    labels = (polygon_z > np.median(polygon_z)).astype(np.int32)
    named = tmp_path / "blob_labels.txt"
    segtransfer.write_labels(str(named), labels, ["bottom", "top"])
    seg = tmp_path / "blob.seg"
    seg.write_text("\n".join(str(v) for v in labels) + "\n")
    png = tmp_path / "labels.png"
    run = subprocess.run([sys.executable, str(LABELS), str(png), f"{mesh_file}:{named}:named",
                          f"{mesh_file}:{seg}:numbered"], capture_output=True, text=True,
                         timeout=120)
    assert run.returncode == 0, run.stderr
    assert png.is_file() and inked(png) > 1000
    sys.path.insert(0, str(LABELS.parent))
    import render_labels

    a, b = ["head", "body"], ["arm"]
    assert render_labels.panel_names([[], a, [], b, []]) == [a, a, a, b, b]
    assert render_labels.panel_names([[], []]) == [[], []]
    bad = subprocess.run([sys.executable, str(LABELS), str(png), "no_labels_given.off"],
                         capture_output=True, text=True, timeout=60)
    assert bad.returncode == 2 and "MESH:LABELS" in bad.stderr


OWNERSHIP = ROOT / "tools" / "render_ownership.py"


def test_ownership_picture_and_its_node_per_triangle(cli, mesh_file, tmp_path):
    """tools/render_ownership.py: the collapse and the ownership side by side, each triangle in
    its node's colour; a skeleton of another mesh is refused."""
    out, png = tmp_path / "s.json", tmp_path / "own.png"
    subprocess.run([cli, "skeleton", str(mesh_file), "--out", str(out)], check=True,
                   capture_output=True, timeout=120)
    skeleton = json.loads(out.read_text())
    owned = sum(len(n["vertices"]) for n in skeleton["nodes"])
    run = subprocess.run([sys.executable, str(OWNERSHIP), str(png), str(mesh_file), str(out)],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert png.is_file() and inked(png) > 1000
    sys.path.insert(0, str(OWNERSHIP.parent))
    import render_ownership

    nodes = [{"vertices": [0, 1], "collapsed_vertices": [0, 1, 2]},
             {"vertices": [2, 3], "collapsed_vertices": [3]}]
    assert render_ownership.vertex_nodes(nodes, "vertices", 4).tolist() == [0, 0, 1, 1]
    assert render_ownership.vertex_nodes(nodes, "collapsed_vertices", 4).tolist() == [0, 0, 0, 1]
    without = [{"vertices": [0, 1]}, {"vertices": [2, 3]}]  # no spread: the owned ones
    assert render_ownership.vertex_nodes(without, "collapsed_vertices", 4).tolist() == [0, 0, 1, 1]
    triangles = np.array([[0, 1, 2], [2, 3, 0], [0, 2, 3]])
    assert render_ownership.triangle_nodes(triangles, np.array([0, 0, 1, 1])).tolist() == [0, 1, 1]
    small = tmp_path / "small.off"
    small.write_text("OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n")
    bad = subprocess.run([sys.executable, str(OWNERSHIP), str(png), str(small), str(out)],
                         capture_output=True, text=True, timeout=60)
    assert owned > 4 and bad.returncode == 2 and "does not belong" in bad.stderr
