#!/usr/bin/env python3
"""Two resolutions of one target (issue 12): does a transfer put the boundaries in the same places?

For every PSB target of the chosen categories (source = the category's lowest id, as in
`segtransfer bench`), the target is also split 1 -> 4 at its edge midpoints (the same surface,
four times the faces, another triangulation) and the source's labels are transferred onto both
in one call. The fine result is mapped back onto the coarse mesh (each face takes the label most
of its four children have) and compared with the coarse result by Cut Discrepancy (Chen et al.
2009, the bench's metric; goal <= 0.05) and by the share of faces with the same label.

    .venv/bin/python tools/resolution_check.py --psb build/psb --categories Human Ant \
        --limit 5 --method skeleton --markdown build/resolution.md

Needs the built module on the path (tools/setup.sh puts it in .venv). --set KEY=VALUE (for
example analysis.msp_guided=false) overrides an option as on the CLI.
"""
from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from cgal_compare import model_ids, read_off  # noqa: E402

import segtransfer  # noqa: E402

GOAL_CATEGORIES = ["Human", "FourLeg", "Ant", "Teddy", "Armadillo", "Bird", "Fish", "Octopus",
                   "Hand", "Plier", "Airplane", "Chair"]


def subdivide(v, f):
    """Midpoint subdivision: face i becomes faces 4i..4i+3 of the result (same surface)."""
    edges = np.sort(np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]), axis=1)
    unique, inverse = np.unique(edges, axis=0, return_inverse=True)
    mid = len(v) + inverse.reshape(3, -1).T  # per face: midpoints of (01, 12, 20)
    v2 = np.vstack([v, 0.5 * (v[unique[:, 0]] + v[unique[:, 1]])])
    a, b, c = f[:, 0], f[:, 1], f[:, 2]
    ab, bc, ca = mid[:, 0], mid[:, 1], mid[:, 2]
    f2 = np.stack([np.stack([a, ab, ca], 1), np.stack([ab, b, bc], 1),
                   np.stack([ca, bc, c], 1), np.stack([ab, bc, ca], 1)], 1).reshape(-1, 3)
    return v2, f2


def to_mesh(v, f):
    return segtransfer.Mesh(v.astype(float), f.reshape(-1).astype(np.int64),
                            np.full(len(f), 3, dtype=np.int64))


def coarse_from_fine(fine_labels, face_count):
    """The label most of each face's four children carry (ties: the lowest label)."""
    children = np.asarray(fine_labels).reshape(face_count, 4)
    out = np.empty(face_count, dtype=np.int32)
    for i, row in enumerate(children):
        values, counts = np.unique(row, return_counts=True)
        out[i] = values[np.argmax(counts)]
    return out


def parse_set(items):
    options: dict = {}
    for item in items:
        key, _, value = item.partition("=")
        node = options
        parts = key.split(".")
        for p in parts[:-1]:
            node = node.setdefault(p, {})
        try:
            node[parts[-1]] = json.loads(value)
        except json.JSONDecodeError:
            node[parts[-1]] = value
    return options


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--psb", type=Path, default=Path("build/psb"))
    ap.add_argument("--categories", nargs="+", default=GOAL_CATEGORIES)
    ap.add_argument("--limit", type=int, default=5, help="targets per category (default 5)")
    ap.add_argument("--method", default="skeleton")
    ap.add_argument("--set", dest="sets", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--markdown", type=Path, help="write the tables here")
    ap.add_argument("--json", type=Path, help="write per-target rows here")
    args = ap.parse_args(argv)
    if not (args.psb / "off").is_dir():
        sys.exit(f"{args.psb}/off not found: unpack ../shared/psb first (README)")
    options = parse_set(args.sets)

    rows = []
    for category in args.categories:
        ids = model_ids(args.psb, category)
        if len(ids) < 2:
            print(f"{category}: no labelled models, skipped", file=sys.stderr)
            continue
        source_id = ids[0]
        sv, sf = read_off(args.psb / "off" / f"{source_id}.off")
        source = to_mesh(sv, sf)
        source_labels, source_names = segtransfer.read_labels(
            str(args.psb / "labels" / category / f"{source_id}_labels.txt"), len(sf))
        for target_id in ids[1:1 + args.limit]:
            v, f = read_off(args.psb / "off" / f"{target_id}.off")
            v2, f2 = subdivide(v, f)
            coarse, fine = to_mesh(v, f), to_mesh(v2, f2)
            start = time.monotonic()
            labels, report = segtransfer.transfer(source, source_labels, [coarse, fine],
                                                  method=args.method, options=options)
            seconds = time.monotonic() - start
            if labels[0] is None or labels[1] is None:
                errors = [t.get("error") for t in report.get("targets", [])]
                print(f"{category} {target_id}: failed: {errors}", file=sys.stderr)
                continue
            mapped = coarse_from_fine(labels[1], len(f))
            cd = segtransfer.evaluate(coarse, labels[0], [mapped])["CD"]
            same = float(np.mean(np.asarray(labels[0]) == mapped))
            truth, truth_names = segtransfer.read_labels(
                str(args.psb / "labels" / category / f"{target_id}_labels.txt"), len(f))
            acc = [segtransfer.label_accuracy(coarse, x, source_names, truth, truth_names)
                   for x in (labels[0], mapped)]
            rows.append({"category": category, "source": source_id, "target": target_id,
                         "faces": len(f), "cd": cd, "same": same, "accuracy_coarse": acc[0],
                         "accuracy_fine": acc[1], "seconds": seconds})
            print(f"{category} {source_id}->{target_id}: CD {cd:.3f}, same label {same:.3f}, "
                  f"accuracy {acc[0]:.3f} / {acc[1]:.3f} ({seconds:.1f} s)", flush=True)

    lines = ["| category | targets | CD median | CD mean | CD <= 0.05 | same label | "
             "accuracy coarse | accuracy fine |", "|---|---|---|---|---|---|---|---|"]
    for category in dict.fromkeys(r["category"] for r in rows):
        rs = [r for r in rows if r["category"] == category]
        cds = [r["cd"] for r in rs]
        lines.append(f"| {category} | {len(rs)} | {statistics.median(cds):.3f} | "
                     f"{statistics.mean(cds):.3f} | {sum(c <= 0.05 for c in cds)}/{len(rs)} | "
                     f"{statistics.mean(r['same'] for r in rs):.3f} | "
                     f"{statistics.mean(r['accuracy_coarse'] for r in rs):.3f} | "
                     f"{statistics.mean(r['accuracy_fine'] for r in rs):.3f} |")
    if rows:
        cds = [r["cd"] for r in rows]
        lines.append(f"| all | {len(rows)} | {statistics.median(cds):.3f} | "
                     f"{statistics.mean(cds):.3f} | {sum(c <= 0.05 for c in cds)}/{len(rows)} | "
                     f"{statistics.mean(r['same'] for r in rows):.3f} | "
                     f"{statistics.mean(r['accuracy_coarse'] for r in rows):.3f} | "
                     f"{statistics.mean(r['accuracy_fine'] for r in rows):.3f} |")
    print("\n".join(lines))
    if args.markdown:
        args.markdown.write_text("\n".join(lines) + "\n")
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1) + "\n")
    return 0 if rows else 1


if __name__ == "__main__":
    sys.exit(main())
