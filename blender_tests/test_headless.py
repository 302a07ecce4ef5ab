"""The headless script with its exit codes, and a .blend saved by 3.4 opened in 5.0."""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import bpy
import numpy as np
import pytest
from conftest import IS_3X, MODULE_DIR, ROOT
from fixtures import (PART_NAMES, blob, bool_attr, face_map_index, int_attr, native_labels,
                      parts_by_position, select, set_parts)

HEADLESS = ROOT / "addon" / "headless.py"


def env():
    e = dict(os.environ)
    e["SEGTRANSFER_MODULE_DIR"] = str(MODULE_DIR)
    return e


def headless(blend, *args):
    """Runs addon/headless.py the way the README says, in the same Blender as the tests."""
    if bpy.app.binary_path:  # the Blender binary
        cmd = [bpy.app.binary_path, "--background", "--factory-startup", str(blend),
               "--python-exit-code", "1", "--python", str(HEADLESS), "--", *args]
    else:  # the bpy module
        cmd = [sys.executable, str(HEADLESS), "--blend", str(blend), *args]
    return subprocess.run(cmd, capture_output=True, text=True, env=env(), timeout=300)


@pytest.fixture
def blend(tmp_path):
    src = blob("Source")
    set_parts(src, parts_by_position(src))
    blob("Target", segments=30, rings=14, location=(3, 0, 0))
    blob("Other", segments=20, rings=10, location=(0, 3, 0), rotation=(0.3, 0, 0))
    bad = blob("Bad", location=(0, -3, 0))
    co = np.empty(len(bad.data.vertices) * 3)
    bad.data.vertices.foreach_get("co", co)
    co[0] = np.nan
    bad.data.vertices.foreach_set("co", co)
    path = tmp_path / "scene.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(path), copy=True)
    return path


def test_success_saves_the_result_and_writes_the_report(blend, tmp_path):
    out, report = tmp_path / "out.blend", tmp_path / "report.json"
    r = headless(blend, "--source", "Source", "--targets", "Target", "Other", "--preset",
                 "humanoid", "--method", "nearest", "--save", str(out), "--report", str(report))
    assert r.returncode == 0, r.stdout + r.stderr
    assert "Transferred 4 parts from 'Source' onto 2 of 2 targets" in r.stdout
    data = json.loads(report.read_text())
    assert data["addon"]["exit_code"] == 0
    assert [t["ok"] for t in data["targets"]] == [True, True]
    assert data["options"]["intake"]["allow_non_manifold"] is True
    # the saved file has the parts; compare with the native result on the same data
    src = bpy.data.objects  # noqa: F841 - the current (test) file
    bpy.ops.wm.open_mainfile(filepath=str(blend))
    s, t, o = (bpy.data.objects[n] for n in ("Source", "Target", "Other"))
    labels = parts_by_position(s)
    expected, _ = native_labels(s, labels, [t, o],
                                options={**_preset("humanoid"), "method": "nearest"})
    bpy.ops.wm.open_mainfile(filepath=str(out))
    for name, exp in zip(("Target", "Other"), expected):
        obj = bpy.data.objects[name]
        got = face_map_index(obj) if IS_3X else int_attr(obj, "face_maps")
        assert np.array_equal(got, exp)
        assert [g.name for g in obj.vertex_groups] == PART_NAMES


def _preset(name):
    options = json.loads((ROOT / "presets" / f"{name}.json").read_text())
    return {k: v for k, v in options.items() if k not in ("name", "description")}


def test_a_failed_target_gives_exit_code_1_and_the_others_are_saved(blend, tmp_path):
    out, report = tmp_path / "out.blend", tmp_path / "r.json"
    r = headless(blend, "--source", "Source", "--targets", "Bad", "Target", "--save", str(out),
                 "--report", str(report))
    assert r.returncode == 1, r.stdout + r.stderr
    assert "'Bad': vertex 0 has a non-finite coordinate" in r.stderr
    assert json.loads(report.read_text())["addon"]["exit_code"] == 1
    bpy.ops.wm.open_mainfile(filepath=str(out))
    assert len(bpy.data.objects["Target"].vertex_groups) == 4
    assert len(bpy.data.objects["Bad"].vertex_groups) == 0


@pytest.mark.parametrize("args, message", [
    (["--source", "Nope", "--targets", "Target"], "no object named 'Nope'"),
    (["--source", "Target", "--targets", "Other"], "'Target': no parts on the source"),
    (["--source", "Source", "--targets", "Target", "--method", "magic"], "unknown method"),
    (["--source", "Source", "--targets", "Target", "--preset", "nope"], "unknown preset 'nope'"),
])
def test_bad_input_gives_exit_code_2_and_saves_nothing(blend, tmp_path, args, message):
    out = tmp_path / "out.blend"
    r = headless(blend, *args, "--save", str(out))
    assert r.returncode == 2, r.stdout + r.stderr
    assert message in r.stderr
    assert not out.exists()


def test_usage_error_is_not_zero(blend):
    r = headless(blend, "--targets", "Target")
    assert r.returncode != 0
    assert "--source" in r.stderr


@pytest.mark.skipif(IS_3X, reason="opens a 3.4 file in Blender 4+/5.0")
@pytest.mark.skipif(not shutil.which("blender"), reason="needs Debian's Blender 3.4 binary")
def test_a_blend_with_face_maps_saved_by_3_4_is_a_source_in_5_0(tmp_path):
    path = tmp_path / "facemaps_34.blend"
    subprocess.run(["blender", "--background", "--factory-startup", "--python-exit-code", "1",
                    "--python", str(Path(__file__).with_name("make_facemaps_blend.py")), "--",
                    str(path)], check=True, capture_output=True, timeout=120)
    bpy.ops.wm.open_mainfile(filepath=str(path))
    src, target = bpy.data.objects["Source"], bpy.data.objects["Target"]
    from addon.blender import operators, read_parts

    parts = read_parts.read_parts(src)
    assert parts.representation == "ATTRIBUTES"
    assert parts.names == ["head", "belly", "left", "right"]  # the empty map has no BOOLEAN
    assert parts.values == [0, 1, 2, 4]
    expected, _ = native_labels(src, parts.labels, [target], names=parts.names)
    select(src, [target])
    assert bpy.ops.segtransfer.transfer("EXEC_DEFAULT", True) == {"FINISHED"}
    assert np.array_equal(int_attr(target, "face_maps"), expected[0])
    for k, name in enumerate(parts.names):
        assert np.array_equal(bool_attr(target, name), expected[0] == k)
    assert "onto 1 of 1 target" in operators.last_run["messages"][0][1]
    # and the target now reads back as the same parts
    again = read_parts.read_parts(target)
    assert again.names == parts.names and np.array_equal(again.labels, expected[0])
