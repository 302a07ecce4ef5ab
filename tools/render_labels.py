#!/usr/bin/env python3
"""Pictures of labelled meshes side by side, same colour = same part name.

Each panel is MESH:LABELS[:TITLE]: a mesh segtransfer reads (OFF, OBJ, PLY) and its labels per
polygon (.seg or _labels.txt, as `segtransfer transfer` writes them). A .seg file has no part
names: it takes those of the last _labels.txt given before it (or of the first one given at
all), so a ground truth .seg and a transferred _labels.txt get the same colours.

    .venv/bin/python tools/render_labels.py out.png \\
        source.off:source_labels.txt:source target.obj:target_labels.txt:transferred
"""
from __future__ import annotations

import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from render_parts import View, render, triangle_labels  # noqa: E402


def parse_panel(text: str) -> tuple[str, str, str]:
    """MESH:LABELS[:TITLE] (the title may hold colons)."""
    parts = text.split(":", 2)
    if len(parts) < 2:
        raise argparse.ArgumentTypeError(f"'{text}': expected MESH:LABELS[:TITLE]")
    mesh, labels = parts[0], parts[1]
    return mesh, labels, parts[2] if len(parts) > 2 else os.path.basename(mesh)


def panel_names(names: list[list[str]]) -> list[list[str]]:
    """The part names each panel colours by: its own, else those of the last panel before it
    that had names, else those of the first panel that has any ([] when none has)."""
    out, last = [], next((n for n in names if n), [])
    for n in names:
        last = n or last
        out.append(list(last))
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out", help="PNG to write")
    ap.add_argument("panels", nargs="+", type=parse_panel, help="MESH:LABELS[:TITLE]")
    ap.add_argument("--azimuth", type=float, default=30.0)
    ap.add_argument("--elevation", type=float, default=15.0)
    ap.add_argument("--up", choices=["x", "y", "z"], default="y", help="the meshes' up axis")
    args = ap.parse_args(argv)

    import segtransfer

    loaded = []
    for mesh_path, labels_path, title in args.panels:
        mesh = segtransfer.read_mesh(mesh_path)
        labels, names = segtransfer.read_labels(labels_path, mesh.polygon_count)
        loaded.append((mesh, np.asarray(labels), list(names), title))
    views = []
    for (mesh, labels, _, title), names in zip(loaded, panel_names([n for _, _, n, _ in loaded])):
        tri = triangle_labels(mesh, labels)
        views.append(View(np.asarray(mesh.positions), np.asarray(mesh.triangles), tri,
                          names or [str(v) for v in range(int(labels.max(initial=-1)) + 1)], title))
    render(views, args.out, azimuth=args.azimuth, elevation=args.elevation, up=args.up)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
