#!/usr/bin/env python3
"""Writes the bad-input corpus: native/tests/corpus/files/* and native/tests/corpus/manifest.json.

Every entry is a hostile mesh or label file (or a mesh plus labels) with the outcome it must
have everywhere (C++ intake + transfer, the CLI, the Python module, the Blender operator):
``"expect": "error"`` with the error kind and a regex of the message naming the problem, or
``"expect": "ok"`` with the warning codes the mesh intake and the transfer must report.

Deterministic, standard library only (Blender's Python can import it too). The corpus is not
committed: it is generated at test time into build/ (CMake writes <build>/corpus for the C++
tests, the Python and Blender tests call ensure(), which writes build/corpus). Every mesh and
label file in it is made here from the project's own generated blobs; nothing comes from the
benchmark.

    python3 tools/make_corpus.py                 # write build/corpus
    python3 tools/make_corpus.py --out DIR       # write it elsewhere
    python3 tools/make_corpus.py --check         # exit 1 if build/corpus is not current
"""

from __future__ import annotations

import argparse
import json
import math
import random
import struct
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CORPUS = ROOT / "build" / "corpus"

# --------------------------------------------------------------------------------------------
# Geometry (polygon soups: positions, list of polygons)


def blob(rings=12, segments=16, scale=1.0, offset=(0.0, 0.0, 0.0), rotate=0.0):
    """A lumpy asymmetric closed UV sphere: quads, triangle fans at the poles (like the Python
    tests' blob), optionally rotated about z by `rotate` radians."""
    pts = [(0.0, 0.0, 1.0)]
    for i in range(1, rings):
        t = math.pi * i / rings
        for j in range(segments):
            p = 2 * math.pi * j / segments
            pts.append((math.sin(t) * math.cos(p), math.sin(t) * math.sin(p), math.cos(t)))
    pts.append((0.0, 0.0, -1.0))
    out = []
    c, s = math.cos(rotate), math.sin(rotate)
    for x, y, z in pts:
        r = 1.0 + 0.45 * max(x, 0.0) ** 2 + 0.15 * y + 0.1 * z ** 3
        x, y, z = x * r * 1.6, y * r * 1.0, z * r * 0.8
        x, y = c * x - s * y, s * x + c * y
        out.append((x * scale + offset[0], y * scale + offset[1], z * scale + offset[2]))

    def ring(i, j):
        return 1 + (i - 1) * segments + (j % segments)

    south = len(pts) - 1
    faces = [[0, ring(1, j), ring(1, j + 1)] for j in range(segments)]
    for i in range(1, rings - 1):
        for j in range(segments):
            faces.append([ring(i, j), ring(i + 1, j), ring(i + 1, j + 1), ring(i, j + 1)])
    faces += [[ring(rings - 1, j), south, ring(rings - 1, j + 1)] for j in range(segments)]
    return out, faces


def centroid(pts, face):
    return tuple(sum(pts[v][k] for v in face) / len(face) for k in range(3))


# The mesh intake's warning codes (mesh/intake.cpp): a property of the input, whatever the method.
INTAKE_CODES = {"open_mesh", "several_components", "isolated_vertices", "inconsistent_orientation",
                "non_manifold_edge", "non_manifold_vertex", "zero_area_face_dropped",
                "polygon_not_simple"}

ANCHORS = [(1.6, 0.0, 0.0), (-1.0, 0.8, 0.0), (-1.0, -0.8, 0.3), (0.0, 0.0, 1.2)]
NAMES = ["nose", "left", "right", "top"]


def anchor_labels(pts, faces):
    out = []
    for f in faces:
        c = centroid(pts, f)
        d = [sum((c[k] - a[k]) ** 2 for k in range(3)) for a in ANCHORS]
        out.append(d.index(min(d)))
    return out


def tetrahedron(offset=(0, 0, 0), size=1.0):
    p = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
    p = [tuple(size * a + o for a, o in zip(q, offset)) for q in p]
    return p, [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]


def merge(*soups):
    pts, faces = [], []
    for p, f in soups:
        base = len(pts)
        pts += p
        faces += [[base + v for v in face] for face in f]
    return pts, faces


def torus(nu=24, nv=12, r1=1.0, r2=0.35):
    pts = []
    for i in range(nu):
        u = 2 * math.pi * i / nu
        for j in range(nv):
            v = 2 * math.pi * j / nv
            pts.append(((r1 + r2 * math.cos(v)) * math.cos(u), (r1 + r2 * math.cos(v)) * math.sin(u),
                        r2 * math.sin(v)))
    faces = []
    for i in range(nu):
        for j in range(nv):
            a, b = i * nv + j, ((i + 1) % nu) * nv + j
            c, d = ((i + 1) % nu) * nv + (j + 1) % nv, i * nv + (j + 1) % nv
            faces.append([a, b, c, d])
    return pts, faces


def star_prism(sides=50, r_out=1.0, r_in=0.45, height=0.6):
    """A closed prism whose two caps are one non-convex star polygon each (`sides` corners)."""
    ring = []
    for k in range(sides):
        a = 2 * math.pi * k / sides
        r = r_out if k % 2 == 0 else r_in
        ring.append((r * math.cos(a), r * math.sin(a)))
    pts = [(x, y, 0.0) for x, y in ring] + [(x, y, height) for x, y in ring]
    bottom = list(range(sides - 1, -1, -1))
    top = [sides + k for k in range(sides)]
    sides_q = [[k, (k + 1) % sides, sides + (k + 1) % sides, sides + k] for k in range(sides)]
    return pts, [bottom, top] + sides_q


def grid(n, z=0.0):
    pts = [(i / n, j / n, z) for j in range(n + 1) for i in range(n + 1)]
    faces = []
    for j in range(n):
        for i in range(n):
            a = j * (n + 1) + i
            faces += [[a, a + 1, a + n + 2], [a, a + n + 2, a + n + 1]]
    return pts, faces


# --------------------------------------------------------------------------------------------
# Writers


def fmt(x):
    x = float(x)
    if math.isnan(x):
        return "nan"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return repr(x)


def off_text(pts, faces):
    lines = ["OFF", f"{len(pts)} {len(faces)} 0"]
    lines += [" ".join(fmt(c) for c in p) for p in pts]
    lines += [" ".join(str(v) for v in [len(f)] + list(f)) for f in faces]
    return "\n".join(lines) + "\n"


def obj_text(pts, faces):
    lines = [f"v {' '.join(fmt(c) for c in p)}" for p in pts]
    lines += ["f " + " ".join(str(v + 1) for v in f) for f in faces]
    return "\n".join(lines) + "\n"


def ply_binary(pts, faces, vertex_count=None, face_count=None, cut=None):
    head = ("ply\nformat binary_little_endian 1.0\n"
            f"element vertex {len(pts) if vertex_count is None else vertex_count}\n"
            "property float x\nproperty float y\nproperty float z\n"
            f"element face {len(faces) if face_count is None else face_count}\n"
            "property list uchar int vertex_indices\nend_header\n").encode()
    body = b"".join(struct.pack("<3f", *p) for p in pts)
    body += b"".join(struct.pack("<B", len(f)) + struct.pack(f"<{len(f)}i", *f) for f in faces)
    data = head + body
    return data if cut is None else data[:cut]


def seg_text(labels):
    return "".join(f"{v}\n" for v in labels)


def labels_txt(labels, names):
    out = []
    for k, name in enumerate(names):
        faces = [str(i + 1) for i, v in enumerate(labels) if v == k]
        if faces:
            out += [name, " ".join(faces)]
    return "\n".join(out) + "\n"


# --------------------------------------------------------------------------------------------
# The corpus


def build():
    """Returns (files: name -> bytes, manifest dict)."""
    files: dict[str, bytes] = {}
    entries: list[dict] = []

    def put(name, data):
        files[name] = data.encode("utf-8") if isinstance(data, str) else data
        return "files/" + name

    def entry(name, what, expect, *, role="target", mesh=None, labels=None, options=None,
              kind=None, message=None, warnings=(), blender="object", slow=False, module=None,
              blender_expect=None):
        e = {"name": name, "what": what, "role": role}
        if mesh:
            e["mesh"] = mesh
        if labels:
            e["labels"] = labels
        if options:
            e["options"] = options
        e["expect"] = expect
        if expect == "error":
            e["error_kind"] = kind
            e["message"] = message
        else:
            e["warnings"] = sorted(warnings)
        e["blender"] = blender
        if slow:
            e["slow"] = True
        if module:
            e["module"] = module  # a different outcome through the Python module (a finding)
        if blender_expect:
            e["blender_expect"] = blender_expect  # a different outcome in Blender (float32)
        entries.append(e)

    # the well-formed source and target every entry is paired with
    src_pts, src_faces = blob()
    src_labels = anchor_labels(src_pts, src_faces)
    put("base_source.off", off_text(src_pts, src_faces))
    put("base_source_labels.txt", labels_txt(src_labels, NAMES))
    tgt = blob(14, 20, scale=2.5, offset=(3.0, -1.0, 0.5), rotate=0.4)
    put("base_target.off", off_text(*tgt))

    rnd = random.Random(14)

    # ---- geometry: hostile targets, built from valid data then broken
    entry("empty_mesh", "OFF with no vertices and no faces", "error",
          mesh=put("empty_mesh.off", "OFF\n0 0 0\n"), kind="input", message=r"no faces",
          blender="skip")
    entry("one_face", "a single triangle", "ok",
          mesh=put("one_face.off", off_text([(0, 0, 0), (1, 0, 0), (0, 1, 0)], [[0, 1, 2]])),
          warnings=["open_mesh"])
    p, f = blob()
    q = list(p)
    q[7] = (q[7][0], float("nan"), q[7][2])
    entry("nan_coordinate", "a NaN y coordinate at vertex 7", "error",
          mesh=put("nan_coordinate.off", off_text(q, f)), kind="input",
          message=r"vertex 7 has a non-finite coordinate \(nan in y\)")
    q = list(p)
    q[3] = (float("inf"), q[3][1], q[3][2])
    entry("inf_coordinate", "an infinite x coordinate at vertex 3 (OBJ)", "error",
          mesh=put("inf_coordinate.obj", obj_text(q, f)), kind="input",
          message=r"vertex 3 has a non-finite coordinate \(inf in x\)", blender="arrays")
    q = list(p)
    q[0] = (q[0][0], q[0][1], float("-inf"))
    entry("neg_inf_coordinate", "-inf in z at vertex 0", "error",
          mesh=put("neg_inf_coordinate.off", off_text(q, f)), kind="input",
          message=r"vertex 0 has a non-finite coordinate \(-inf in z\)")
    entry("scale_1e-12", "the target blob scaled to 1e-12 units", "ok",
          mesh=put("scale_1e-12.off", off_text(*blob(14, 20, scale=1e-12, rotate=0.4))))
    entry("scale_1e12", "the target blob scaled to 1e12 units, far from the origin", "ok",
          mesh=put("scale_1e12.off", off_text(*blob(14, 20, scale=1e12, offset=(5e12, 0, 0),
                                                      rotate=0.4))))
    g = [list(x) for x in f]
    g[5][1] = 9999
    entry("index_out_of_range", "face 5 names vertex 9999", "error",
          mesh=put("index_out_of_range.off", off_text(p, g)), kind="io",
          message=r"face 5 has vertex index 9999 out of range \((file|mesh) has 178 vertices\)",
          blender="arrays")
    g = [list(x) for x in f]
    g[20][2] = -3
    entry("index_negative", "face 20 names vertex -3 (OFF)", "error",
          mesh=put("index_negative.off", off_text(p, g)), kind="io",
          message=r"index_negative\.off line \d+: .*-3", blender="file")
    g = [list(x) for x in f]
    g[30] = [g[30][0], g[30][1], g[30][1], g[30][3]]
    entry("repeated_index", "face 30 repeats a vertex", "error",
          mesh=put("repeated_index.off", off_text(p, g)), kind="input",
          message=r"face 30 repeats vertex \d+", blender="arrays")
    g = [list(x) for x in f]
    g[2] = [0, 1]
    entry("two_corner_face", "face 2 has 2 corners", "error",
          mesh=put("two_corner_face.off", off_text(p, g)), kind="io",
          message=r"face 2 has 2 corners \(needs at least 3\)", blender="arrays")
    # zero area: a vertex moved onto its neighbour's position makes the fan triangles degenerate
    zp = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (0.5, 0.0, 0.0)]
    zf = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3], [0, 4, 1]]
    entry("zero_area_face", "face 4 is three collinear points", "error",
          mesh=put("zero_area_face.off", off_text(zp, zf)), kind="input",
          message=r"face 4 has zero area")
    entry("zero_area_face_dropped", "the same with intake.drop_zero_area", "ok",
          mesh=put("zero_area_face_dropped.off", off_text(zp, zf)),
          options={"intake": {"drop_zero_area": True}},
          warnings=["zero_area_face_dropped", "isolated_vertices"])  # vertex 4 is then unused
    # needles: split every triangle of a closed tetrahedron-ish blob at a point very near an edge
    p2, f2 = blob(14, 20, scale=2.0, rotate=0.4)
    needle_faces, needle_pts = [], list(p2)
    for face in f2:
        if len(face) == 4:
            a, b, c, d = face
            # a quad as two needle triangles plus a normal one: a new vertex 1e-7 off edge a-b
            pa, pb = p2[a], p2[b]
            m = tuple(pa[k] + 0.5 * (pb[k] - pa[k]) for k in range(3))
            cc = centroid(p2, face)
            m = tuple(m[k] + 1e-7 * (cc[k] - m[k]) for k in range(3))
            needle_pts.append(m)
            n = len(needle_pts) - 1
            needle_faces += [[a, n, d], [n, b, c], [n, c, d]]
            # the sliver a-b-n closes the gap left on edge a-b
            needle_faces.append([a, b, n])
        else:
            needle_faces.append(face)
    entry("needle_triangles", "each quad split with a sliver of aspect ratio ~1e7", "ok",
          mesh=put("needle_triangles.off", off_text(needle_pts, needle_faces)),
          # Blender stores float32 coordinates: the 1e-7 offset is lost, the sliver is flat
          blender_expect={"expect": "error", "error_kind": "input",
                          "message": r"face \d+ has zero area"})
    # duplicated vertices: every face gets its own copies (a triangle soup), and unused copies
    dp, df = [], []
    for face in f[:60]:
        base = len(dp)
        dp += [p[v] for v in face]
        df.append(list(range(base, base + len(face))))
    entry("duplicated_vertices_soup", "60 faces, each with its own vertex copies", "ok",
          mesh=put("duplicated_vertices_soup.off", off_text(dp, df)),
          warnings=["open_mesh", "several_components"])
    entry("isolated_vertices", "the target plus 50 vertices used by no face", "ok",
          mesh=put("isolated_vertices.off",
                   off_text(tgt[0] + [(rnd.random(), rnd.random(), rnd.random())
                                      for _ in range(50)], tgt[1])),
          warnings=["isolated_vertices"])
    nme_p = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1)]
    nme_f = [[0, 1, 2], [1, 0, 3], [0, 1, 4]]
    entry("non_manifold_edge", "edge (0, 1) shared by 3 faces", "error",
          mesh=put("non_manifold_edge.off", off_text(nme_p, nme_f)), kind="input",
          message=r"edge \(0, 1\) is shared by 3 faces \(non-manifold\): faces 0, 1, 2")
    entry("non_manifold_edge_allowed", "the same with intake.allow_non_manifold", "ok",
          mesh=put("non_manifold_edge_allowed.off", off_text(nme_p, nme_f)),
          options={"intake": {"allow_non_manifold": True}},
          warnings=["non_manifold_edge", "non_manifold_vertex", "open_mesh"])
    nmv_p = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (-1, 0, 0), (0, -1, 0)]
    nmv_f = [[0, 1, 2], [0, 3, 4]]
    entry("non_manifold_vertex", "two triangles touching only at vertex 0 (a bowtie)", "error",
          mesh=put("non_manifold_vertex.off", off_text(nmv_p, nmv_f)), kind="input",
          message=r"vertex 0 is non-manifold \(its faces form 2 separate fans\)")
    tp, tf = tetrahedron()
    tp2, tf2 = tetrahedron(offset=(1, 1, 1))
    bow = merge((tp, tf), (tp2, tf2))  # vertex 3 of the first is not shared; make one shared
    bow_p = bow[0][:4] + bow[0][5:]
    bow_f = [[v if v < 4 else (0 if v == 4 else v - 1) for v in face] for face in bow[1]]
    bow_p[0] = (0.0, 0.0, 0.0)
    entry("non_manifold_vertex_allowed", "two tetrahedra sharing one vertex, allowed", "ok",
          mesh=put("non_manifold_vertex_allowed.off", off_text(bow_p, bow_f)),
          options={"intake": {"allow_non_manifold": True}}, warnings=["non_manifold_vertex"])
    ff = [list(reversed(x)) if i % 3 == 0 else list(x) for i, x in enumerate(tgt[1])]
    entry("flipped_faces", "every third face of the target flipped", "ok",
          mesh=put("flipped_faces.off", off_text(tgt[0], ff)),
          warnings=["inconsistent_orientation"])
    entry("all_faces_inward", "the target with every face flipped (consistently inward)", "ok",
          mesh=put("all_faces_inward.off", off_text(tgt[0], [list(reversed(x)) for x in tgt[1]])))
    hole = [x for x in tgt[1] if centroid(tgt[0], x)[2] < 0.5 + 0.3]
    entry("large_hole", "the target with its top half removed", "ok",
          mesh=put("large_hole.off", off_text(tgt[0], hole)),
          warnings=["open_mesh", "isolated_vertices"])
    entry("two_components", "two blobs side by side", "ok",
          mesh=put("two_components.off",
                   off_text(*merge(blob(8, 10), blob(8, 10, scale=0.5, offset=(4, 0, 0))))),
          warnings=["several_components"])
    many = merge(*[tetrahedron(offset=(i % 25 * 2.0, i // 25 * 2.0, (i * 7 % 5) * 0.3), size=0.8)
                   for i in range(500)])
    entry("components_500", "500 separate tetrahedra", "ok",
          mesh=put("components_500.off", off_text(*many)), warnings=["several_components"])
    cloud = [(rnd.uniform(-1, 1), rnd.uniform(-1, 1), rnd.uniform(-1, 1)) for _ in range(200)]
    entry("point_cloud_off", "200 vertices, no faces (OFF)", "error",
          mesh=put("point_cloud.off", off_text(cloud, [])), kind="input", message=r"no faces",
          blender="skip")
    entry("point_cloud_ply", "200 vertices, no faces (binary PLY)", "error",
          mesh=put("point_cloud.ply", ply_binary(cloud, [])), kind="input", message=r"no faces",
          blender="skip")
    entry("point_cloud_obj", "200 `v` lines, no faces (OBJ)", "error",
          mesh=put("point_cloud.obj", obj_text(cloud, [])), kind="input", message=r"no faces",
          blender="skip")
    entry("ngon_50_nonconvex", "a prism capped by two non-convex 50-gons", "ok",
          mesh=put("ngon_50_nonconvex.off", off_text(*star_prism(50))))
    entry("ngon_50_nonconvex_obj", "the same prism as OBJ", "ok",
          mesh=put("ngon_50_nonconvex.obj", obj_text(*star_prism(50))), blender="skip")
    # a pentagram: one self-intersecting polygon
    pent = [(math.cos(2 * math.pi * k * 2 / 5), math.sin(2 * math.pi * k * 2 / 5), 0.0)
            for k in range(5)]
    # found by this corpus: ear clipping finds ears on a pentagram, so its overlapping
    # triangles passed without polygon_not_simple; the edges are now checked for crossings
    entry("self_intersecting_polygon", "one pentagram face (crosses itself)", "ok",
          mesh=put("self_intersecting_polygon.off", off_text(pent, [[0, 1, 2, 3, 4]])),
          warnings=["open_mesh", "polygon_not_simple"])
    # a bowtie quad: neither diagonal splits it into two triangles facing its normal
    bowtie = [(0.0, 0.0, 0.0), (3.0, 0.0, 0.0), (0.0, 1.0, 0.0), (2.0, 1.5, 0.0)]
    entry("self_intersecting_quad", "one bowtie quad (two opposite edges cross)", "ok",
          mesh=put("self_intersecting_quad.off", off_text(bowtie, [[0, 1, 2, 3]])),
          warnings=["open_mesh", "polygon_not_simple"])
    entry("self_intersecting_mesh", "two interpenetrating blobs (surfaces cross)", "ok",
          mesh=put("self_intersecting_mesh.off",
                   off_text(*merge(blob(10, 14), blob(10, 14, offset=(0.8, 0.3, 0.2), rotate=1.0)))),
          warnings=["several_components"])
    entry("different_kind_torus", "a torus target for a blob source", "ok",
          mesh=put("different_kind_torus.off", off_text(*torus())))
    entry("different_kind_flat_grid", "a flat open grid target for a closed source", "ok",
          mesh=put("different_kind_flat_grid.off", off_text(*grid(12))), warnings=["open_mesh"])
    entry("one_million_faces", "a 1M-triangle target (generated by the test, not committed)",
          "ok", mesh="generate:grid:708", warnings=["open_mesh"], blender="skip", slow=True)

    # ---- labels: hostile source labels on the base source
    n = len(src_faces)
    entry("labels_too_short", ".seg with one line too few", "error", role="source",
          labels=put("labels_too_short.seg", seg_text(src_labels[:-1])), kind="io",
          message=r"labels_too_short\.seg: .*%d" % (n - 1), blender="module")
    entry("labels_too_long", ".seg with one line too many", "error", role="source",
          labels=put("labels_too_long.seg", seg_text(src_labels + [0])), kind="io",
          message=r"labels_too_long\.seg: has more lines than the mesh has faces", blender="module")
    entry("labels_empty_seg", "an empty .seg", "error", role="source",
          labels=put("labels_empty.seg", ""), kind="io", message=r"labels_empty\.seg: .*0",
          blender="module")
    entry("labels_all_one", "every face label 0", "ok", role="source",
          labels=put("labels_all_one.seg", seg_text([0] * n)))
    entry("labels_every_face_own", "every face its own label", "ok", role="source",
          labels=put("labels_every_face_own.seg", seg_text(list(range(n)))))
    fp, ff2 = blob(32, 48)
    entry("labels_1000", "1,000 named parts on a 1,536-face source", "ok", role="source",
          mesh=put("fine_source.off", off_text(fp, ff2)),
          labels=put("labels_1000_labels.txt",
                     labels_txt([i % 1000 for i in range(len(ff2))],
                                [f"part {k:04d}" for k in range(1000)])))
    stripes = [0 if (i // 3) % 2 == 0 else (1 + (i % 2)) for i in range(n)]
    entry("labels_many_regions", "label 0 on every other run of 3 faces (dozens of regions)",
          "ok", role="source", labels=put("labels_many_regions.seg", seg_text(stripes)))
    entry("labels_names_unicode", "part names with spaces, unicode and punctuation", "ok",
          role="source",
          labels=put("labels_names_unicode_labels.txt",
                     labels_txt(src_labels, ["left arm", "Kopf ä", "頭 head", "tail/end (1)"])))
    entry("labels_names_blender", "part names of Blender's own attributes", "ok", role="source",
          labels=put("labels_names_blender_labels.txt",
                     labels_txt(src_labels, ["position", "sharp_face", "material_index",
                                             ".select_poly"])))
    entry("labels_all_unassigned", "every face -1", "error", role="source",
          labels=put("labels_all_unassigned.seg", seg_text([-1] * n)), kind="input",
          message=r"the source has no labelled faces")
    # found by this corpus: the report looped up to the largest value (a hang), and
    # write_labels_txt allocated a list per value; sparse values are now fine (the Python
    # module too: it capped values at 1e9, now at INT32_MAX like the .seg reader)
    entry("labels_huge_value", "one face with segment 2000000000 (sparse values)", "ok",
          role="source",
          labels=put("labels_huge_value.seg", seg_text(src_labels[:-1] + [2000000000])),
          blender="module")
    entry("labels_negative", "segment -5", "error", role="source",
          labels=put("labels_negative.seg", seg_text([-5] + src_labels[1:])), kind="io",
          message=r"labels_negative\.seg line 1: segment -5 is out of range", blender="module")
    entry("labels_not_integer", "segment 1.5", "error", role="source",
          labels=put("labels_not_integer.seg", seg_text(src_labels[:4]) + "1.5\n"
                     + seg_text(src_labels[5:])), kind="io",
          message=r"labels_not_integer\.seg line 5: segment '1\.5' is not an integer",
          blender="module")
    entry("labels_garbage_seg", "random bytes named .seg", "error", role="source",
          labels=put("labels_garbage.seg", bytes(rnd.randrange(256) for _ in range(400))),
          kind="io", message=r"labels_garbage\.seg: .*binary", blender="module")
    entry("labels_txt_face_out_of_range", "_labels.txt naming face 99999", "error",
          role="source", labels=put("labels_range_labels.txt", "head\n1 2 99999\n"), kind="io",
          message=r"labels_range_labels\.txt line 2: face 99999 out of range", blender="module")
    entry("labels_txt_face_twice", "_labels.txt listing face 3 in two parts", "error",
          role="source", labels=put("labels_twice_labels.txt", "head\n1 2 3\nbody\n3 4\n"),
          kind="io", message=r"labels_twice_labels\.txt line 4: face 3", blender="module")
    # found by this corpus: it was read as an empty last part, so a truncated file passed
    entry("labels_txt_truncated", "_labels.txt ending after a part name (no face line)", "error",
          role="source",
          labels=put("labels_truncated_labels.txt",
                     labels_txt(src_labels, NAMES).rsplit("\n", 2)[0] + "\n"),
          kind="io", message=r"labels_truncated_labels\.txt line 7: the file ends after part "
                             r"name 'top' without its line of face numbers", blender="module")
    # an empty part written out in full (a blank faces line) is not a truncation
    entry("labels_txt_empty_part", "_labels.txt whose last part has an empty faces line", "ok",
          role="source",
          labels=put("labels_empty_part_labels.txt",
                     labels_txt(src_labels, NAMES[:3]) + "top\n\n"),
          blender="module")
    entry("labels_txt_garbage", "binary bytes named _labels.txt", "error", role="source",
          labels=put("labels_garbage_labels.txt", b"\x00\x01\x02head\xff\xfe\n1 2\n"),
          kind="io", message=r"labels_garbage_labels\.txt: .*binary", blender="module")

    # ---- files: truncated, garbage, binary under a mesh extension
    text = off_text(*tgt)
    entry("off_truncated", "OFF cut in the middle of the vertex block", "error",
          mesh=put("truncated.off", text[: len(text) // 4]), kind="io",
          message=r"truncated\.off( line \d+)?: (file ends after \d+ of|expected 3 coordinates)", blender="file")
    entry("off_huge_counts", "OFF header claiming 2e9 vertices and faces", "error",
          mesh=put("huge_counts.off", "OFF\n2000000000 2000000000 0\n0 0 0\n"), kind="io",
          message=r"huge_counts\.off line 2: header says 2000000000 vertices.*more than segtransfer reads", blender="file")
    entry("off_garbage", "English text named .off", "error",
          mesh=put("garbage.off", "this is not a mesh\nreally not\n"), kind="io",
          message=r"garbage\.off line 1", blender="file")
    entry("off_empty_file", "a zero-byte .off", "error", mesh=put("empty_file.off", ""),
          kind="io", message=r"empty_file\.off: .*(empty|ends)", blender="file")
    entry("off_face_size_huge", "an OFF face claiming 1e9 corners", "error",
          mesh=put("face_size_huge.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n1000000000 0 1 2\n"),
          kind="io", message=r"face_size_huge\.off line 6", blender="file")
    otext = obj_text(*tgt)
    entry("obj_truncated", "OBJ cut inside a face line", "error",
          mesh=put("truncated.obj", otext[: otext.rfind("f ") + 5].rstrip() + "/"),
          kind="io", message=r"truncated\.obj line \d+", blender="file")
    entry("obj_index_zero", "OBJ face with index 0", "error",
          mesh=put("index_zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"), kind="io",
          message=r"index_zero\.obj line 4", blender="file")
    entry("obj_relative_out_of_range", "OBJ face with index -9 among 3 vertices", "error",
          mesh=put("relative_range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -9\n"),
          kind="io", message=r"relative_range\.obj line 4", blender="file")
    entry("obj_garbage", "text that is not OBJ", "error",
          mesh=put("garbage.obj", "hello world\nthis is text\n"), kind="io",
          message=r"garbage\.obj.*OBJ", blender="file")
    entry("ply_truncated_binary", "binary PLY cut in the face data", "error",
          mesh=put("truncated.ply", ply_binary(*tgt, cut=len(ply_binary(*tgt)) - 37)), kind="io",
          message=r"truncated\.ply: binary data ends early", blender="file")
    entry("ply_huge_count", "binary PLY header claiming 4e9 vertices", "error",
          mesh=put("huge_count.ply", ply_binary(tgt[0][:5], [], vertex_count=4000000000)),
          kind="io", message=r"huge_count\.ply", blender="file")
    junk = ply_binary(*tgt).replace(b"element face", b"element junk 999999999999999999\nelement face", 1)
    entry("ply_empty_element_huge_count",
          "binary PLY with an extra property-less element of count 1e18 (fuzz_ply timeout)", "ok",
          mesh=put("empty_element_huge_count.ply", junk), blender="file")
    # found by fuzz_ply: a list count read as a double was cast to an integer before its range
    # was checked (undefined behaviour for 3e22; UBSan)
    ascii_ply = ("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                 "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                 "end_header\n0 0 0\n1 0 0\n0 1 0\n3e22 0 1 2\n")
    entry("ply_list_count_huge", "ASCII PLY face with list count 3e22 (fuzz_ply)", "error",
          mesh=put("list_count_huge.ply", ascii_ply), kind="io",
          message=r"list_count_huge\.ply line 13: list count '3e22' is not valid here",
          blender="file")
    entry("ply_garbage_header", "a PLY whose header never ends", "error",
          mesh=put("garbage.ply", b"ply\nformat ascii 1.0\nelement vertex 3\n" + b"x" * 300),
          kind="io", message=r"garbage\.ply", blender="file")
    blob_bytes = bytes(rnd.randrange(256) for _ in range(2048))
    entry("binary_as_off", "2 kB of random bytes named .off", "error",
          mesh=put("binary.off", blob_bytes), kind="io", message=r"binary\.off", blender="file")
    entry("binary_as_obj", "2 kB of random bytes named .obj", "error",
          mesh=put("binary.obj", blob_bytes), kind="io",
          message=r"binary\.obj: not a text OBJ file \(binary byte", blender="file")
    entry("binary_as_ply", "2 kB of random bytes named .ply", "error",
          mesh=put("binary.ply", blob_bytes), kind="io", message=r"binary\.ply", blender="file")
    entry("unknown_extension", "a good mesh named .stl", "error",
          mesh=put("unknown_extension.stl", text), kind="io", message=r"unknown_extension\.stl",
          blender="file")

    # ---- the skeleton method (analysis, curve skeleton, correspondence: thesis ch. 3-5) on
    # every accepted hostile mesh and label set above. The intake's warnings are the input's
    # and exact; the method's own (msp_open_contour, skeleton_part_missing, ...) depend on its
    # tuning, so they may come on top ("method_warnings": "any"). In Blender a few run (the
    # rest are the same native path as the module's).
    # The entries above name the `nearest` method, whose warnings are exact; the product's
    # default, `auto`, runs nearest and skeleton on every target, so each accepted entry runs
    # with it too (method warnings may come on top, as for the skeleton method).
    in_blender = {"one_face", "large_hole", "different_kind_torus", "labels_all_one"}
    accepted = [e for e in entries if e["expect"] == "ok" and not e.get("slow")]
    for e in entries:
        if "method" not in e.get("options", {}):
            e["options"] = {**e.get("options", {}), "method": "nearest"}
    for method in ("skeleton", "auto"):
        for base in accepted:
            e = json.loads(json.dumps(base))
            e["name"] = base["name"] + "_" + method
            e["what"] = base["what"] + f" ({method} method)"
            e["options"] = {**base.get("options", {}), "method": method}
            e["warnings"] = sorted(set(base["warnings"]) & INTAKE_CODES)
            e["method_warnings"] = "any"
            if e["blender"] == "object" and (base["name"] not in in_blender or method == "auto"):
                e["blender"] = "skip"
            entries.append(e)
    entry("skeleton_base", "the base source and target (skeleton method)", "ok", role="source",
          labels="files/base_source_labels.txt", options={"method": "skeleton"})
    entries[-1]["method_warnings"] = "any"

    manifest = {
        "about": "Bad-input corpus (issue 14). Generated by tools/make_corpus.py; do not edit by "
                 "hand. role=target: `mesh` is a target of base_source; role=source: `mesh` "
                 "(default base_source.off) with `labels` is the source, onto base_target.off. "
                 "expect=error: error_kind io|input and a regex `message`; expect=ok: the "
                 "warning codes of intake + transfer (method_warnings=any: codes of the "
                 "method's own stages may come on top). options: per entry (method, "
                 "intake...). blender: object (build the mesh in "
                 "Blender, run the operator), arrays (Blender cannot hold the mesh; the module "
                 "is called on the arrays inside Blender), module (read the file with the "
                 "module inside Blender), file (a file-level problem: read inside Blender), "
                 "skip (nothing to build: no faces / too large / same as another entry).",
        "source": {"mesh": "files/base_source.off", "labels": "files/base_source_labels.txt",
                   "names": NAMES},
        "target": {"mesh": "files/base_target.off"},
        "entries": entries,
    }
    return files, manifest


def read_raw(path):
    """(positions, polygons) of an OFF or OBJ file written by this script, read leniently: NaN,
    inf, bad and repeated indices are kept as they are (for building the same data in Blender
    or as arrays, where the strict readers would refuse the file)."""
    text = Path(path).read_text()
    pts, faces = [], []
    if str(path).lower().endswith(".obj"):
        for line in text.splitlines():
            t = line.split()
            if t and t[0] == "v":
                pts.append(tuple(float(x) for x in t[1:4]))
            elif t and t[0] == "f":
                faces.append([int(x.split("/")[0]) - 1 for x in t[1:]])
        return pts, faces
    tokens = text.split()
    nv, nf = int(tokens[1]), int(tokens[2])
    at = 4
    for _ in range(nv):
        pts.append(tuple(float(x) for x in tokens[at:at + 3]))
        at += 3
    for _ in range(nf):
        n = int(tokens[at])
        faces.append([int(x) for x in tokens[at + 1:at + 1 + n]])
        at += 1 + n
    return pts, faces


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="only compare with the committed files")
    ap.add_argument("--out", type=Path, default=CORPUS)
    args = ap.parse_args(argv)
    files, manifest = build()
    text = json.dumps(manifest, indent=1, ensure_ascii=False) + "\n"
    wanted = {("files/" + k): v for k, v in files.items()}
    wanted["manifest.json"] = text.encode("utf-8")
    if args.check:
        stale = [k for k, v in wanted.items()
                 if not (args.out / k).is_file() or (args.out / k).read_bytes() != v]
        extra = [str(p.relative_to(args.out)) for p in (args.out / "files").glob("*")
                 if "files/" + p.name not in wanted]
        if (args.out / "manifest.json").is_file():  # a missing corpus is simply not written yet
            for k in stale + extra:
                print(f"corpus out of date: {k}", file=sys.stderr)
        return 1 if stale or extra else 0
    (args.out / "files").mkdir(parents=True, exist_ok=True)
    for p in (args.out / "files").glob("*"):
        if "files/" + p.name not in wanted:
            p.unlink()
    for k, v in wanted.items():
        (args.out / k).write_bytes(v)
    print(f"{len(manifest['entries'])} entries, {len(files)} files in {args.out}")
    return 0


def ensure(out: Path = CORPUS) -> Path:
    """Writes the corpus to `out` unless it is already current; returns `out`."""
    if main(["--check", "--out", str(out)]) != 0:
        main(["--out", str(out)])
    return out


if __name__ == "__main__":
    sys.exit(main())
