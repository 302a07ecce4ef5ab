"""`segtransfer bench` on a made-up benchmark folder: the defects and --defect-out (the
defective meshes written to look at, with their ground truth), and what it refuses."""

from __future__ import annotations

import json
import subprocess

import numpy as np

from conftest import blob, write_off


def make_psb(root, ids=(1, 2)):
    """A benchmark folder of blobs (off/, labels/Blob/), two parts split at z = 0."""
    (root / "off").mkdir(parents=True)
    (root / "labels" / "Blob").mkdir(parents=True)
    for k, i in enumerate(ids):
        positions, indices, sizes, _ = blob(scale=1.0 + 0.1 * k)
        write_off(root / "off" / f"{i}.off", positions, indices, sizes)
        p = np.asarray(positions)
        starts = np.concatenate([[0], np.cumsum(sizes)[:-1]])
        z = [p[indices[s:s + n]].mean(axis=0)[2] for s, n in zip(starts, sizes)]
        top = [f + 1 for f, v in enumerate(z) if v > 0]
        bottom = [f + 1 for f, v in enumerate(z) if v <= 0]
        (root / "labels" / "Blob" / f"{i}_labels.txt").write_text(
            "top\n" + " ".join(map(str, top)) + "\nbottom\n" + " ".join(map(str, bottom)) + "\n")
    return root


def test_defect_out_writes_each_defective_target_with_its_truth(cli, tmp_path):
    psb = make_psb(tmp_path / "psb")
    out = tmp_path / "defective"
    out.mkdir()
    run = subprocess.run([cli, "bench", "--psb", str(psb), "--method", "nearest", "--defect",
                          "hole", "--defect-out", str(out), "--json", str(tmp_path / "b.json")],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    # The target only (not the source, without --defect-source).
    assert sorted(f.name for f in out.iterdir()) == ["Blob_2_hole.obj", "Blob_2_hole.seg"]
    faces = sum(1 for line in (out / "Blob_2_hole.obj").read_text().splitlines()
                if line.startswith("f "))
    truth = (out / "Blob_2_hole.seg").read_text().split()
    assert faces == len(truth) > 0
    assert set(truth) == {"0", "1"}
    # The hole is cut: fewer faces than the clean target has triangles (the defects work on
    # the triangulated mesh).
    _, _, sizes, _ = blob(scale=1.1)
    assert faces < sum(k - 2 for k in sizes)
    pairs = json.loads((tmp_path / "b.json").read_text())["pairs"]
    assert len(pairs) == 1 and pairs[0]["ok"] and pairs[0]["label_accuracy"] > 0.9


def test_defect_out_needs_a_defect_and_a_folder(cli, tmp_path):
    psb = make_psb(tmp_path / "psb")
    run = subprocess.run([cli, "bench", "--psb", str(psb), "--defect-out", str(tmp_path)],
                         capture_output=True, text=True, timeout=60)
    assert run.returncode != 0 and "--defect" in run.stderr and "requires" in run.stderr.lower()
    run = subprocess.run([cli, "bench", "--psb", str(psb), "--defect", "hole", "--defect-out",
                          str(tmp_path / "missing")], capture_output=True, text=True, timeout=60)
    assert run.returncode != 0 and "missing" in run.stderr


def test_match_benchmark_scores_the_kept_realization_and_writes_the_details(cli, tmp_path):
    psb = make_psb(tmp_path / "psb")
    run = subprocess.run([cli, "match", "--psb", str(psb), "--out", str(tmp_path / "m.tsv"),
                          "--details", str(tmp_path / "d.json")],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    header, row = (tmp_path / "m.tsv").read_text().splitlines()[:2]
    cells = dict(zip(header.split("\t"), row.split("\t")))
    assert cells["category"] == "Blob" and cells["pairs"] == "1"
    assert {"ms_per_correspondence", "agreement_first", "not_first"} <= set(cells)
    (pair,) = json.loads((tmp_path / "d.json").read_text())
    assert (pair["source"], pair["target"]) == (1, 2)
    realizations = pair["realizations"]
    assert len(realizations) == 8
    consensus = [r["consensus"] for r in realizations]
    assert consensus[pair["chosen"]] == max(consensus)
    # The table's two agreements are the kept and the first realization's.
    assert abs(float(cells["agreement"]) - realizations[pair["chosen"]]["agreement"]) < 1e-4
    assert abs(float(cells["agreement_first"]) - realizations[0]["agreement"]) < 1e-4


def test_each_pair_records_what_the_benchmarks_own_labels_score(cli, tmp_path):
    """With human segmentations (seg/<id>/<id>_<k>.seg) every pair has the reference's Cut
    Discrepancy and Rand Index error beside its own: the truth scored against itself is 0."""
    psb = make_psb(tmp_path / "psb")
    lines = (psb / "labels" / "Blob" / "2_labels.txt").read_text().splitlines()
    faces = {int(f): k for k in range(0, len(lines), 2) for f in lines[k + 1].split()}
    (psb / "seg" / "2").mkdir(parents=True)
    (psb / "seg" / "2" / "2_0.seg").write_text(
        "\n".join(str(faces[f] // 2) for f in sorted(faces)) + "\n")
    run = subprocess.run([cli, "bench", "--psb", str(psb), "--method", "nearest", "--json",
                          str(tmp_path / "b.json")], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    (pair,) = json.loads((tmp_path / "b.json").read_text())["pairs"]
    assert pair["reference_CD"] == 0.0 and pair["reference_RI"] == 0.0
    assert pair["RI"] >= 0.0 and pair["CD"] >= 0.0
