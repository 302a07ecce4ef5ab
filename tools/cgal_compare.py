#!/usr/bin/env python3
"""Our skeleton against CGAL's mean-curvature-flow skeleton, side by side on PSB meshes.

For each mesh: CGAL's program (native/bench/cgal, built only where CGAL is installed) and
`segtransfer skeleton`, each --repeat times, run one after the other (never in parallel: the
machine is shared). Reports per mesh the faces, CGAL's median seconds (in-process, wall and
CPU), ours (median of the analysis + skeleton stage seconds from the Report, and of the whole
process's wall and CPU time), the ratio ours / CGAL, and the same quality checks for both:

- extremity pieces without a terminal and terminals in torso/body, as defined in
  docs/stages/skeleton.md "PSB: extremity checks" (native/tests/skeleton/sweep_test.cpp,
  Sweep.DISABLED_Psb), reimplemented here on the PSB part labels;
- nodes inside the mesh (ray parity, majority of three directions) and their depth (distance to
  the nearest mesh vertex, relative to the bounding-box diagonal);
- node, terminal, junction and loop counts.

    .venv/bin/python tools/cgal_compare.py [--categories Human,Ant] [--limit N] [--repeat 3]
        [--out build/cgal/compare.tsv] [--markdown build/cgal/compare.md]

Needs numpy (scipy's KD-tree when present, brute force otherwise).
"""

import argparse
import json
import math
import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

try:
    from scipy.spatial import cKDTree
except ImportError:  # numpy brute force below
    cKDTree = None

ROOT = Path(__file__).resolve().parent.parent
CATEGORIES = [
    "Human", "FourLeg", "Ant", "Teddy", "Armadillo", "Bird",
    "Fish", "Octopus", "Hand", "Plier", "Airplane",
]  # fmt: skip
# docs/stages/skeleton.md "PSB: extremity checks" (sweep_test.cpp extremity_names()).
EXTREMITY_NAMES = {
    "head", "hand", "foot", "tail", "ear", "earhorn", "antenna", "thumb",
    "finger1", "finger2", "finger3", "finger4", "leg", "wing", "handle", "edge",
}  # fmt: skip
SPECKLE = 0.002  # pieces under this share of the area are label speckle, skipped
DEEP = 0.01  # a node is "deep" when inside and at least this share of the bbox diagonal in


# ---------------------------------------------------------------------------- input


def read_off(path):
    with open(path) as f:
        tokens = f.read().split()
    head = tokens[0].upper()
    if not head.startswith("OFF"):
        raise ValueError(f"{path}: not an OFF file")
    pos = 1
    if head != "OFF":  # "OFF8 4 0" written without a space
        tokens[0] = tokens[0][3:]
        pos = 0
    nv, nf = int(tokens[pos]), int(tokens[pos + 1])
    pos += 3
    v = np.array(tokens[pos : pos + 3 * nv], dtype=float).reshape(nv, 3)
    pos += 3 * nv
    rows = np.array(tokens[pos : pos + 4 * nf], dtype=np.int64).reshape(nf, 4)
    if not (rows[:, 0] == 3).all():
        raise ValueError(f"{path}: not a triangle mesh")
    return v, rows[:, 1:]


def read_labels(path, face_count):
    """PSB _labels.txt: a part name, then its 1-based faces. Returns (names, face label ids)."""
    names, ids = [], np.full(face_count, -1, dtype=np.int64)
    with open(path) as f:
        lines = [ln.strip() for ln in f]
    i = 0
    while i < len(lines):
        if not lines[i]:
            i += 1
            continue
        name = lines[i]
        faces = lines[i + 1].split() if i + 1 < len(lines) else []
        if name not in names:
            names.append(name)
        ids[np.array(faces, dtype=np.int64) - 1] = names.index(name)
        i += 2
    return names, ids


def model_ids(psb, category):
    d = psb / "labels" / category
    if not d.is_dir():
        return []
    return sorted((int(p.name.split("_")[0]) for p in d.glob("*_labels.txt")))


# ---------------------------------------------------------------------------- checks


def triangle_areas(v, f):
    return 0.5 * np.linalg.norm(np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]]), axis=1)


def label_instances(f, face_label, areas):
    """Face-connected pieces of each label (sweep_test.cpp label_instances)."""
    nf = len(f)
    edges = np.sort(np.stack([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]], axis=1).reshape(-1, 2), axis=1)
    face_of = np.repeat(np.arange(nf), 3)
    key = edges[:, 0] * (int(edges.max()) + 1) + edges[:, 1]
    order = np.argsort(key, kind="stable")
    key, face_of = key[order], face_of[order]
    same = np.nonzero(key[1:] == key[:-1])[0]
    a, b = face_of[same], face_of[same + 1]
    keep = (face_label[a] == face_label[b]) & (face_label[a] >= 0)
    a, b = a[keep], b[keep]
    parent = np.arange(nf)

    def find(x):
        root = x
        while parent[root] != root:
            root = parent[root]
        while parent[x] != root:
            parent[x], x = root, parent[x]
        return root

    for x, y in zip(a.tolist(), b.tolist()):
        rx, ry = find(x), find(y)
        if rx != ry:
            parent[max(rx, ry)] = min(rx, ry)
    inst = np.full(nf, -1, dtype=np.int64)
    inst_label, inst_area, index = [], [], {}
    # Numbered in order of their first face, as the C++ flood fill does.
    for t in range(nf):
        if face_label[t] < 0:
            continue
        r = find(t)
        if r not in index:
            index[r] = len(inst_label)
            inst_label.append(int(face_label[t]))
            inst_area.append(0.0)
        inst[t] = index[r]
        inst_area[index[r]] += areas[t]
    return inst, inst_label, inst_area


def node_majority(node_vertices, f, face_inst, nv):
    """sweep's node_majority_label: a vertex takes its first labelled face's piece; a node the
    piece most of its vertices are in (ties: the lowest piece; unlabelled counts as -1)."""
    labelled = np.nonzero(face_inst >= 0)[0]
    first_face = np.full(nv, len(f), dtype=np.int64)
    np.minimum.at(first_face, f[labelled].ravel(), np.repeat(labelled, 3))
    vertex_label = np.where(first_face < len(f), face_inst[np.minimum(first_face, len(f) - 1)], -1)
    out = []
    for vs in node_vertices:
        if len(vs) == 0:
            out.append(-1)
            continue
        labels, counts = np.unique(vertex_label[np.asarray(vs, dtype=np.int64)], return_counts=True)
        out.append(int(labels[np.argmax(counts)]))  # unique is sorted: first max = lowest label
    return out


def leg_is_extremity(category, names):
    if "foot" in names or "lowerleg" in names:
        return False
    return category not in ("Human", "Armadillo")


def extremity_check(category, names, f, face_label, areas, nodes, degree, nv):
    inst, inst_label, inst_area = label_instances(f, face_label, areas)
    node_inst = node_majority(nodes, f, inst, nv)
    total_area = float(areas.sum())
    leg_tip = leg_is_extremity(category, names)
    with_terminal, in_torso, notes = set(), 0, []
    for n, d in enumerate(degree):
        if d != 1 or node_inst[n] < 0:
            continue
        with_terminal.add(node_inst[n])
        name = names[inst_label[node_inst[n]]]
        if name in ("torso", "body"):
            in_torso += 1
            notes.append("T:" + name)
    missing = 0
    for i, lab in enumerate(inst_label):
        name = names[lab]
        if name not in EXTREMITY_NAMES or (name == "leg" and not leg_tip):
            continue
        if inst_area[i] < SPECKLE * total_area:
            continue
        if i not in with_terminal:
            missing += 1
            notes.append("M:" + name)
    return missing, in_torso, " ".join(notes)


def inside_parity(points, v, f):
    """Ray parity (Moller-Trumbore), majority of three directions: robust to a ray grazing an
    edge."""
    v0 = v[f[:, 0]]
    e1, e2 = v[f[:, 1]] - v0, v[f[:, 2]] - v0
    dirs = np.array([[0.5773, 0.5774, 0.5775], [-0.8017, 0.2673, 0.5345], [0.1961, -0.9806, 0.0123]])
    dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
    chunk = max(1, 2_000_000 // max(1, len(f)))
    votes = np.zeros(len(points), dtype=np.int64)
    for d in dirs:
        pvec = np.cross(d, e2)
        det = np.einsum("ij,ij->i", e1, pvec)
        ok = np.abs(det) > 1e-300
        inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
        for s in range(0, len(points), chunk):
            p = points[s : s + chunk]
            tvec = p[:, None, :] - v0[None, :, :]
            u = np.einsum("mnk,nk->mn", tvec, pvec) * inv
            qvec = np.cross(tvec, e1[None, :, :])
            w = (qvec @ d) * inv
            t = np.einsum("mnk,nk->mn", qvec, e2) * inv
            hit = ok & (u >= 0) & (w >= 0) & (u + w <= 1) & (t > 0)
            votes[s : s + chunk] += hit.sum(axis=1) % 2
    return votes >= 2


def nearest_vertex_distance(points, v):
    if cKDTree is not None:
        return cKDTree(v).query(points)[0]
    out = np.empty(len(points))
    for s in range(0, len(points), 256):
        p = points[s : s + 256]
        out[s : s + 256] = np.sqrt(((p[:, None, :] - v[None, :, :]) ** 2).sum(-1).min(axis=1))
    return out


def skeleton_quality(points, nodes, edges, v, f, category, names, face_label, areas):
    n = len(points)
    degree = np.zeros(n, dtype=np.int64)
    parent = list(range(n))

    def find(x):
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    for a, b in edges:
        degree[a] += 1
        degree[b] += 1
        parent[find(a)] = find(b)
    components = sum(1 for i in range(n) if find(i) == i)
    missing, in_torso, notes = extremity_check(category, names, f, face_label, areas, nodes, degree, len(v))
    diag = float(np.linalg.norm(v.max(axis=0) - v.min(axis=0)))
    inside = inside_parity(points, v, f) if n else np.zeros(0, dtype=bool)
    depth = nearest_vertex_distance(points, v) / diag if n else np.zeros(0)
    owned = np.zeros(len(v), dtype=bool)
    for vs in nodes:
        owned[np.asarray(vs, dtype=np.int64)] = True
    return {
        "nodes": n,
        "terminals": int((degree == 1).sum()),
        "junctions": int((degree >= 3).sum()),
        "loops": len(edges) - n + components,
        "missing": missing,
        "in_torso": in_torso,
        "notes": notes,
        "inside": float(inside.mean()) if n else 0.0,
        "deep": float((inside & (depth >= DEEP)).mean()) if n else 0.0,
        "depth": float(np.median(depth[inside])) if inside.any() else 0.0,
        "unowned": int((~owned).sum()),
    }


# ---------------------------------------------------------------------------- runs


def run_timed(cmd, timeout):
    """Runs cmd; returns (wall seconds, CPU seconds of the child incl. its threads)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(map(str, cmd))} failed ({p.returncode}): {p.stderr.strip()[-400:]}")
    return wall, cpu


def run_cgal(exe, mesh, out, repeat, timeout):
    run_timed([str(exe), str(mesh), "--out", str(out), "--repeat", str(repeat)], timeout)
    j = json.loads(out.read_text())
    points = np.array([n["position"] for n in j["nodes"]], dtype=float).reshape(-1, 3)
    nodes = [n["vertices"] for n in j["nodes"]]
    edges = [tuple(e) for e in j["edges"]]
    return j, points, nodes, edges


def stage_seconds(report):
    """Analysis + skeleton wall seconds: the report's "analysis_and_skeleton" (the stages overlap
    since stop 30, so their sum would count the overlap twice), else the sum of the stages."""
    seconds = report["seconds"]
    if "analysis_and_skeleton" in seconds:
        return seconds["analysis_and_skeleton"]
    return sum(s for k, s in seconds.items() if k.startswith(("analysis.", "skeleton.")))


def run_ours(exe, mesh, out, repeat, timeout):
    stage, wall, cpu, shapes = [], [], [], set()
    for _ in range(repeat):
        w, c = run_timed([str(exe), "skeleton", str(mesh), "--out", str(out)], timeout)
        j = json.loads(out.read_text())
        stage.append(stage_seconds(j["report"]))
        wall.append(w)
        cpu.append(c)
        shapes.add((len(j["nodes"]), len(j["links"])))
    points = np.array([n["position"] for n in j["nodes"]], dtype=float).reshape(-1, 3)
    nodes = [n["vertices"] for n in j["nodes"]]
    edges = set()
    for link in j["links"]:
        ns = link["nodes"]
        for a, b in zip(ns[:-1], ns[1:]):
            if a != b:
                edges.add((min(a, b), max(a, b)))
    return {
        "stage": statistics.median(stage),
        "wall": statistics.median(wall),
        "cpu": statistics.median(cpu),
        "deterministic": len(shapes) == 1,
        "stages": j["report"]["seconds"],
    }, points, nodes, sorted(edges)


# ---------------------------------------------------------------------------- output

COLUMNS = [
    "category", "model", "faces", "cgal_s", "cgal_cpu_s", "ours_stage_s", "ours_wall_s",
    "ours_cpu_s", "ratio", "ratio_wall", "ratio_cpu", "cgal_nodes", "ours_nodes",
    "cgal_terminals", "ours_terminals", "cgal_junctions", "ours_junctions", "cgal_loops",
    "ours_loops", "cgal_missing", "ours_missing", "cgal_in_torso", "ours_in_torso",
    "cgal_inside", "ours_inside", "cgal_deep", "ours_deep", "cgal_depth", "ours_depth",
    "cgal_notes", "ours_notes", "load1",
]  # fmt: skip


def fmt(x):
    if isinstance(x, float):
        return f"{x:.3f}"
    return str(x)


def summary_lines(rows):
    ratios = [r["ratio"] for r in rows]
    out = []
    if not rows:
        return ["no meshes measured"]
    worst = max(rows, key=lambda r: r["ratio"])
    third = sum(1 for r in rows if r["ratio"] <= 1 / 3)
    third_wall = sum(1 for r in rows if r["ratio_wall"] <= 1 / 3)
    third_cpu = sum(1 for r in rows if r["ratio_cpu"] <= 1 / 3)
    out.append(f"meshes {len(rows)}, faces {min(r['faces'] for r in rows)}-{max(r['faces'] for r in rows)}")
    out.append(
        f"ratio ours/CGAL (analysis + skeleton stage seconds / CGAL in-process wall): median "
        f"{statistics.median(ratios):.3f}, worst {worst['ratio']:.3f} ({worst['category']} "
        f"{worst['model']}, {worst['faces']} faces), best {min(ratios):.3f}; <= 1/3 on {third} "
        f"of {len(rows)}"
    )
    for lo, hi in ((0.0, 2.0), (2.0, 1e9)):
        rs = [r["ratio"] for r in rows if lo <= r["load1"] < hi]
        if rs:
            out.append(
                f"  measured at 1-min load {lo:g}{'+' if hi > 1e8 else f'-{hi:g}'}: {len(rs)} meshes, "
                f"ratio median {statistics.median(rs):.3f}, worst {max(rs):.3f}, <= 1/3 on "
                f"{sum(1 for x in rs if x <= 1 / 3)}"
            )
    out.append(
        f"ratio by process wall (ours whole process incl. reading and writing / CGAL load + one "
        f"run): median {statistics.median(r['ratio_wall'] for r in rows):.3f}, worst "
        f"{max(r['ratio_wall'] for r in rows):.3f}; <= 1/3 on {third_wall}"
    )
    out.append(
        f"ratio by CPU seconds (ours whole process, all threads / CGAL run): median "
        f"{statistics.median(r['ratio_cpu'] for r in rows):.3f}, worst "
        f"{max(r['ratio_cpu'] for r in rows):.3f}; <= 1/3 on {third_cpu}"
    )
    out.append(
        f"seconds summed over meshes: CGAL {sum(r['cgal_s'] for r in rows):.1f} wall "
        f"({sum(r['cgal_cpu_s'] for r in rows):.1f} CPU); ours stages "
        f"{sum(r['ours_stage_s'] for r in rows):.1f}, process wall "
        f"{sum(r['ours_wall_s'] for r in rows):.1f}, process CPU {sum(r['ours_cpu_s'] for r in rows):.1f}"
    )
    for who in ("cgal", "ours"):
        ok = sum(1 for r in rows if r[f"{who}_missing"] == 0 and r[f"{who}_in_torso"] == 0)
        out.append(
            f"{'CGAL' if who == 'cgal' else 'ours'}: extremity pieces without terminal "
            f"{sum(r[f'{who}_missing'] for r in rows)}, terminals in torso/body "
            f"{sum(r[f'{who}_in_torso'] for r in rows)}, models passing both {ok}/{len(rows)}; "
            f"nodes median {statistics.median(r[f'{who}_nodes'] for r in rows):.0f}, terminals "
            f"median {statistics.median(r[f'{who}_terminals'] for r in rows):.0f}, loops total "
            f"{sum(r[f'{who}_loops'] for r in rows)}; nodes inside "
            f"{statistics.mean(r[f'{who}_inside'] for r in rows):.3f} (mean of models), deep "
            f"inside (>= {DEEP:g} diag) {statistics.mean(r[f'{who}_deep'] for r in rows):.3f}, "
            f"median depth {statistics.median(r[f'{who}_depth'] for r in rows):.4f} diag"
        )
    return out


def per_category_lines(rows):
    out = [
        "| category | models | ratio median | ratio worst | CGAL pass | ours pass | CGAL missing | "
        "ours missing | CGAL torso | ours torso |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for c in dict.fromkeys(r["category"] for r in rows):
        rs = [r for r in rows if r["category"] == c]

        def passes(who, rs=rs):
            return sum(1 for r in rs if r[f"{who}_missing"] == 0 and r[f"{who}_in_torso"] == 0)

        out.append(
            f"| {c} | {len(rs)} | {statistics.median(r['ratio'] for r in rs):.3f} | "
            f"{max(r['ratio'] for r in rs):.3f} | {passes('cgal')} | {passes('ours')} | "
            f"{sum(r['cgal_missing'] for r in rs)} | {sum(r['ours_missing'] for r in rs)} | "
            f"{sum(r['cgal_in_torso'] for r in rs)} | {sum(r['ours_in_torso'] for r in rs)} |"
        )
    return out


def markdown_table(rows):
    head = (
        "| category | model | faces | CGAL s | CGAL CPU s | ours s (stages) | ours s (process) | "
        "ours CPU s (process) | ratio | nodes C/o | terminals C/o | junctions C/o | loops C/o | "
        "missing C/o | torso C/o | inside C/o | deep C/o | load | notes CGAL | notes ours |"
    )
    lines = [head, "|" + "---|" * (head.count("|") - 1)]
    for r in rows:
        pair = lambda k, r=r: f"{fmt(r['cgal_' + k])} / {fmt(r['ours_' + k])}"  # noqa: E731
        lines.append(
            f"| {r['category']} | {r['model']} | {r['faces']} | {r['cgal_s']:.3f} | "
            f"{r['cgal_cpu_s']:.3f} | {r['ours_stage_s']:.3f} | {r['ours_wall_s']:.3f} | "
            f"{r['ours_cpu_s']:.3f} | {r['ratio']:.3f} | {pair('nodes')} | {pair('terminals')} | "
            f"{pair('junctions')} | {pair('loops')} | {pair('missing')} | {pair('in_torso')} | "
            f"{r['cgal_inside']:.2f} / {r['ours_inside']:.2f} | {r['cgal_deep']:.2f} / "
            f"{r['ours_deep']:.2f} | {r['load1']:.1f} | {r['cgal_notes']} | {r['ours_notes']} |"
        )
    return lines


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--psb", default=str(ROOT / "build" / "psb"), help="unpacked PSB (off/, labels/)")
    ap.add_argument("--categories", default=",".join(CATEGORIES), help="comma-separated")
    ap.add_argument("--ids", default="", help="only these model ids (comma-separated)")
    ap.add_argument("--limit", type=int, default=0, help="at most this many models per category")
    ap.add_argument("--repeat", type=int, default=3, help="runs per mesh and program (medians)")
    ap.add_argument("--cgal", default=str(ROOT / "build" / "cgal" / "bin" / "segtransfer_cgal_skeleton"))
    ap.add_argument("--ours", default=str(ROOT / "build" / "release" / "bin" / "segtransfer"))
    ap.add_argument("--work", default=str(ROOT / "build" / "cgal" / "compare"), help="JSON outputs")
    ap.add_argument("--out", default="", help="TSV file, one row per mesh")
    ap.add_argument("--markdown", default="", help="markdown file: summary and per-mesh table")
    ap.add_argument("--timeout", type=float, default=600.0, help="seconds per program run")
    ap.add_argument(
        "--max-load", type=float, default=0.0,
        help="before each mesh, wait (up to --max-wait s) until the 1-min load average is below this",
    )  # fmt: skip
    ap.add_argument("--max-wait", type=float, default=600.0, help="seconds to wait for --max-load")
    ap.add_argument(
        "--from-tsv", nargs="+", default=[],
        help="measure nothing: summarise these TSV files (a later file's row replaces an earlier one's)",
    )  # fmt: skip
    a = ap.parse_args()
    if a.from_tsv:
        rows = {}
        for path in a.from_tsv:
            for r in read_tsv(path):
                rows[(r["category"], r["model"])] = r
        rows = list(rows.values())
        loads = [r["load1"] for r in rows] or [0.0]
        extra = [f"1-min load average per mesh (recorded in the TSV): {min(loads):.2f}-{max(loads):.2f}"]
        return write_outputs(rows, extra, [], a.markdown)

    psb, work = Path(a.psb), Path(a.work)
    for exe in (a.cgal, a.ours):
        if not os.access(exe, os.X_OK):
            sys.exit(f"error: {exe} not found or not executable (build it first)")
    if not (psb / "off").is_dir():
        sys.exit(f"error: no PSB meshes at {psb}/off (see ../shared/psb/README.md)")
    work.mkdir(parents=True, exist_ok=True)
    only = {int(x) for x in a.ids.split(",") if x.strip()}
    load_start = os.getloadavg()
    rows, failures = [], []
    tsv = open(a.out, "w") if a.out else None
    if tsv:
        tsv.write("\t".join(COLUMNS) + "\n")
    for category in [c.strip() for c in a.categories.split(",") if c.strip()]:
        ids = [i for i in model_ids(psb, category) if not only or i in only]
        if a.limit:
            ids = ids[: a.limit]
        for mid in ids:
            mesh = psb / "off" / f"{mid}.off"
            if a.max_load > 0:
                waited = 0.0
                while os.getloadavg()[0] >= a.max_load and waited < a.max_wait:
                    time.sleep(10)
                    waited += 10
            load_before = os.getloadavg()[0]
            try:
                v, f = read_off(mesh)
                names, face_label = read_labels(psb / "labels" / category / f"{mid}_labels.txt", len(f))
                areas = triangle_areas(v, f)
                cj, cp, cn, ce = run_cgal(a.cgal, mesh, work / f"{mid}_cgal.json", a.repeat, a.timeout)
                ot, op, on, oe = run_ours(a.ours, mesh, work / f"{mid}_ours.json", a.repeat, a.timeout)
            except (RuntimeError, ValueError, OSError, subprocess.TimeoutExpired) as e:
                failures.append(f"{category} {mid}: {e}")
                print(f"{category} {mid}: FAILED {e}", file=sys.stderr, flush=True)
                continue
            cq = skeleton_quality(cp, cn, ce, v, f, category, names, face_label, areas)
            oq = skeleton_quality(op, on, oe, v, f, category, names, face_label, areas)
            r = {
                "category": category,
                "model": mid,
                "faces": len(f),
                "cgal_s": cj["median_seconds"],
                "cgal_cpu_s": cj["median_cpu_seconds"],
                "ours_stage_s": ot["stage"],
                "ours_wall_s": ot["wall"],
                "ours_cpu_s": ot["cpu"],
                "load1": max(load_before, os.getloadavg()[0]),
            }
            r["ratio"] = r["ours_stage_s"] / r["cgal_s"]
            r["ratio_wall"] = r["ours_wall_s"] / (r["cgal_s"] + cj["load_seconds"])
            r["ratio_cpu"] = r["ours_cpu_s"] / r["cgal_cpu_s"]
            for k, val in cq.items():
                r["cgal_" + k] = val
            for k, val in oq.items():
                r["ours_" + k] = val
            if not ot["deterministic"]:
                r["ours_notes"] += " (node/link counts differed between runs)"
            if len(set(zip(cj.get("run_node_counts", []), cj.get("run_terminal_counts", [])))) > 1:
                r["cgal_notes"] += " (runs: nodes {}, terminals {})".format(
                    "/".join(str(int(x)) for x in cj["run_node_counts"]),
                    "/".join(str(int(x)) for x in cj["run_terminal_counts"]),
                )
            if cq["unowned"]:
                r["cgal_notes"] += f" ({cq['unowned']} vertices without node)"
            rows.append(r)
            if tsv:
                tsv.write("\t".join(fmt(r[c]) for c in COLUMNS) + "\n")
                tsv.flush()
            print(
                f"{category} {mid}: {len(f)} faces, CGAL {r['cgal_s']:.3f} s, ours "
                f"{r['ours_stage_s']:.3f} s (process {r['ours_wall_s']:.3f}), ratio {r['ratio']:.3f}; "
                f"missing {cq['missing']}/{oq['missing']}, torso {cq['in_torso']}/{oq['in_torso']}, "
                f"terminals {cq['terminals']}/{oq['terminals']}, load {r['load1']:.2f}",
                flush=True,
            )
    if tsv:
        tsv.close()
    load_end = os.getloadavg()
    extra = [
        "load average (1, 5, 15 min) at start " + ", ".join(f"{x:.2f}" for x in load_start)
        + ", at end " + ", ".join(f"{x:.2f}" for x in load_end)
    ]  # fmt: skip
    return write_outputs(rows, extra, failures, a.markdown)


def read_tsv(path):
    rows = []
    with open(path) as f:
        head = f.readline().rstrip("\n").split("\t")
        for line in f:
            r = dict(zip(head, line.rstrip("\n").split("\t")))
            for k, val in r.items():
                if k.endswith(("_notes", "category")):
                    continue
                r[k] = float(val) if "." in val else int(val)
            rows.append(r)
    return rows


def write_outputs(rows, extra, failures, markdown):
    lines = summary_lines(rows) + extra
    if failures:
        lines.append(f"failed: {len(failures)}: " + "; ".join(failures))
    print("\n".join(lines))
    if markdown:
        md = ["## Summary", ""] + [f"- {s}" for s in lines] + ["", "## Per category", ""]
        md += per_category_lines(rows) + ["", "## Per mesh", ""]
        md += [
            "C/o = CGAL / ours. Seconds are medians of the runs; ratio = ours stage seconds / CGAL "
            "seconds. missing = extremity pieces without terminal, torso = terminals in torso/body, "
            f"inside = share of nodes inside the mesh, deep = inside and >= {DEEP:g} of the bbox "
            "diagonal from the nearest vertex; load = 1-min load average around the mesh's runs.",
            "",
        ]
        md += markdown_table(rows)
        Path(markdown).write_text("\n".join(md) + "\n")
    return 0 if not failures else 1

if __name__ == "__main__":
    sys.exit(main())
