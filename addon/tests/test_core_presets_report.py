"""Presets (list, load, save) and report text."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from addon.core import presets as PR
from addon.core import report_text as RT

ROOT = Path(__file__).resolve().parents[2]


def test_shipped_presets_are_found_from_a_checkout_and_have_metadata():
    dirs = PR.shipped_dirs(ROOT / "addon")
    assert dirs == [ROOT / "presets"]
    found = PR.list_presets(dirs)
    names = [p.name for p in found]
    assert names[0] == "default" and {"humanoid", "quadruped"} <= set(names)
    human = PR.find(found, "humanoid")
    assert human.label == "Humanoid" and human.description
    options = PR.load(human.path)
    assert "name" not in options and "description" not in options
    assert set(options) <= {"method", "jobs", "intake", "align"}


def test_user_presets_are_saved_listed_and_replace_shipped_ones(tmp_path):
    user = tmp_path / "user"
    path = PR.save(user, "My Horse!", {"align": {"samples": 10}, "name": "ignored"}, "mine")
    assert path == user / "My_Horse.json"
    data = json.loads(path.read_text())
    assert data == {"name": "My Horse!", "description": "mine", "align": {"samples": 10}}
    PR.save(user, "humanoid", {"method": "nearest"})
    found = PR.list_presets(PR.shipped_dirs(ROOT / "addon"), user)
    assert PR.find(found, "My_Horse").user
    assert PR.find(found, "humanoid").user and PR.load(PR.find(found, "humanoid").path) == {
        "method": "nearest"}
    with pytest.raises(PR.PresetError, match="unknown preset 'nope'"):
        PR.find(found, "nope")


def test_saving_refuses_invalid_options_and_names(tmp_path):
    def validate(options):
        if "bogus" in options:
            raise ValueError("unknown option 'bogus'")

    with pytest.raises(ValueError, match="bogus"):
        PR.save(tmp_path, "x", {"bogus": 1}, validate=validate)
    assert not list(tmp_path.glob("*.json"))
    with pytest.raises(PR.PresetError):
        PR.save(tmp_path, " ../ ", {})


def test_broken_preset_files_are_skipped_in_lists_and_named_when_loaded(tmp_path):
    (tmp_path / "bad.json").write_text("{ nope")
    (tmp_path / "list.json").write_text("[1]")
    assert [p.name for p in PR.list_presets([tmp_path])] == ["default"]  # built-in defaults
    assert PR.load(PR.list_presets([tmp_path])[0].path) == {}
    with pytest.raises(PR.PresetError, match=r"bad.json: not valid JSON \(line 1"):
        PR.load(tmp_path / "bad.json")
    with pytest.raises(PR.PresetError, match="must be a JSON object"):
        PR.load(tmp_path / "list.json")


def test_merge_is_per_stage():
    assert PR.merge({"align": {"a": 1, "b": 2}, "jobs": 0}, {"align": {"b": 3}}) == {
        "align": {"a": 1, "b": 3}, "jobs": 0}


REPORT = {
    "source_parts": ["head", "arm", "tail"],
    "targets": [
        {"name": "Cube", "ok": True, "parts": {"head": 10, "arm": 5}, "part_count": 2,
         "parts_missing": ["tail"], "warnings": [], "seconds_total": 0.5},
        {"name": "Broken", "ok": False, "error": "face 3: index out of range",
         "error_kind": "input", "seconds_total": 0.0},
        {"name": "Later", "ok": False, "error": "cancelled", "error_kind": "cancelled"},
    ],
}


def test_summary_info_warning_per_missing_part_error_per_failed_target():
    msgs = RT.summarise(REPORT, source="Src", unassigned_source_faces=4,
                        skipped=[("Empty", "the mesh has no faces")])
    assert msgs[0].level == RT.INFO
    assert msgs[0].text.startswith("Transferred 3 parts from 'Src' onto 1 of 4 targets")
    assert "4 source faces in no part" in msgs[0].text
    texts = [(m.level, m.text) for m in msgs[1:]]
    assert (RT.WARNING, "'Cube': part 'tail' has no counterpart (no face got it)") in texts
    assert (RT.ERROR, "'Broken': face 3: index out of range; left unchanged") in texts
    assert (RT.WARNING, "'Later': cancelled, left unchanged") in texts
    assert (RT.ERROR, "'Empty': the mesh has no faces; left unchanged") in texts
    assert RT.worst(msgs) == RT.ERROR
    assert RT.error("no parts", "Src").text == "'Src': no parts"
    assert any("part 'head': 10 faces" in line for line in RT.detail_lines(REPORT))


def test_core_never_imports_blender_modules():
    core = ROOT / "addon" / "core"
    for path in core.glob("*.py"):
        text = path.read_text()
        for mod in ("bpy", "bmesh", "mathutils"):
            assert f"import {mod}" not in text and f"from {mod}" not in text, path
    code = ("import sys, pkgutil, importlib; sys.path.insert(0, %r); import addon.core as c\n"
            "for m in pkgutil.iter_modules(c.__path__): importlib.import_module('addon.core.' + m.name)\n"
            "bad = [m for m in ('bpy', 'bmesh', 'mathutils') if m in sys.modules]\n"
            "sys.exit(1 if bad else 0)" % str(ROOT))
    assert subprocess.run([sys.executable, "-c", code]).returncode == 0
