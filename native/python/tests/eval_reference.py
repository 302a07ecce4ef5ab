"""Independent NumPy/SciPy implementation of the Chen et al. 2009 segmentation metrics.

Written from the definitions in docs/stages/eval.md (which follow the benchmark's segEval),
to check `segtransfer eval`; it shares no code with the C++ implementation.

All labellings are per face (triangle) of a triangle mesh. A segment is a connected region
(faces sharing an edge) of equal label.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy import sparse
from scipy.sparse import csgraph

# ---------------------------------------------------------------------------------------------
# Files


def read_off(path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """Vertices (n, 3) and triangles (m, 3) of a triangle OFF file."""
    tokens = Path(path).read_text().split()
    if not tokens or tokens[0] != "OFF":
        raise ValueError(f"{path}: not an OFF file")
    nv, nf = int(tokens[1]), int(tokens[2])
    at = 4
    verts = np.array(tokens[at : at + 3 * nv], dtype=float).reshape(nv, 3)
    at += 3 * nv
    faces = np.array(tokens[at : at + 4 * nf], dtype=np.int64).reshape(nf, 4)
    if np.any(faces[:, 0] != 3):
        raise ValueError(f"{path}: only triangles are supported here")
    return verts, faces[:, 1:]


def read_seg(path: str | Path) -> np.ndarray:
    return np.array(Path(path).read_text().split(), dtype=np.int64)


def read_labels_txt(path: str | Path, n_faces: int) -> tuple[np.ndarray, list[str]]:
    """Per-face label index (-1 = unlabelled) and the part names, by first appearance."""
    lines = [ln.strip() for ln in Path(path).read_text().splitlines() if ln.strip()]
    ids = np.full(n_faces, -1, dtype=np.int64)
    names: list[str] = []
    for name, indices in zip(lines[0::2], lines[1::2]):
        if name not in names:
            names.append(name)
        ids[np.array(indices.split(), dtype=np.int64) - 1] = names.index(name)
    return ids, names


# ---------------------------------------------------------------------------------------------
# Mesh quantities


def face_areas(verts: np.ndarray, faces: np.ndarray) -> np.ndarray:
    a, b, c = (verts[faces[:, k]] for k in range(3))
    return 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)


def edges_with_faces(faces: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unique undirected edges (e, 2) and, per triangle side, (edge index, face) pairs."""
    sides = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    sides.sort(axis=1)
    owner = np.tile(np.arange(len(faces)), 3)
    edges, edge_of_side = np.unique(sides, axis=0, return_inverse=True)
    return edges, np.stack([edge_of_side.ravel(), owner], axis=1)


def adjacent_face_pairs(faces: np.ndarray) -> np.ndarray:
    """Pairs (f, g) of faces sharing an edge (each edge's faces paired with its first)."""
    _, side = edges_with_faces(faces)
    order = np.lexsort((side[:, 1], side[:, 0]))
    e, f = side[order, 0], side[order, 1]
    first = np.ones(len(e), dtype=bool)
    first[1:] = e[1:] != e[:-1]
    first_face = f[np.maximum.accumulate(np.where(first, np.arange(len(e)), 0))]
    keep = ~first
    return np.stack([first_face[keep], f[keep]], axis=1)


def connected_segments(faces: np.ndarray, labels: np.ndarray) -> np.ndarray:
    pairs = adjacent_face_pairs(faces)
    same = labels[pairs[:, 0]] == labels[pairs[:, 1]]
    p = pairs[same]
    n = len(faces)
    graph = sparse.coo_matrix((np.ones(len(p)), (p[:, 0], p[:, 1])), shape=(n, n))
    _, comp = csgraph.connected_components(graph, directed=False)
    return comp


def cut_vertex_mask(verts: np.ndarray, faces: np.ndarray, segments: np.ndarray) -> np.ndarray:
    edges, side = edges_with_faces(faces)
    lo = np.full(len(edges), np.iinfo(np.int64).max)
    hi = np.full(len(edges), np.iinfo(np.int64).min)
    np.minimum.at(lo, side[:, 0], segments[side[:, 1]])
    np.maximum.at(hi, side[:, 0], segments[side[:, 1]])
    cut_edges = edges[lo != hi]
    mask = np.zeros(len(verts), dtype=bool)
    mask[cut_edges.ravel()] = True
    return mask


def edge_graph(verts: np.ndarray, faces: np.ndarray) -> sparse.csr_matrix:
    edges, _ = edges_with_faces(faces)
    w = np.linalg.norm(verts[edges[:, 0]] - verts[edges[:, 1]], axis=1)
    n = len(verts)
    return sparse.csr_matrix((w, (edges[:, 0], edges[:, 1])), shape=(n, n))


def average_radius(verts: np.ndarray, faces: np.ndarray) -> float:
    area = face_areas(verts, faces)
    cent = verts[faces].mean(axis=1)
    c = (cent * area[:, None]).sum(axis=0) / area.sum()
    return float((np.linalg.norm(cent - c, axis=1) * area).sum() / area.sum())


# ---------------------------------------------------------------------------------------------
# Metrics


def cut_discrepancy(verts, faces, seg_a, seg_b, graph=None) -> float:
    """Pooled mean of the edge-path distances from each side's cut vertices to the other's cuts,
    over the average radius. 0 with no cuts on either side, NaN with cuts on one side only."""
    cut_a = cut_vertex_mask(verts, faces, seg_a)
    cut_b = cut_vertex_mask(verts, faces, seg_b)
    if not cut_a.any() and not cut_b.any():
        return 0.0
    if not cut_a.any() or not cut_b.any():
        return float("nan")
    if graph is None:
        graph = edge_graph(verts, faces)
    to_b = csgraph.dijkstra(graph, directed=False, indices=np.flatnonzero(cut_b), min_only=True)
    to_a = csgraph.dijkstra(graph, directed=False, indices=np.flatnonzero(cut_a), min_only=True)
    d = np.concatenate([to_b[cut_a], to_a[cut_b]])
    d = d[np.isfinite(d)]
    return float(d.mean() / average_radius(verts, faces))


def _contingency(seg_a: np.ndarray, seg_b: np.ndarray, weights: np.ndarray) -> np.ndarray:
    table = np.zeros((seg_a.max() + 1, seg_b.max() + 1))
    np.add.at(table, (seg_a, seg_b), weights)
    return table


def hamming(seg_a, seg_b, area) -> tuple[float, float, float]:
    """(HD, Rm, Rf), area based; a = candidate, b = truth."""
    inter = _contingency(seg_a, seg_b, area)
    total = area.sum()
    rm = (total - inter.max(axis=0).sum()) / total  # truth segments' best candidate overlaps
    rf = (total - inter.max(axis=1).sum()) / total
    return (rm + rf) / 2, rm, rf


def rand_index_error(seg_a, seg_b) -> float:
    """1 - RI: share of face pairs on which the two segmentations disagree (same vs split)."""
    n = len(seg_a)
    counts = _contingency(seg_a, seg_b, np.ones(n))
    c2 = lambda x: x * (x - 1) / 2  # noqa: E731
    together_both = c2(counts).sum()
    together_a = c2(counts.sum(axis=1)).sum()
    together_b = c2(counts.sum(axis=0)).sum()
    disagree = together_a + together_b - 2 * together_both
    return float(disagree / c2(n))


def rand_index_error_bruteforce(seg_a, seg_b) -> float:
    """The same by looking at every face pair (O(n^2); small meshes only)."""
    n = len(seg_a)
    disagree = 0
    for start in range(0, n, 512):
        a = seg_a[start : start + 512, None] == seg_a[None, :]
        b = seg_b[start : start + 512, None] == seg_b[None, :]
        disagree += np.count_nonzero(a != b)
    return disagree / (n * (n - 1))  # each unordered pair counted twice, diagonal agrees


def consistency_errors(seg_a, seg_b, area) -> tuple[float, float]:
    """(GCE, LCE): area-based refinement error per face, each face weighing 1."""
    if seg_a.max() == 0 or seg_b.max() == 0:
        return 0.0, 0.0
    inter = _contingency(seg_a, seg_b, area)[seg_a, seg_b]
    area_a = np.bincount(seg_a, weights=area)[seg_a]
    area_b = np.bincount(seg_b, weights=area)[seg_b]
    e_ab = (area_a - inter) / area_a
    e_ba = (area_b - inter) / area_b
    n = len(seg_a)
    return float(min(e_ab.sum(), e_ba.sum()) / n), float(np.minimum(e_ab, e_ba).sum() / n)


def evaluate(verts, faces, candidate, truths) -> dict[str, float]:
    """All metrics of `candidate` averaged over `truths` (labels per face); CD over the truths
    where it is defined."""
    area = face_areas(verts, faces)
    graph = edge_graph(verts, faces)
    a = connected_segments(faces, np.asarray(candidate))
    rows = []
    for truth in truths:
        b = connected_segments(faces, np.asarray(truth))
        hd, rm, rf = hamming(a, b, area)
        gce, lce = consistency_errors(a, b, area)
        rows.append(
            {
                "CD": cut_discrepancy(verts, faces, a, b, graph),
                "HD": hd,
                "Rm": rm,
                "Rf": rf,
                "RI": rand_index_error(a, b),
                "GCE": gce,
                "LCE": lce,
            }
        )
    out = {k: float(np.mean([r[k] for r in rows])) for k in rows[0] if k != "CD"}
    cds = [r["CD"] for r in rows if not np.isnan(r["CD"])]
    out["CD"] = float(np.mean(cds)) if cds else float("nan")
    return out


def label_accuracy(verts, faces, cand_ids, cand_names, truth_ids, truth_names) -> float:
    area = face_areas(verts, faces)
    labelled = truth_ids >= 0
    truth_name = np.array(truth_names, dtype=object)[truth_ids[labelled]]
    cand = cand_ids[labelled]
    cand_name = np.where(cand >= 0, np.array(cand_names + [None], dtype=object)[cand], None)
    match = truth_name == cand_name
    return float(area[labelled][match].sum() / area[labelled].sum())
