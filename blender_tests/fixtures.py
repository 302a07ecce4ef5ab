"""Fixture meshes built in the test with bmesh (quads and triangles), object transforms, a
parent; snapshots of object data to prove a file was left unchanged."""

import hashlib

import bmesh
import bpy
import numpy as np
from mathutils import Euler, Matrix, Vector


PART_NAMES = ["head", "belly", "left", "right"]


def link(obj):
    bpy.context.scene.collection.objects.link(obj)
    return obj


def blob(name, segments=24, rings=12, location=(0, 0, 0), rotation=(0, 0, 0), scale=(1, 1, 1),
         stretch=(1.0, 0.8, 1.3), parent=None):
    """A UV sphere (quads, triangle fans at the poles) squashed into a blob, with a transform."""
    me = bpy.data.meshes.new(name)
    bm = bmesh.new()
    bmesh.ops.create_uvsphere(bm, u_segments=segments, v_segments=rings, radius=1.0)
    for v in bm.verts:
        v.co = Vector((v.co.x * stretch[0], v.co.y * stretch[1], v.co.z * stretch[2]))
    bm.to_mesh(me)
    bm.free()
    obj = link(bpy.data.objects.new(name, me))
    obj.location = location
    obj.rotation_euler = Euler(rotation)
    obj.scale = scale
    if parent is not None:
        obj.parent = parent
    return obj


def empty_parent(name="rig", location=(0, 5, 0), rotation=(0, 0, 0.7), scale=(2, 2, 2)):
    obj = link(bpy.data.objects.new(name, None))
    obj.location = location
    obj.rotation_euler = Euler(rotation)
    obj.scale = scale
    return obj


def face_centres_local(obj):
    n = len(obj.data.polygons)
    c = np.empty(n * 3)
    obj.data.polygons.foreach_get("center", c)
    return c.reshape(n, 3)


def parts_by_position(obj):
    """head (top), belly (front, lower), left, right: a per-face label 0..3."""
    c = face_centres_local(obj)
    labels = np.where(c[:, 0] < 0, 2, 3)
    labels[c[:, 1] < -0.3] = 1
    labels[c[:, 2] > 0.6] = 0
    return labels.astype(np.int32)


def set_face_maps_3x(obj, labels, names=PART_NAMES):
    for name in names:
        obj.face_maps.new(name=name)
    layers = obj.data.face_maps
    layer = layers[0] if len(layers) else layers.new()
    layer.data.foreach_set("value", np.asarray(labels, np.int32))


def set_converted_attributes(obj, labels, names=PART_NAMES):
    """What Blender 4.0+ makes of face maps: INT face_maps + a BOOLEAN per map."""
    me = obj.data
    a = me.attributes.new("face_maps", "INT", "FACE")
    a.data.foreach_set("value", np.asarray(labels, np.int32))
    for k, name in enumerate(names):
        b = me.attributes.new(name, "BOOLEAN", "FACE")
        b.data.foreach_set("value", np.asarray(labels) == k)


def set_parts(obj, labels):
    """Face maps on 3.x, the converted attributes on 4.x+."""
    if bpy.app.version < (4, 0, 0):
        set_face_maps_3x(obj, labels)
    else:
        set_converted_attributes(obj, labels)


def select(source, targets):
    for o in bpy.context.scene.objects:
        o.select_set(False)
    for t in targets:
        t.select_set(True)
    source.select_set(True)
    bpy.context.view_layer.objects.active = source


def world_arrays(obj):
    bpy.context.view_layer.update()
    me = obj.data
    co = np.empty(len(me.vertices) * 3)
    me.vertices.foreach_get("co", co)
    m = np.array(obj.matrix_world)
    co = co.reshape(-1, 3) @ m[:3, :3].T + m[:3, 3]
    sizes = np.empty(len(me.polygons), np.int32)
    me.polygons.foreach_get("loop_total", sizes)
    idx = np.empty(len(me.loops), np.int32)
    me.loops.foreach_get("vertex_index", idx)
    return co, idx, sizes


def native_labels(source, labels, targets, names=PART_NAMES, **kw):
    """What segtransfer.transfer gives when called directly on the same world-space data."""
    import segtransfer

    src = segtransfer.Mesh(*world_arrays(source))
    meshes = [segtransfer.Mesh(*world_arrays(t)) for t in targets]
    out, report = segtransfer.transfer(src, labels, meshes, names=list(names),
                                       target_names=[t.name for t in targets], **kw)
    return out, report


def int_attr(obj, name):
    a = obj.data.attributes[name]
    v = np.empty(len(obj.data.polygons), np.int32)
    a.data.foreach_get("value", v)
    return v


def bool_attr(obj, name):
    a = obj.data.attributes[name]
    v = np.empty(len(obj.data.polygons), bool)
    a.data.foreach_get("value", v)
    return v


def face_map_index(obj):
    v = np.empty(len(obj.data.polygons), np.int32)
    obj.data.face_maps[0].data.foreach_get("value", v)
    return v


def group_members(obj, name):
    g = obj.vertex_groups[name].index
    return sorted(v.index for v in obj.data.vertices if any(e.group == g for e in v.groups))


def expected_members(obj, labels, part):
    """Vertices of the part's faces."""
    return sorted({v for p in obj.data.polygons if labels[p.index] == part for v in p.vertices})


def _digest(arr) -> str:
    return hashlib.sha1(np.ascontiguousarray(arr).tobytes()).hexdigest()


def snapshot(obj) -> dict:
    """Everything the add-on could write on an object, hashed, to compare before/after."""
    bpy.context.view_layer.update()
    out = {"name": obj.name, "props": sorted(obj.keys()),
           "matrix": [list(r) for r in obj.matrix_world]}
    if obj.type != "MESH":
        return out
    me = obj.data
    co = np.empty(len(me.vertices) * 3)
    me.vertices.foreach_get("co", co)
    out["co"] = _digest(co)
    attrs = {}
    for a in me.attributes:
        n = len(a.data)
        if a.data_type in ("INT", "BOOLEAN", "FLOAT", "INT8"):
            v = np.empty(n, bool if a.data_type == "BOOLEAN" else np.float64)
            a.data.foreach_get("value", v)
            attrs[a.name] = (a.data_type, a.domain, _digest(v))
        else:
            attrs[a.name] = (a.data_type, a.domain)
    out["attributes"] = attrs
    out["vertex_groups"] = [(g.name, g.index) for g in obj.vertex_groups]
    out["weights"] = [[(e.group, round(e.weight, 6)) for e in v.groups] for v in me.vertices]
    out["materials"] = [m.name if m else None for m in me.materials]
    mi = np.empty(len(me.polygons), np.int32)
    me.polygons.foreach_get("material_index", mi)
    out["material_index"] = _digest(mi)
    seams = np.empty(len(me.edges), bool)
    me.edges.foreach_get("use_seam", seams)
    out["seams"] = _digest(seams)
    if bpy.app.version < (4, 0, 0):
        out["face_maps"] = [fm.name for fm in obj.face_maps]
        if len(me.face_maps):
            out["face_map_index"] = _digest(face_map_index(obj))
    return out


def snapshot_all() -> dict:
    return {o.name: snapshot(o) for o in bpy.data.objects}
