"""Every bad input gets its report and leaves the file exactly as it was; a failing target
is left unchanged while the others get their result."""

import bpy
import numpy as np
import pytest
from fixtures import (blob, native_labels, parts_by_position, select, set_parts, snapshot,
                      snapshot_all)

from addon.blender import operators


def run():
    return bpy.ops.segtransfer.transfer("EXEC_DEFAULT", True)


def errors():
    return [t for level, t in operators.last_run.get("messages", []) if level == "ERROR"]


def check_refused(match):
    before = snapshot_all()
    # an ERROR report is raised as RuntimeError to a Python caller (Blender's convention)
    with pytest.raises(RuntimeError, match=match):
        run()
    assert snapshot_all() == before
    assert any(match in e for e in errors()), errors()


def test_no_mesh_selected():
    blob("a")
    bpy.context.view_layer.objects.active = None
    # poll refuses: the operator cannot even start
    assert not bpy.ops.segtransfer.transfer.poll()
    from addon.blender import job as J

    with pytest.raises(J.JobError, match="no mesh selected"):
        J.gather(bpy.context, None, [], J.Settings())


def test_active_object_not_a_mesh():
    a = blob("a")
    cam = bpy.data.objects.new("Cam", bpy.data.cameras.new("Cam"))
    bpy.context.scene.collection.objects.link(cam)
    from addon.blender import job as J

    with pytest.raises(J.JobError, match="'Cam': the active object is a camera, not a mesh"):
        J.gather(bpy.context, cam, [a], J.Settings())


def test_no_parts_on_the_source():
    a, b = blob("Plain"), blob("b", location=(3, 0, 0))
    select(a, [b])
    check_refused("'Plain': no parts on the source: no parts found")


def test_empty_source_mesh():
    src = bpy.data.objects.new("Empty", bpy.data.meshes.new("Empty"))
    bpy.context.scene.collection.objects.link(src)
    b = blob("b")
    select(src, [b])
    check_refused("'Empty': the source mesh has no faces")


def test_no_targets_only_non_meshes():
    a = blob("a")
    set_parts(a, parts_by_position(a))
    lamp = bpy.data.objects.new("Lamp", bpy.data.lights.new("Lamp", "POINT"))
    bpy.context.scene.collection.objects.link(lamp)
    select(a, [lamp])
    check_refused("no target meshes selected")


def test_native_module_missing(monkeypatch):
    from addon.blender import job as J
    from addon.core import native as N

    a, b = blob("a"), blob("b", location=(3, 0, 0))
    set_parts(a, parts_by_position(a))
    select(a, [b])

    def missing(*args):
        raise N.NativeMissing("the native module segtransfer is built for CPython 3.11, but "
                              "this Blender runs Python 3.13")

    monkeypatch.setattr(N, "load", missing)
    check_refused("built for CPython 3.11")
    assert J  # the panel shows the same text instead of failing to register


def test_bad_options_in_a_preset(tmp_path, monkeypatch):
    from addon.blender import job as J

    (tmp_path / "broken.json").write_text('{"align": {"nope": 1}}')
    monkeypatch.setattr(J, "user_presets_dir", lambda: tmp_path)
    a, b = blob("a"), blob("b", location=(3, 0, 0))
    set_parts(a, parts_by_position(a))
    select(a, [b])
    bpy.context.scene.segtransfer.preset = "broken"
    check_refused("unknown option 'align.nope'")


def test_bad_targets_are_left_unchanged_and_the_others_written():
    src = blob("Source")
    labels = parts_by_position(src)
    set_parts(src, labels)
    good = blob("Good", segments=30, rings=14, location=(3, 0, 0))
    nan = blob("NaN", location=(0, 3, 0))
    co = np.empty(len(nan.data.vertices) * 3)
    nan.data.vertices.foreach_get("co", co)
    co[7] = np.nan
    nan.data.vertices.foreach_set("co", co)
    empty = bpy.data.objects.new("NoFaces", bpy.data.meshes.new("NoFaces"))
    bpy.context.scene.collection.objects.link(empty)
    select(src, [good, nan, empty])
    before = {o.name: snapshot(o) for o in (nan, empty, src)}
    with pytest.raises(RuntimeError, match="'NaN': "):
        run()
    assert {o: snapshot(bpy.data.objects[o]) for o in before} == before
    assert len(good.vertex_groups) == 4
    errs = errors()
    assert any(e.startswith("'NaN': ") and "vertex 2 " in e and "left unchanged" in e
               for e in errs), errs
    assert any(e.startswith("'NoFaces': the mesh has no faces") for e in errs), errs
    assert "onto 1 of 3 targets" in operators.last_run["messages"][0][1]


def test_a_part_with_no_counterpart_is_a_warning(monkeypatch):
    src = blob("Source")
    labels = parts_by_position(src)
    set_parts(src, labels)
    target = blob("Target", location=(3, 0, 0))
    select(src, [target])
    import segtransfer

    real = segtransfer.transfer

    def drop_head(*args, **kw):  # as if the method found no head on the target
        out, report = real(*args, **kw)
        out = [np.where(o == 0, 1, o) for o in out]
        t = report["targets"][0]
        t["parts_missing"] = ["head"]
        return out, report

    monkeypatch.setattr(segtransfer, "transfer", drop_head)
    assert run() == {"FINISHED"}
    warnings = [t for level, t in operators.last_run["messages"] if level == "WARNING"]
    assert "'Target': part 'head' has no counterpart (no face got it)" in warnings
