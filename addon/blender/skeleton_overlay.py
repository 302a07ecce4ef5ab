"""'Show skeletons': both skeletons and their correspondence as temporary curve objects in a
collection (matched links share a colour), to see why a transfer went the way it did.

The skeletons come from the native skeleton method. Until the module has it
(``"skeleton" in segtransfer.methods()`` and ``segtransfer.skeleton_correspondence``), the
toggle says so instead of drawing.
"""

from __future__ import annotations

import bpy
import numpy as np

from ..core import write_plan as W
from . import job as J
from . import read_parts

COLLECTION = "SegTransfer skeletons"
NEEDS = ("Show skeletons needs the skeleton method, which this build of the segtransfer "
         "module does not have yet (it has: {methods})")


def unavailable_reason(module) -> str | None:
    methods = list(module.methods())
    if "skeleton" not in methods or not hasattr(module, "skeleton_correspondence"):
        return NEEDS.format(methods=", ".join(methods) or "none")
    return None


def hide() -> None:
    coll = bpy.data.collections.get(COLLECTION)
    if coll is None:
        return
    for obj in list(coll.objects):
        data = obj.data
        bpy.data.objects.remove(obj, do_unlink=True)
        if data is not None and data.users == 0:
            bpy.data.curves.remove(data)
    bpy.data.collections.remove(coll)


def _material(index: int):
    name = f"SegTransfer link {index}" if index >= 0 else "SegTransfer link (unmatched)"
    mat = bpy.data.materials.get(name) or bpy.data.materials.new(name)
    mat.diffuse_color = W.part_colour(index)
    return mat


def draw_skeleton(collection, name: str, nodes, links, link_match, matrix=None):
    """A curve object: one poly spline per link (a chain of node indices, end to end), coloured
    by the match group in ``link_match`` (-1 = unmatched, grey)."""
    nodes = np.asarray(nodes, dtype=float).reshape(-1, 3)
    curve = bpy.data.curves.new(name, "CURVE")
    curve.dimensions = "3D"
    curve.bevel_depth = 0.01 * float(np.ptp(nodes, axis=0).max() if len(nodes) else 1.0)
    groups = sorted({int(m) for m in link_match})
    for g in groups:
        curve.materials.append(_material(g))
    for chain, m in zip(links, link_match):
        chain = [int(n) for n in chain]
        if len(chain) < 2:
            continue
        spline = curve.splines.new("POLY")
        spline.points.add(len(chain) - 1)
        for point, n in zip(spline.points, chain):
            point.co = (*nodes[n], 1.0)
        spline.material_index = groups.index(int(m))
    obj = bpy.data.objects.new(name, curve)
    obj.show_in_front = True
    collection.objects.link(obj)
    return obj


def show(context) -> str:
    """Draws the skeletons of the active source and the selected targets; returns a message
    for the panel (empty when drawn)."""
    module = J.native()
    reason = unavailable_reason(module)
    if reason:
        return reason
    hide()
    source = context.active_object
    targets = [o for o in context.selected_objects if o is not source and o.type == "MESH"]
    if source is None or source.type != "MESH" or not targets:
        return "Show skeletons: make the source active and select targets"
    coll = bpy.data.collections.new(COLLECTION)
    context.scene.collection.children.link(coll)
    context.view_layer.update()
    src = read_parts.mesh_input(source)
    source_mesh = module.Mesh(src.positions, src.corners, src.sizes)
    for target in targets:
        t = read_parts.mesh_input(target)
        result = module.skeleton_correspondence(source_mesh,
                                                module.Mesh(t.positions, t.corners, t.sizes))
        # One colour per matched pair: the group of a pair is its source link's index.
        source_groups = [i if m >= 0 else -1 for i, m in enumerate(result["source_link_match"])]
        draw_skeleton(coll, f"skeleton {source.name}", result["source_nodes"],
                      result["source_links"], source_groups)
        draw_skeleton(coll, f"skeleton {target.name}", result["target_nodes"],
                      result["target_links"], result["target_link_match"])
    return ""


def toggle(context, on: bool) -> None:
    props = context.scene.segtransfer
    if not on:
        hide()
        props.overlay_message = ""
        return
    try:
        props.overlay_message = show(context)
    except J.JobError as e:
        props.overlay_message = e.message.text
    except Exception as e:  # noqa: BLE001 - shown in the panel, never breaks the UI
        props.overlay_message = f"Show skeletons failed: {e}"
