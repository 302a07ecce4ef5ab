#!/usr/bin/env python3
"""Draws a skeleton or a skeleton correspondence written by the segtransfer CLI to a PNG.

    python3 tools/render_skeleton.py FILE.json OUT.png [--mesh MESH.off [--mesh MESH2.off]]

FILE.json is the output of ``segtransfer skeleton`` (one skeleton: links as lines, junctions
and terminals as dots) or of ``segtransfer match`` (source and target side by side; matched
nodes drawn in the same colour on both sides, unmatched ones in grey). Each ``--mesh`` (OFF;
the CLI passes the meshes it read) is drawn translucent behind its skeleton, in the order of
the panels, and the view looks along the mesh's thinnest principal axis. Needs matplotlib;
exits with status 3 and a message when it is missing.
"""

from __future__ import annotations

import json
import sys


def _axes_equal(ax, points):
    import numpy as np

    p = np.asarray(points, dtype=float)
    if len(p) == 0:
        return
    lo, hi = p.min(axis=0), p.max(axis=0)
    centre, half = (lo + hi) / 2, max((hi - lo).max() / 2, 1e-9)
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)


def _view_along_thinnest_axis(ax, points):
    """Looks along the principal axis of least spread (skeleton_gallery's rule)."""
    import numpy as np
    from skeleton_gallery import _thinnest_view

    p = np.asarray(points, dtype=float)
    if len(p) >= 3:
        elev, azim = _thinnest_view(p)
        ax.view_init(elev=elev, azim=azim)


def _draw_mesh(ax, path):
    """The mesh translucent (a subset of at most 6000 triangles); returns its vertices."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection
    from skeleton_gallery import read_off

    v, faces = read_off(path)
    if len(faces):
        ax.add_collection3d(Poly3DCollection(v[faces], alpha=0.10, facecolor=(0.55, 0.6, 0.7),
                                             edgecolor="none"))
    return v


def _draw(ax, skeleton, colours, title, mesh=None):
    vertices = _draw_mesh(ax, mesh) if mesh else None
    nodes = [n["position"] for n in skeleton["nodes"]]
    degree = [0] * len(nodes)
    for link in skeleton["links"]:
        chain = link["nodes"]
        for a, b in zip(chain, chain[1:]):
            degree[a] += 1
            degree[b] += 1
            ax.plot(*zip(nodes[a], nodes[b]), color="0.6", linewidth=1)
    for i, p in enumerate(nodes):
        colour = colours[i] if colours else ("tab:red" if degree[i] >= 3 else "tab:blue")
        size = 18 if degree[i] != 2 else 6
        if colours is not None and colours[i] is None:
            colour, size = "0.8", 4
        if colours or degree[i] != 2:
            ax.scatter(*p, color=colour, s=size, depthshade=False)
    ax.set_title(title, fontsize=9)
    ax.set_axis_off()
    frame = vertices if vertices is not None and len(vertices) else nodes
    _axes_equal(ax, frame)
    _view_along_thinnest_axis(ax, frame)


def _match_colours(data):
    """One colour per link pair (and per key pair) on both sides; None = unmatched."""
    from matplotlib import colormaps

    cmap = colormaps["tab20"]
    ns, nt = len(data["source"]["nodes"]), len(data["target"]["nodes"])
    src, tgt = [None] * ns, [None] * nt
    for i, lp in enumerate(data["link_pairs"]):
        c = cmap(i % 20)
        for n in lp["source_nodes"]:
            src[n] = c
        for n in lp["target_nodes"]:
            tgt[n] = c
    for i, kp in enumerate(data["key_node_pairs"]):
        c = cmap((i * 7 + 3) % 20)
        for n in kp["source"]:
            src[n] = c
        for n in kp["target"]:
            tgt[n] = c
    return src, tgt


def main(argv: list[str]) -> int:
    args, meshes = [], []
    rest = list(argv[1:])
    while rest:
        a = rest.pop(0)
        if a == "--mesh" and rest:
            meshes.append(rest.pop(0))
        else:
            args.append(a)
    if len(args) != 2 or len(meshes) > 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    meshes += [None] * (2 - len(meshes))
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("render_skeleton.py: matplotlib is not installed; no picture", file=sys.stderr)
        return 3
    with open(args[0], encoding="utf-8") as f:
        data = json.load(f)
    if "source" in data and "target" in data:
        fig = plt.figure(figsize=(10, 5))
        src, tgt = _match_colours(data)
        _draw(fig.add_subplot(1, 2, 1, projection="3d"), data["source"], src, "source", meshes[0])
        _draw(fig.add_subplot(1, 2, 2, projection="3d"), data["target"], tgt,
              f"target ({len(data['link_pairs'])} link pairs, "
              f"{data['tree_nodes_explored']} tree nodes)", meshes[1])
    else:
        fig = plt.figure(figsize=(5, 5))
        _draw(fig.add_subplot(1, 1, 1, projection="3d"), data, None,
              f"{len(data['nodes'])} nodes, {len(data['links'])} links", meshes[0])
    fig.tight_layout()
    fig.savefig(args[1], dpi=120)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
