#!/usr/bin/env python3
"""Renders skeleton pictures: the skeleton over the translucent mesh, two views side by side.

Input: JSON files written by the skeleton sweep tests (native/tests/skeleton/sweep_test.cpp),
each {"mesh": path to OFF, "title": str, "skeleton": {"nodes": [...], "links": [...]},
"node_part": [...] (optional), "notes": str (optional)}.

    python3 tools/skeleton_gallery.py OUT_DIR IN1.json [IN2.json ...]
    python3 tools/skeleton_gallery.py --sheets OUT_DIR IN1.json [IN2.json ...]

The first form writes one picture per input (two views). ``--sheets`` writes one sheet per
category (the title's first word: "Human 1"), a small single-view picture of every model on it,
each captioned with its id, junction and terminal counts and the sweep's notes (M:part = an
extremity part without a terminal, T:part = a terminal in torso/body; red when there are any).

Terminals are blue, junctions red, other nodes black. Needs matplotlib and numpy only.
"""

import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402


def read_off(path, max_faces=6000):
    with open(path) as f:
        tokens = f.read().split()
    assert tokens[0].upper().startswith("OFF")
    pos = 1 if tokens[0].upper() == "OFF" else 0
    if pos == 0:
        tokens[0] = tokens[0][3:]
    nv, nf = int(tokens[pos]), int(tokens[pos + 1])
    pos += 3
    v = np.array(tokens[pos : pos + 3 * nv], dtype=float).reshape(nv, 3)
    pos += 3 * nv
    faces = []
    for _ in range(nf):
        k = int(tokens[pos])
        idx = [int(t) for t in tokens[pos + 1 : pos + 1 + k]]
        pos += 1 + k
        for i in range(1, k - 1):
            faces.append((idx[0], idx[i], idx[i + 1]))
    faces = np.array(faces, dtype=int)
    if len(faces) > max_faces:  # draw a subset: it is only the translucent backdrop
        faces = faces[np.linspace(0, len(faces) - 1, max_faces).astype(int)]
    return v, faces


def _nodes_and_degrees(sk):
    """Node positions and degrees (each edge is in exactly one link, so nothing counts twice)."""
    nodes = np.array([n["position"] for n in sk["nodes"]]) if sk["nodes"] else np.zeros((0, 3))
    degree = np.zeros(len(nodes), dtype=int)
    for link in sk["links"]:
        ids = link["nodes"]
        for a, b in zip(ids[:-1], ids[1:]):
            if a != b:
                degree[a] += 1
                degree[b] += 1
    return nodes, degree


def render(doc, out_path):
    v, faces = read_off(doc["mesh"])
    sk = doc["skeleton"]
    nodes, degree = _nodes_and_degrees(sk)
    centre = (v.max(0) + v.min(0)) / 2
    span = (v.max(0) - v.min(0)).max() / 2
    fig = plt.figure(figsize=(6, 3), dpi=80)
    views = [(10, -90), (15, -20)]
    for i, (elev, azim) in enumerate(views):
        ax = fig.add_subplot(1, 2, i + 1, projection="3d")
        tri = Poly3DCollection(v[faces], alpha=0.10, facecolor=(0.55, 0.6, 0.7), edgecolor="none")
        ax.add_collection3d(tri)
        for link in sk["links"]:
            ids = link["nodes"]
            if len(ids) >= 2:
                p = nodes[ids]
                ax.plot(p[:, 0], p[:, 1], p[:, 2], color="k", lw=1.0)
        for sel, colour, size in ((degree == 1, "tab:blue", 14), (degree >= 3, "tab:red", 14)):
            if sel.any():
                ax.scatter(*nodes[sel].T, color=colour, s=size, depthshade=False)
        ax.set_xlim(centre[0] - span, centre[0] + span)
        ax.set_ylim(centre[1] - span, centre[1] + span)
        ax.set_zlim(centre[2] - span, centre[2] + span)
        ax.view_init(elev=elev, azim=azim)
        ax.set_axis_off()
    title = doc.get("title", "")
    t = int((degree == 1).sum())
    j = int((degree >= 3).sum())
    fig.suptitle(f"{title}: {len(nodes)} nodes, {j} junctions, {t} terminals", fontsize=9)
    fig.subplots_adjust(left=0, right=1, bottom=0, top=0.92, wspace=0)
    fig.savefig(out_path)
    plt.close(fig)


def _thinnest_view(v):
    """Elevation and azimuth looking along the principal axis of least spread."""
    _, vectors = np.linalg.eigh(np.cov((v - v.mean(axis=0)).T))
    d = vectors[:, 0]
    if d[1] > 0:
        d = -d
    return float(np.degrees(np.arcsin(np.clip(d[2], -1, 1)))), float(np.degrees(np.arctan2(d[1], d[0])))


def _panel(ax, doc):
    v, _ = read_off(doc["mesh"], 1)
    sk = doc["skeleton"]
    nodes, degree = _nodes_and_degrees(sk)
    # The surface as a cloud of its vertices (at this size the silhouette is what shows).
    cloud = v[np.linspace(0, len(v) - 1, min(len(v), 5000)).astype(int)]
    ax.scatter(*cloud.T, s=0.3, color=(0.55, 0.6, 0.7), alpha=0.25, depthshade=False, linewidths=0)
    for link in sk["links"]:
        ids = link["nodes"]
        if len(ids) >= 2:
            p = nodes[ids]
            ax.plot(p[:, 0], p[:, 1], p[:, 2], color="k", lw=0.8)
    for sel, colour in ((degree == 1, "tab:blue"), (degree >= 3, "tab:red")):
        if sel.any():
            ax.scatter(*nodes[sel].T, color=colour, s=8, depthshade=False)
    centre = (v.max(0) + v.min(0)) / 2
    span = (v.max(0) - v.min(0)).max() / 2
    ax.set_xlim(centre[0] - span, centre[0] + span)
    ax.set_ylim(centre[1] - span, centre[1] + span)
    ax.set_zlim(centre[2] - span, centre[2] + span)
    ax.view_init(*_thinnest_view(v))
    ax.set_axis_off()
    return int((degree >= 3).sum()), int((degree == 1).sum())


def render_sheets(out_dir, paths, columns=4):
    by_category = {}
    for path in paths:
        with open(path) as f:
            doc = json.load(f)
        category = doc.get("title", os.path.basename(path)).split()[0]
        by_category.setdefault(category, []).append(doc)
    written = []
    for category, docs in sorted(by_category.items()):
        docs.sort(key=lambda d: int(d["title"].split()[-1]) if d["title"].split()[-1].isdigit() else 0)
        rows = (len(docs) + columns - 1) // columns
        fig = plt.figure(figsize=(2.0 * columns, 2.2 * rows), dpi=80)
        for i, doc in enumerate(docs):
            ax = fig.add_subplot(rows, columns, i + 1, projection="3d")
            j, t = _panel(ax, doc)
            notes = doc.get("notes", "").strip()
            ax.set_title(f"{doc['title']}: {j} J, {t} T" + (f"\n{notes}" if notes else ""),
                         fontsize=6.5, color="tab:red" if notes else "k")
        fig.suptitle(f"{category}: MSP skeletons (terminals blue, junctions red)", fontsize=9)
        fig.subplots_adjust(left=0, right=1, bottom=0, top=0.93, wspace=0, hspace=0.15)
        out = os.path.join(out_dir, f"skeletons_{category}.png")
        fig.savefig(out)
        plt.close(fig)
        written.append(out)
    return written


def main(argv):
    if len(argv) >= 2 and argv[1] == "--sheets":
        if len(argv) < 4:
            print(__doc__)
            return 2
        os.makedirs(argv[2], exist_ok=True)
        for out in render_sheets(argv[2], argv[3:]):
            print(out)
        return 0
    if len(argv) < 3:
        print(__doc__)
        return 2
    out_dir = argv[1]
    os.makedirs(out_dir, exist_ok=True)
    for path in argv[2:]:
        with open(path) as f:
            doc = json.load(f)
        name = os.path.splitext(os.path.basename(path))[0]
        render(doc, os.path.join(out_dir, f"skeleton_{name}.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
