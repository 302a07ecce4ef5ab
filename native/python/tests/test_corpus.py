"""The bad-input corpus (native/tests/corpus, tools/make_corpus.py) through the CLI binary
($SEGTRANSFER_BIN) and the Python module; 50 targets in one job with progress and cancellation.

Every entry: an error of the expected kind whose message matches the manifest's regex (CLI: exit
code 2, one line on stderr, no output for that target), or a result (CLI: exit 0, one label per
face) whose warnings are exactly the expected ones: the mesh's intake warnings (open_mesh, ...)
and the transfer's, as the user sees them in the report (the target's entry; for a hostile
source, the job's own warnings too).
"""

from __future__ import annotations

import json
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from conftest import NAMES, blob, rotation_matrix

import segtransfer

ROOT = Path(__file__).resolve().parents[3]
sys.path.insert(0, str(ROOT / "tools"))
import make_corpus  # noqa: E402

CORPUS = make_corpus.ensure()  # generated into build/corpus, not committed

MANIFEST = json.loads((CORPUS / "manifest.json").read_text())
ENTRIES = [e for e in MANIFEST["entries"]
           if not e.get("slow") and not e.get("mesh", "").startswith("generate:")]
INTAKE_CODES = {"open_mesh", "several_components", "isolated_vertices", "inconsistent_orientation",
                "non_manifold_edge", "non_manifold_vertex", "zero_area_face_dropped",
                "polygon_not_simple"}
ALLOWED_EXTRA = {"icp_iteration_limit"}  # a bound that was hit, reported; not the input's fault
ERRORS = {"io": segtransfer.IoError, "input": segtransfer.InputError}


def files_of(entry):
    """(source mesh, source labels, target mesh) paths."""
    src, tgt = MANIFEST["source"], MANIFEST["target"]
    if entry["role"] == "target":
        return CORPUS / src["mesh"], CORPUS / src["labels"], CORPUS / entry["mesh"]
    return (CORPUS / entry.get("mesh", src["mesh"]), CORPUS / entry["labels"],
            CORPUS / tgt["mesh"])


def sets_of(entry):
    out = []
    for stage, values in entry.get("options", {}).items():
        if not isinstance(values, dict):  # a top-level option: {"method": "skeleton"}
            out += ["--set", f"{stage}={json.dumps(values)}"]
            continue
        for key, value in values.items():
            out += ["--set", f"{stage}.{key}={json.dumps(value)}"]
    return out


def intake_of(entry):
    return entry.get("options", {}).get("intake")


def report_codes(entry, report):
    """The warning codes of the entry's hostile mesh in a report: the target's entry (intake
    + transfer), plus the job's intake warnings when the source is the hostile one."""
    codes = {w["code"] for w in report["targets"][0].get("warnings", [])}
    if entry["role"] == "source":
        codes |= {w["code"] for w in report.get("warnings", [])} & INTAKE_CODES
    return codes


def check_warnings(entry, codes):
    expected = set(entry["warnings"])
    got = set(codes) - (ALLOWED_EXTRA - expected)
    if entry.get("method_warnings") == "any":  # the method's own codes may come on top
        got &= INTAKE_CODES
    assert got == expected, (entry["name"], sorted(codes))


def test_the_corpus_is_current_and_large_enough():
    assert make_corpus.main(["--check"]) == 0, "run tools/make_corpus.py"
    assert len(MANIFEST["entries"]) >= 40


@pytest.mark.parametrize("entry", ENTRIES, ids=[e["name"] for e in ENTRIES])
def test_cli(entry, cli, tmp_path):
    source, labels, target = files_of(entry)
    out = tmp_path / "out"
    report = tmp_path / "report.json"
    r = subprocess.run([cli, "transfer", str(source), str(labels), str(target), "--out", str(out),
                        "--report", str(report), *sets_of(entry)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode in (0, 2), r.stderr  # never a crash (negative) or another code
    stem = target.stem
    if entry["expect"] == "error":
        assert r.returncode == 2, r.stderr
        lines = r.stderr.strip().splitlines()
        assert len(lines) == 1, lines
        assert lines[0].startswith("segtransfer: error: ")
        assert re.search(entry["message"], lines[0]), (entry["message"], lines[0])
        assert not (out / f"{stem}.seg").exists()
        assert not out.exists() or not any(p.name.startswith(".") for p in out.glob("*"))
        return
    assert r.returncode == 0, r.stderr
    seg = (out / f"{stem}.seg").read_text().split()
    rep = json.loads(report.read_text())
    t = rep["targets"][0]
    assert t["ok"] is True
    assert len(seg) == segtransfer.read_mesh(str(target), intake_of(entry)).polygon_count
    assert any(int(v) >= 0 for v in seg)
    check_warnings(entry, report_codes(entry, rep))
    if labels.name.endswith("_labels.txt"):
        names = set(segtransfer.read_labels(str(labels), segtransfer.read_mesh(
            str(source), intake_of(entry)).polygon_count)[1])
        written = (out / f"{stem}_labels.txt").read_text(encoding="utf-8").splitlines()[::2]
        assert set(written) <= names  # names came through unchanged (unicode, spaces, ...)


@pytest.mark.parametrize("entry", ENTRIES, ids=[e["name"] for e in ENTRIES])
def test_module(entry):
    source, labels, target = files_of(entry)
    entry = {**entry, **entry.get("module", {})}
    options = entry.get("options")
    try:
        src = segtransfer.read_mesh(str(source), intake_of(entry))
        ids, names = segtransfer.read_labels(str(labels), src.polygon_count)
        tgt = segtransfer.read_mesh(str(target), intake_of(entry))
        out, report = segtransfer.transfer(src, ids, [tgt], names=names, options=options)
    except segtransfer.Error as e:
        assert entry["expect"] == "error", f"{type(e).__name__}: {e}"
        assert isinstance(e, ERRORS[entry["error_kind"]]), type(e)
        assert re.search(entry["message"], str(e)), (entry["message"], str(e))
        return
    t = report["targets"][0]
    if entry["expect"] == "error":  # a per-target failure (the call itself succeeds)
        assert out == [None] and t["ok"] is False
        assert t["error_kind"] == entry["error_kind"]
        assert re.search(entry["message"], t["error"])
        return
    assert t["ok"] is True, t.get("error")
    assert out[0].shape == (tgt.polygon_count,)
    assert set(np.unique(out[0])) <= set(np.unique(ids)) | {-1}
    check_warnings(entry, report_codes(entry, report))
    hostile = tgt if entry["role"] == "target" else src
    assert {w["code"] for w in hostile.warnings} == set(entry["warnings"]) & INTAKE_CODES


ARRAY_ENTRIES = [e for e in ENTRIES if e["blender"] == "arrays"]


@pytest.mark.parametrize("entry", ARRAY_ENTRIES, ids=[e["name"] for e in ARRAY_ENTRIES])
def test_module_from_arrays(entry):
    """The data as Blender would hand it over (no file reader in between): intake refuses it."""
    pts, faces = make_corpus.read_raw(CORPUS / entry["mesh"])
    sizes = np.array([len(f) for f in faces], np.int32)
    idx = np.array([v for f in faces for v in f], np.int64)
    with pytest.raises(segtransfer.InputError, match=entry["message"]):
        segtransfer.Mesh(np.array(pts, np.float64), idx, sizes)


# --------------------------------------------------------------------------------------------
# 50 targets in one operation


def fifty_targets():
    meshes = []
    for i in range(50):
        rot = rotation_matrix([np.cos(i), np.sin(i), 0.3], 0.1 * i)
        p, idx, sizes, _ = blob(8 + i % 5, 10 + i % 7, rotation=rot, scale=1 + 0.05 * i,
                                offset=(i, 0, 0))
        meshes.append(segtransfer.Mesh(p, idx, sizes))
    return meshes


def test_fifty_targets_complete_with_monotone_progress(blob_mesh):
    mesh, labels = blob_mesh
    targets = fifty_targets()
    seen = []
    out, report = segtransfer.transfer(mesh, labels, targets, names=NAMES, options={"jobs": 2},
                                       progress=lambda f, what: seen.append((f, what)))
    assert all(o is not None for o in out)
    assert report["counters"]["targets_ok"] == 50
    fractions = [f for f, _ in seen]
    assert fractions == sorted(fractions) and fractions[-1] == pytest.approx(1.0)
    assert any(what == "50 of 50 targets done" for _, what in seen)


def test_fifty_targets_cancel_from_the_progress_callback(blob_mesh):
    mesh, labels = blob_mesh
    targets = fifty_targets()
    token = segtransfer.CancelToken()

    def progress(fraction, what):
        m = re.match(r"(\d+) of 50 targets done", what)
        if m and int(m.group(1)) >= 3:
            token.cancel()

    start = time.monotonic()
    out, report = segtransfer.transfer(mesh, labels, targets, names=NAMES, options={"jobs": 2},
                                       progress=progress, cancel=token)
    assert time.monotonic() - start < 60
    done = [o for o in out if o is not None]
    assert 3 <= len(done) < 50
    for o, t in zip(out, report["targets"]):
        if o is None:
            assert t["ok"] is False and t["error_kind"] == "cancelled"
        else:
            assert t["ok"] is True
    assert any(w["code"] == "cancelled" for w in report.get("warnings", []))
    assert report["counters"]["targets_ok"] == len(done)
    # the targets running when the token was set stop at their next check: few more finish
    assert len(done) <= 3 + 2 + 1


def write_off(path, p, idx, sizes):
    lines = ["OFF", f"{len(p)} {len(sizes)} 0"] + [" ".join(map(repr, map(float, q))) for q in p]
    at = 0
    for n in sizes:
        lines.append(" ".join(map(str, [n, *idx[at:at + n]])))
        at += n
    Path(path).write_text("\n".join(lines) + "\n")


def test_cli_fifty_targets_and_an_interrupt_leaves_no_partial_files(cli, tmp_path):
    p, idx, sizes, labels = blob()
    write_off(tmp_path / "src.off", p, idx, sizes)
    segtransfer.write_labels(str(tmp_path / "src_labels.txt"), labels, NAMES)
    paths = []
    for i in range(50):
        q, qi, qs, _ = blob(8 + i % 5, 10 + i % 7, scale=1 + 0.05 * i, offset=(i, 0, 0))
        paths.append(tmp_path / f"t{i:02d}.off")
        write_off(paths[-1], q, qi, qs)
    args = [cli, "transfer", str(tmp_path / "src.off"), str(tmp_path / "src_labels.txt"),
            *map(str, paths), "--jobs", "2"]
    r = subprocess.run(args + ["--out", str(tmp_path / "all")], capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, r.stderr
    assert len(list((tmp_path / "all").glob("*.seg"))) == 50
    # interrupted while it runs: the process ends, and no half-written file is left behind
    big = []
    for i in range(50):
        q, qi, qs, _ = blob(40, 60, scale=1 + 0.05 * i)
        big.append(tmp_path / f"b{i:02d}.off")
        write_off(big[-1], q, qi, qs)
    proc = subprocess.Popen([*args[:4], *map(str, big), "--jobs", "2", "--out",
                             str(tmp_path / "cut")], stderr=subprocess.PIPE, text=True)
    time.sleep(1.0)
    proc.send_signal(signal.SIGINT)
    proc.wait(timeout=60)
    leftovers = [p.name for p in (tmp_path / "cut").glob(".*")] if (tmp_path / "cut").exists() else []
    assert leftovers == []
    for seg in (tmp_path / "cut").glob("*.seg") if (tmp_path / "cut").exists() else []:
        assert len(seg.read_text().split()) == 40 * 60  # complete, or not there at all
