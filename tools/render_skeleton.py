#!/usr/bin/env python3
"""Draws a skeleton or a skeleton correspondence written by the segtransfer CLI to a PNG.

    python3 tools/render_skeleton.py FILE.json OUT.png

FILE.json is the output of ``segtransfer skeleton`` (one skeleton: links as lines, junctions
and terminals as dots) or of ``segtransfer match`` (source and target side by side; matched
nodes drawn in the same colour on both sides, unmatched ones in grey). Needs matplotlib; exits
with status 3 and a message when it is missing.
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


def _draw(ax, skeleton, colours, title):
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
    _axes_equal(ax, nodes)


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
    if len(argv) != 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("render_skeleton.py: matplotlib is not installed; no picture", file=sys.stderr)
        return 3
    with open(argv[1], encoding="utf-8") as f:
        data = json.load(f)
    if "source" in data and "target" in data:
        fig = plt.figure(figsize=(10, 5))
        src, tgt = _match_colours(data)
        _draw(fig.add_subplot(1, 2, 1, projection="3d"), data["source"], src, "source")
        _draw(fig.add_subplot(1, 2, 2, projection="3d"), data["target"], tgt,
              f"target ({len(data['link_pairs'])} link pairs, "
              f"{data['tree_nodes_explored']} tree nodes)")
    else:
        fig = plt.figure(figsize=(5, 5))
        _draw(fig.add_subplot(1, 1, 1, projection="3d"), data, None,
              f"{len(data['nodes'])} nodes, {len(data['links'])} links")
    fig.tight_layout()
    fig.savefig(argv[2], dpi=120)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
