"""Transfers on generated meshes, checked face by face against calling segtransfer.transfer
directly: the representation, the vertex groups, the options, re-runs, undo."""

import json

import bpy
import numpy as np
import pytest
from conftest import IS_3X
from fixtures import (PART_NAMES, blob, bool_attr, empty_parent, expected_members,
                      face_map_index, group_members, int_attr, native_labels, parts_by_position,
                      select, set_parts, snapshot)

from addon.blender import operators


@pytest.fixture
def scene():
    """A source with 4 parts; targets: another resolution moved/rotated/scaled, one under a
    scaled and rotated parent."""
    source = blob("Source", segments=24, rings=12, location=(0, 0, 1))
    labels = parts_by_position(source)
    set_parts(source, labels)
    t1 = blob("Moved", segments=32, rings=16, location=(4, 1, 0), rotation=(0.2, 0.1, 1.2),
              scale=(1.5, 1.5, 1.5))
    rig = empty_parent()
    t2 = blob("Child", segments=20, rings=10, location=(1, 0, 0), rotation=(0, 0.3, 0),
              scale=(0.7, 0.7, 0.7), parent=rig)
    select(source, [t1, t2])
    return source, labels, [t1, t2]


def run():
    return bpy.ops.segtransfer.transfer("EXEC_DEFAULT", True)


def test_parts_land_like_the_native_result_in_the_source_representation(scene):
    source, labels, targets = scene
    before = snapshot(source)
    expected, report = native_labels(source, labels, targets)
    assert run() == {"FINISHED"}
    assert operators.last_run["messages"][0][0] == "INFO"
    assert "onto 2 of 2 targets" in operators.last_run["messages"][0][1]
    for target, exp in zip(targets, expected):
        assert exp is not None
        if IS_3X:
            assert [fm.name for fm in target.face_maps] == PART_NAMES
            assert np.array_equal(face_map_index(target), exp)
        else:
            assert np.array_equal(int_attr(target, "face_maps"), exp)
            for k, name in enumerate(PART_NAMES):
                assert target.data.attributes[name].data_type == "BOOLEAN"
                assert np.array_equal(bool_attr(target, name), exp == k)
        assert [g.name for g in target.vertex_groups] == PART_NAMES
        for k, name in enumerate(PART_NAMES):
            assert group_members(target, name) == expected_members(target, exp, k)
    assert snapshot(source) == before  # the source is never modified


def test_rerun_replaces_and_never_duplicates(scene):
    source, labels, targets = scene
    props = bpy.context.scene.segtransfer
    props.colour = True
    props.seams = True
    assert run() == {"FINISHED"}
    first = [snapshot(t) for t in targets]
    assert run() == {"FINISHED"}
    assert [snapshot(t) for t in targets] == first
    for t in targets:
        assert len(t.vertex_groups) == len(PART_NAMES)
        assert "segtransfer_parts" in t.data.attributes
        assert json.loads(t["segtransfer"])["parts"] == PART_NAMES
    props.colour = False
    props.seams = False
    assert run() == {"FINISHED"}
    for t in targets:
        assert "segtransfer_parts" not in t.data.attributes
        seams = np.empty(len(t.data.edges), bool)
        t.data.edges.foreach_get("use_seam", seams)
        assert not seams.any()


def test_seams_mark_the_part_borders_and_materials_one_slot_per_part(scene):
    source, labels, targets = scene
    props = bpy.context.scene.segtransfer
    props.seams = True
    props.materials = True
    props.shared_vertices = "LARGER"
    expected, _ = native_labels(source, labels, targets)
    assert run() == {"FINISHED"}
    for t, exp in zip(targets, expected):
        me = t.data
        seams = np.empty(len(me.edges), bool)
        me.edges.foreach_get("use_seam", seams)
        faces_of_edge = {}
        for p in me.polygons:
            for e in p.edge_keys:
                faces_of_edge.setdefault(e, set()).add(int(exp[p.index]))
        border = {e for e, s in faces_of_edge.items() if len(s) > 1}
        marked = {tuple(sorted(me.edges[i].vertices)) for i in np.nonzero(seams)[0]}
        assert marked == border and border
        assert [m.name for m in me.materials] == [f"SegTransfer {n}" for n in PART_NAMES]
        mi = np.empty(len(me.polygons), np.int32)
        me.polygons.foreach_get("material_index", mi)
        assert np.array_equal(mi, exp)
        # each vertex in exactly one group with LARGER
        counts = [len(v.groups) for v in me.vertices]
        assert set(counts) == {1}


def test_materials_as_the_source_representation_reuse_the_source_materials():
    source = blob("Source")
    labels = parts_by_position(source)
    mats = [bpy.data.materials.new(n) for n in ("skin", "shirt", "glove L", "glove R")]
    for m in mats:
        source.data.materials.append(m)
    source.data.polygons.foreach_set("material_index", labels)
    target = blob("Target", segments=30, rings=14, location=(3, 0, 0))
    select(source, [target])
    expected, _ = native_labels(source, labels, [target], names=[m.name for m in mats])
    assert run() == {"FINISHED"}
    assert [m.name for m in target.data.materials] == ["skin", "shirt", "glove L", "glove R"]
    mi = np.empty(len(target.data.polygons), np.int32)
    target.data.polygons.foreach_get("material_index", mi)
    assert np.array_equal(mi, expected[0])
    assert [g.name for g in target.vertex_groups] == [m.name for m in mats]


@pytest.mark.parametrize("kind", ["int", "face_sets"])
def test_int_attribute_and_face_sets_come_back_with_the_source_values(kind):
    source = blob("Source")
    labels = parts_by_position(source)
    ids = np.array([10, 20, 30, 40], np.int32)
    name = "part_id" if kind == "int" else ".sculpt_face_set"
    a = source.data.attributes.new(name, "INT", "FACE")
    a.data.foreach_set("value", ids[labels])
    target = blob("Target", segments=28, rings=12, location=(0, 3, 0))
    select(source, [target])
    props = bpy.context.scene.segtransfer
    if kind == "int":
        props.int_attribute = "part_id"
        props.part_source = "INT_ATTRIBUTE"
    names = [f"part_id {i}" if kind == "int" else f"Face Set {i}" for i in ids]
    expected, _ = native_labels(source, labels, [target], names=names)
    assert run() == {"FINISHED"}
    assert np.array_equal(int_attr(target, name), ids[expected[0]])
    assert [g.name for g in target.vertex_groups] == names


def test_undo_restores_every_target(scene):
    source, labels, targets = scene
    bpy.ops.ed.undo_push(message="before")
    before = {t.name: snapshot(t) for t in targets}
    assert run() == {"FINISHED"}
    assert all(len(t.vertex_groups) == 4 for t in targets)
    bpy.ops.ed.undo()
    after = {name: snapshot(bpy.data.objects[name]) for name in before}
    assert after == before


def test_preset_and_method_reach_the_native_options(scene):
    source, labels, targets = scene
    props = bpy.context.scene.segtransfer
    props.preset = "humanoid"
    props.method = "nearest"
    props.samples = 1500
    assert run() == {"FINISHED"}
    options = operators.last_run["report"]["options"]
    assert options["method"] == "nearest"
    assert options["align"]["samples"] == 1500  # the panel's value over the preset's
    assert options["intake"]["allow_non_manifold"] is True  # from humanoid.json


def test_saved_user_preset_is_listed_and_used(scene, tmp_path, monkeypatch):
    from addon.blender import job

    monkeypatch.setattr(job, "user_presets_dir", lambda: tmp_path)
    props = bpy.context.scene.segtransfer
    props.samples = 777
    assert bpy.ops.segtransfer.save_preset(name="My Rig") == {"FINISHED"}
    data = json.loads((tmp_path / "My_Rig.json").read_text())
    assert data["align"]["samples"] == 777 and data["name"] == "My Rig"
    assert props.preset == "My_Rig"
    props.samples = 0
    assert run() == {"FINISHED"}
    assert operators.last_run["report"]["options"]["align"]["samples"] == 777


def test_a_part_name_taken_on_the_target_never_overwrites_its_attribute(scene):
    """The target already has a FLOAT face attribute called like a part ("head": user data):
    it stays as it was; the part's BOOLEAN is the hidden .temp_face_map_0 (as Blender's own
    conversion names a clash) and the name comes back from the record when the target is then
    the source (docs/addon.md)."""
    source, labels, targets = scene
    target = targets[0]
    user = target.data.attributes.new(PART_NAMES[0], "FLOAT", "FACE")
    values = np.arange(len(target.data.polygons), dtype=np.float32)
    user.data.foreach_set("value", values)
    assert run() == {"FINISHED"}
    attr = target.data.attributes[PART_NAMES[0]]
    assert attr.data_type == "FLOAT"
    back = np.empty(len(values), np.float32)
    attr.data.foreach_get("value", back)
    assert np.array_equal(back, values)
    assert [g.name for g in target.vertex_groups] == PART_NAMES
    if IS_3X:
        assert [fm.name for fm in target.face_maps] == PART_NAMES
        return
    assert target.data.attributes[".temp_face_map_0"].data_type == "BOOLEAN"
    from addon.blender import read_parts

    assert read_parts.read_parts(target).names == PART_NAMES
