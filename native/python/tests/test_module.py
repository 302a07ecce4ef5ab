"""The Python module: intake from NumPy arrays, errors, transfer, progress, cancel, presets."""

from __future__ import annotations

import json
import threading
from pathlib import Path

import numpy as np
import pytest
from conftest import NAMES, blob, rotation_matrix

import segtransfer

ROOT = Path(__file__).resolve().parents[3]


def test_mesh_from_quads_and_fans_float32_and_float64():
    for dtype in (np.float32, np.float64):
        p, idx, sizes, _ = blob(dtype=dtype)
        mesh = segtransfer.Mesh(p, idx, sizes)
        assert mesh.polygon_count == len(sizes)
        assert mesh.triangle_count == int(np.sum(sizes - 2))
        stats = mesh.stats
        assert stats["closed"] and stats["manifold"]
        assert stats["components"] == 1 and stats["genus"] == 0
        assert not stats["triangle_input"]
        tp = mesh.triangle_polygon
        assert tp.shape == (mesh.triangle_count,) and tp.max() == len(sizes) - 1


def test_input_errors_are_value_errors_naming_the_element():
    p, idx, sizes, _ = blob(6, 8)
    bad = idx.copy()
    bad[7] = len(p) + 5
    with pytest.raises(segtransfer.InputError, match=r"face 2\b.*out of range") as info:
        segtransfer.Mesh(p, bad, sizes)
    assert isinstance(info.value, ValueError)
    nan = p.copy()
    nan[3, 1] = np.nan
    with pytest.raises(ValueError, match=r"vertex 3"):
        segtransfer.Mesh(nan, idx, sizes)
    with pytest.raises(segtransfer.InputError, match="no faces"):
        segtransfer.Mesh(p, np.zeros(0, np.int32), np.zeros(0, np.int32))
    with pytest.raises(segtransfer.InputError, match="N x 3"):
        segtransfer.Mesh(np.zeros((4, 2)), idx, sizes)
    with pytest.raises(segtransfer.InputError, match="corners"):
        segtransfer.Mesh(p, idx[:-1], sizes)


def test_transfer_onto_itself_and_a_moved_copy_returns_the_parts():
    p, idx, sizes, labels = blob()
    source = segtransfer.Mesh(p, idx, sizes)
    rot = rotation_matrix([0.3, -1.0, 0.5], 2.1)
    q, idx2, sizes2, truth = blob(30, 40, rotation=rot, scale=3.0, offset=(5, -2, 1))
    moved = segtransfer.Mesh(q, idx2, sizes2)
    out, report = segtransfer.transfer(source, labels, [source, moved], names=NAMES,
                                       target_names=["self", "moved"])
    assert np.array_equal(out[0], labels)
    acc = segtransfer.label_accuracy(moved, out[1], NAMES, truth, NAMES)
    assert acc > 0.95  # the source is coarser: its part borders are quantised to its faces
    assert report["targets"][1]["name"] == "moved"
    assert report["targets"][1]["ok"] is True
    assert set(report["targets"][1]["parts"]) == set(NAMES)
    assert report["options"]["method"] == "auto"


def test_bad_labels_and_options_raise_input_error(blob_mesh):
    mesh, labels = blob_mesh
    with pytest.raises(segtransfer.InputError, match="entries"):
        segtransfer.transfer(mesh, labels[:-1], [mesh])
    with pytest.raises(segtransfer.InputError, match="unknown option 'align.nope'"):
        segtransfer.transfer(mesh, labels, [mesh], options={"align": {"nope": 1}})
    with pytest.raises(segtransfer.InputError, match="unknown method"):
        segtransfer.transfer(mesh, labels, [mesh], method="magic")
    with pytest.raises(segtransfer.InputError, match="no labelled faces"):
        segtransfer.transfer(mesh, np.full(mesh.polygon_count, -1), [mesh])


def test_progress_runs_from_workers_and_reaches_one(blob_mesh):
    mesh, labels = blob_mesh
    seen = []
    segtransfer.transfer(mesh, labels, [mesh] * 4, progress=lambda f, what: seen.append((f, what)),
                         options={"jobs": 2})
    assert seen and seen[-1][0] == pytest.approx(1.0)
    fractions = [f for f, _ in seen]
    assert fractions == sorted(fractions)


def test_cancel_before_start_cancels_every_target(blob_mesh):
    mesh, labels = blob_mesh
    token = segtransfer.CancelToken()
    token.cancel()
    out, report = segtransfer.transfer(mesh, labels, [mesh, mesh], cancel=token)
    assert out == [None, None]
    assert all(t["error_kind"] == "cancelled" for t in report["targets"])


def test_an_exception_in_the_progress_callback_stops_and_propagates(blob_mesh):
    mesh, labels = blob_mesh

    def boom(fraction, what):
        raise KeyError("stop here")

    with pytest.raises(KeyError, match="stop here"):
        segtransfer.transfer(mesh, labels, [mesh] * 3, progress=boom, options={"jobs": 1})


def test_gil_is_released_during_native_work(blob_mesh):
    mesh, labels = blob_mesh
    ticks = []
    done = threading.Event()

    def ticker():
        while not done.is_set():
            ticks.append(1)
            done.wait(0.001)

    t = threading.Thread(target=ticker)
    t.start()
    try:
        segtransfer.transfer(mesh, labels, [mesh] * 6, options={"jobs": 1})
    finally:
        done.set()
        t.join()
    assert len(ticks) > 5


def test_label_files_round_trip(tmp_path, blob_mesh):
    mesh, labels = blob_mesh
    segtransfer.write_labels(str(tmp_path / "a_labels.txt"), labels, NAMES)
    segtransfer.write_labels(str(tmp_path / "a.seg"), labels)
    got, names = segtransfer.read_labels(str(tmp_path / "a_labels.txt"), mesh.polygon_count)
    assert names == NAMES and np.array_equal(got, labels)
    got, names = segtransfer.read_labels(str(tmp_path / "a.seg"), mesh.polygon_count)
    assert names == [] and np.array_equal(got, labels)
    with pytest.raises(segtransfer.IoError) as info:
        segtransfer.read_labels(str(tmp_path / "missing.seg"), 3)
    assert isinstance(info.value, OSError)


def test_default_preset_equals_the_built_in_defaults():
    shipped = json.loads((ROOT / "presets" / "default.json").read_text())
    shipped = {k: v for k, v in shipped.items() if k not in ("name", "description")}
    assert shipped == segtransfer.default_options()
    for name in segtransfer.preset_names():
        segtransfer.resolve_options(segtransfer.load_preset(name))  # every preset is valid
    assert {"default", "humanoid", "quadruped", "reproducible", "thorough", "tool"} <= set(
        segtransfer.preset_names())
    tool = segtransfer.resolve_options(segtransfer.load_preset("tool"))
    assert tool["skeleton_transfer"]["repair_pieces"] is True
    assert tool["skeleton_transfer"]["draws"] == 4
    thorough = segtransfer.resolve_options(segtransfer.load_preset("thorough"))
    assert thorough["skeleton_transfer"]["draws"] == 6
    assert segtransfer.default_options()["skeleton_transfer"]["draws"] == 4
    assert thorough["skeleton_transfer"]["repair_pieces"] is False
    reproducible = segtransfer.resolve_options(segtransfer.load_preset("reproducible"))
    assert reproducible["analysis"]["geometric_draws"] is True
    assert segtransfer.default_options()["analysis"]["geometric_draws"] is False


def test_label_values_go_up_to_int32_max_like_the_seg_reader(blob_mesh):
    # docs/reliability.md: the binding capped values at 1e9 and said "(-1 or >= 0)" above it
    mesh, labels = blob_mesh
    big = np.asarray(labels, np.int64).copy()
    big[big == 1] = 2**31 - 1
    out, report = segtransfer.transfer(mesh, big, [mesh], method="nearest")
    assert report["targets"][0]["ok"] and (out[0] == 2**31 - 1).any()
    for bad in (2**31, -2):
        worse = big.copy()
        worse[3] = bad
        with pytest.raises(segtransfer.InputError,
                           match=rf"source_labels\[3\] = {bad} is not a label \(-1 = none, "
                                 r"or 0 to 2147483647\)"):
            segtransfer.transfer(mesh, worse, [mesh], method="nearest")


def test_intake_warnings_reach_the_mesh_and_the_transfer_report(blob_mesh):
    # docs/reliability.md: segtransfer.Mesh kept no intake report, so an open target was
    # accepted silently; now Mesh.warnings and the report's entry of that mesh carry them
    mesh, labels = blob_mesh
    assert mesh.warnings == []
    p, idx, sizes, _ = blob()
    fan = int(np.argmax(np.asarray(sizes) != 3))  # the north pole's triangle fan
    keep = list(range(fan, len(sizes)))  # without it: an open mesh
    starts = np.concatenate([[0], np.cumsum(sizes)])
    open_idx = np.concatenate([idx[starts[f]:starts[f + 1]] for f in keep])
    holed = segtransfer.Mesh(p, open_idx, sizes[keep])
    assert "open_mesh" in {w["code"] for w in holed.warnings}
    assert {"code", "message", "where", "skipped"} <= set(holed.warnings[0])
    out, report = segtransfer.transfer(mesh, labels, [holed, mesh], method="nearest")
    assert out[0] is not None
    assert "open_mesh" in {w["code"] for w in report["targets"][0]["warnings"]}
    assert "open_mesh" not in {w["code"] for w in report["targets"][1]["warnings"]}
    # the source's own intake warnings lead the job's report
    _, report = segtransfer.transfer(holed, np.asarray(labels)[keep], [mesh], method="nearest")
    assert "open_mesh" in {w["code"] for w in report["warnings"]}
