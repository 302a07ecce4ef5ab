#!/usr/bin/env python3
"""Which skeleton node stands for which part of the surface: a PNG with two panels.

    .venv/bin/python tools/render_ownership.py OUT.png MESH SKELETON.json [--up y]

SKELETON.json is the output of ``segtransfer skeleton MESH``. The left panel colours each
triangle by the node its corners collapsed into (the nodes' ``"collapsed_vertices"``; the owned
``"vertices"`` when the skeleton has no others), the right one by the node that owns them
(``"vertices"``; docs/stages/skeleton.md, step 9). A triangle takes the node most of its corners
have; each node has its own colour; the skeleton's links are drawn on top. The captions count
the nodes that stand for no vertex.
"""

from __future__ import annotations

import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from render_parts import View, render  # noqa: E402


def triangle_nodes(triangles: np.ndarray, vertex_node: np.ndarray) -> np.ndarray:
    """Per triangle: the node of two or three of its corners, else that of its first."""
    n = vertex_node[triangles]
    return np.where(n[:, 1] == n[:, 2], n[:, 1], n[:, 0])


def node_vertices(nodes: list[dict], key: str) -> list[list[int]]:
    """Each node's vertices under `key`; the owned ones when no node has that key."""
    if not any(key in n for n in nodes):
        key = "vertices"
    return [n.get(key, []) for n in nodes]


def vertex_nodes(nodes: list[dict], key: str, vertex_count: int) -> np.ndarray:
    out = np.full(vertex_count, -1, dtype=int)
    for i, vertices in enumerate(node_vertices(nodes, key)):
        out[np.asarray(vertices, dtype=int)] = i
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out", help="PNG to write")
    ap.add_argument("mesh", help="the mesh the skeleton was extracted from")
    ap.add_argument("skeleton", help="`segtransfer skeleton` JSON")
    ap.add_argument("--up", choices=["x", "y", "z"], default="y", help="the mesh's up axis")
    ap.add_argument("--azimuth", type=float, default=30.0)
    args = ap.parse_args(argv)

    import segtransfer

    mesh = segtransfer.read_mesh(args.mesh)
    skeleton = json.load(open(args.skeleton, encoding="utf-8"))
    nodes = skeleton["nodes"]
    positions = np.asarray(mesh.positions)
    triangles = np.asarray(mesh.triangles, dtype=int)
    if any(max(n["vertices"], default=-1) >= len(positions) for n in nodes):
        print(f"{args.skeleton} does not belong to {args.mesh}", file=sys.stderr)
        return 2
    lines = [np.asarray([nodes[i]["position"] for i in link["nodes"]]) for link in skeleton["links"]]
    names = [f"node {i}" for i in range(len(nodes))]
    views = []
    for key, title in (("collapsed_vertices", "collapsed into"), ("vertices", "owned by")):
        owner = vertex_nodes(nodes, key, len(positions))
        without = sum(1 for v in node_vertices(nodes, key) if not v)
        views.append(View(positions, triangles, triangle_nodes(triangles, owner), names,
                          f"{title}: {without} of {len(nodes)} nodes without vertices", lines))
    render(views, args.out, azimuth=args.azimuth, up=args.up, panel_size=4.0, legend=False)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
