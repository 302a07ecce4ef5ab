"""`segtransfer eval --json` against the independent NumPy/SciPy reference (eval_reference.py)
on real Princeton Segmentation Benchmark meshes, every key to 1e-6.

Needs the benchmark unpacked in build/psb (see /work/shared/psb/README.md) and the built
binary ($SEGTRANSFER_BIN, else build/release/bin/segtransfer); skips with a message otherwise.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
import eval_reference as ref  # noqa: E402

REPO = Path(__file__).resolve().parents[3]
PSB = Path(os.environ.get("SEGTRANSFER_PSB", REPO / "build" / "psb"))
TOL = 1e-6

# The smallest model of several categories, plus the largest benchmark mesh (56k faces).
MODELS = [
    ("Bearing", 341),
    ("Bird", 241),
    ("Human", 1),
    ("Plier", 201),
    ("Airplane", 61),
    ("Glasses", 41),
    ("Bust", 305),
]


def _binary() -> Path:
    env = os.environ.get("SEGTRANSFER_BIN")
    return Path(env) if env else REPO / "build" / "release" / "bin" / "segtransfer"


def _need(mesh_id: int) -> None:
    if not (PSB / "off" / f"{mesh_id}.off").exists():
        pytest.skip(f"benchmark data not found in {PSB} (unpack /work/shared/psb there)")
    if not _binary().exists():
        pytest.skip(f"segtransfer binary not found at {_binary()} (or set SEGTRANSFER_BIN)")


def _run_eval(*args: Path | str) -> dict:
    proc = subprocess.run(
        [str(_binary()), "eval", "--json", *map(str, args)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout)


def _segs(mesh_id: int) -> list[Path]:
    files = sorted(
        (PSB / "seg" / str(mesh_id)).glob(f"{mesh_id}_*.seg"),
        key=lambda p: int(p.stem.split("_")[1]),
    )
    if len(files) < 2:
        pytest.skip(f"model {mesh_id} has fewer than two human segmentations")
    return files


def _compare(got: dict, want: dict) -> None:
    assert set(want) <= set(got), f"missing keys: {set(want) - set(got)}"
    for key, value in want.items():
        if isinstance(value, float) and math.isnan(value):
            assert got[key] is None, f"{key}: expected undefined (null), got {got[key]}"
        else:
            assert got[key] == pytest.approx(value, abs=TOL), f"{key}: {got[key]} vs {value}"


@pytest.mark.parametrize(("category", "mesh_id"), MODELS)
def test_human_candidate_against_other_humans(category: str, mesh_id: int) -> None:
    _need(mesh_id)
    off = PSB / "off" / f"{mesh_id}.off"
    segs = _segs(mesh_id)
    verts, faces = ref.read_off(off)
    candidate, truths = segs[0], segs[1:]
    want = ref.evaluate(verts, faces, ref.read_seg(candidate), [ref.read_seg(p) for p in truths])
    got = _run_eval(off, candidate, *truths)
    assert set(got) == {"CD", "HD", "Rm", "Rf", "RI", "GCE", "LCE"}
    _compare(got, want)


@pytest.mark.parametrize(("category", "mesh_id"), MODELS[:5])
def test_labels_candidate_with_label_accuracy(category: str, mesh_id: int, tmp_path: Path) -> None:
    _need(mesh_id)
    off = PSB / "off" / f"{mesh_id}.off"
    labels = PSB / "labels" / category / f"{mesh_id}_labels.txt"
    if not labels.exists():
        pytest.skip(f"no part labels for model {mesh_id}")
    segs = _segs(mesh_id)
    verts, faces = ref.read_off(off)
    ids, names = ref.read_labels_txt(labels, len(faces))

    # The labels file itself as the candidate: its segments are the connected regions of each
    # part name (both legs are `leg` but two segments); accuracy against itself is 1.
    want = ref.evaluate(verts, faces, ids, [ref.read_seg(p) for p in segs])
    want["label_accuracy"] = 1.0
    got = _run_eval(off, labels, *segs, "--labels", labels)
    _compare(got, want)

    # A damaged candidate: the faces of the first part named, and every third face of the
    # others, get the next part's name; unlabelled faces stay unlabelled.
    rng = np.random.default_rng(mesh_id)
    damaged = ids.copy()
    moved = (damaged == 0) | ((damaged >= 0) & (rng.random(len(damaged)) < 1 / 3))
    damaged[moved] = (damaged[moved] + 1) % len(names)
    cand_path = tmp_path / f"{mesh_id}_labels.txt"
    with cand_path.open("w") as f:
        for v, name in enumerate(names):
            idx = np.flatnonzero(damaged == v) + 1
            if len(idx):
                f.write(name + "\n" + " ".join(map(str, idx)) + "\n")
    want = ref.evaluate(verts, faces, damaged, [ref.read_seg(p) for p in segs])
    want["label_accuracy"] = ref.label_accuracy(verts, faces, damaged, names, ids, names)
    assert want["label_accuracy"] < 0.9
    got = _run_eval(off, cand_path, *segs, "--labels", labels)
    _compare(got, want)


def test_reference_rand_index_matches_brute_force() -> None:
    # The reference's contingency-table RI against counting every face pair.
    _need(341)
    segs = _segs(341)
    _, faces = ref.read_off(PSB / "off" / "341.off")
    a = ref.connected_segments(faces, ref.read_seg(segs[0]))
    b = ref.connected_segments(faces, ref.read_seg(segs[1]))
    brute = ref.rand_index_error_bruteforce(a, b)
    assert ref.rand_index_error(a, b) == pytest.approx(brute, abs=1e-12)


def test_one_segment_candidate_has_undefined_cut_discrepancy(tmp_path: Path) -> None:
    _need(341)
    off = PSB / "off" / "341.off"
    segs = _segs(341)
    verts, faces = ref.read_off(off)
    whole = tmp_path / "whole.seg"
    whole.write_text("0\n" * len(faces))
    want = ref.evaluate(verts, faces, np.zeros(len(faces), dtype=np.int64), [ref.read_seg(segs[0])])
    assert math.isnan(want["CD"]) and want["GCE"] == 0 and want["LCE"] == 0
    _compare(_run_eval(off, whole, segs[0]), want)


def test_bad_input_exits_2(tmp_path: Path) -> None:
    _need(341)
    off = PSB / "off" / "341.off"
    short = tmp_path / "short.seg"
    short.write_text("0\n1\n")
    proc = subprocess.run(
        [str(_binary()), "eval", str(off), str(short), str(short)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 2
    assert "short.seg" in proc.stderr
