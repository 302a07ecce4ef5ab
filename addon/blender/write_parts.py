"""Writing transferred parts onto a target object, replacing what an earlier run wrote.

Everything is computed first (pure NumPy, core.write_plan), then written; a target whose
transfer failed is never passed here, so it stays exactly as it was.
"""

from __future__ import annotations

import json
from dataclasses import dataclass

import bpy
import numpy as np

from ..core import parts as P
from ..core import representation as R
from ..core import write_plan as W
from . import bridge

RECORD = "segtransfer"  # object custom property: what the last run wrote (JSON)
COLOUR_ATTRIBUTE = "segtransfer_parts"
MATERIAL_PREFIX = "SegTransfer "


class WriteError(RuntimeError):
    pass


@dataclass
class WriteSettings:
    vertex_groups: bool = True
    shared: str = W.BOTH
    materials: bool = False
    seams: bool = False
    colour: bool = False


def previous_record(obj) -> dict:
    try:
        return json.loads(obj.get(RECORD, "") or "{}")
    except (TypeError, ValueError):
        return {}


def _part_material(name: str, colour) -> bpy.types.Material:
    full = MATERIAL_PREFIX + name
    mat = bpy.data.materials.get(full)
    if mat is None:
        mat = bpy.data.materials.new(full)
    mat.diffuse_color = colour
    return mat


def _remove_previous(obj, prev: dict, group_names: list[str]) -> None:
    mesh = obj.data
    for name in set(prev.get("vertex_groups", [])) | set(group_names):
        vg = obj.vertex_groups.get(name)
        if vg is not None:
            obj.vertex_groups.remove(vg)
    for name in prev.get("attributes", []):
        bridge.remove_attribute(mesh, name)
    if prev.get("colour"):
        bridge.remove_attribute(mesh, prev["colour"])
    if prev.get("face_maps") and bridge.HAS_FACE_MAPS:
        for fm in list(obj.face_maps):
            obj.face_maps.remove(fm)
    seam_edges = [e for e in prev.get("seam_edges", []) if e < len(mesh.edges)]
    if seam_edges:
        seams = bridge.edge_seams(mesh)
        seams[seam_edges] = False
        bridge.set_edge_seams(mesh, seams)


def write_target(obj, labels, parts: P.Parts, choice: R.WriteChoice,
                 settings: WriteSettings) -> dict:
    """Writes ``labels`` (one per polygon, 0..n-1 indexing ``parts.names``, -1 none) onto
    ``obj``; returns the record of what was written (also kept on the object)."""
    mesh = obj.data
    labels = np.asarray(labels, dtype=np.int32)
    if labels.shape[0] != len(mesh.polygons):
        raise WriteError(f"the mesh has {len(mesh.polygons)} faces now, {labels.shape[0]} when "
                         "it was read (edited during the transfer?)")
    names = list(parts.names)
    k = len(names)
    if choice.representation == P.FACE_MAPS and not bridge.HAS_FACE_MAPS:
        raise WriteError("face maps do not exist in this Blender")
    if choice.representation == P.MATERIALS and parts.materials:
        missing = [m for m in parts.materials if m and m not in bpy.data.materials]
        if missing:
            raise WriteError(f"the source's material '{missing[0]}' is gone")

    # compute everything before touching the object
    values = R.stored_values(parts, labels, choice)
    corners, sizes = bridge.polygons(mesh)
    groups = (W.vertex_group_members(labels, corners, sizes, k, len(mesh.vertices),
                                     settings.shared) if settings.vertex_groups else None)
    border = None
    if settings.seams:
        border = W.border_edges(labels, bridge.corner_edges(mesh), sizes, len(mesh.edges))
    colours = W.corner_colours(labels, sizes, k) if settings.colour else None

    group_names = R.vertex_group_names(names)
    prev = previous_record(obj)
    _remove_previous(obj, prev, group_names)
    record: dict = {"representation": choice.representation, "parts": names,
                    "attributes": [], "vertex_groups": []}

    rep = choice.representation
    if rep == P.FACE_MAPS:
        bridge.write_face_maps(obj, names, values)
        record["face_maps"] = True
    elif rep == P.ATTRIBUTES:
        bridge.write_face_attribute(mesh, P.FACE_MAP_ATTRIBUTE, "INT", values)
        record["attributes"].append(P.FACE_MAP_ATTRIBUTE)
        # never over Blender's own attributes or the target's other ones (UV maps, ...)
        taken = {a.name for a in mesh.attributes} - {P.FACE_MAP_ATTRIBUTE}
        for i, name in enumerate(R.part_attribute_names(names, taken)):
            bridge.write_face_attribute(mesh, name, "BOOLEAN", labels == i)
            record["attributes"].append(name)
    elif rep in (P.INT_ATTRIBUTE, P.FACE_SETS):
        bridge.write_face_attribute(mesh, choice.attribute, "INT", values)
        record["attributes"].append(choice.attribute)

    if rep == P.MATERIALS or settings.materials:
        if rep == P.MATERIALS:
            mats = [bpy.data.materials.get(m) if m else None for m in parts.materials]
            index = values
        else:
            mats = [_part_material(n, c) for n, c in zip(names, W.part_colours(names))]
            index = labels.copy()
            if np.any(index < 0):
                mats.append(_part_material("(none)", W.part_colour(-1)))
                index[index < 0] = len(mats) - 1
        mesh.materials.clear()
        for m in mats:
            mesh.materials.append(m)
        bridge.set_material_indices(mesh, index)
        record["materials"] = True

    if groups is not None:
        for name, members in zip(group_names, groups):
            vg = obj.vertex_groups.new(name=name)
            if len(members):
                vg.add(members.tolist(), 1.0, "REPLACE")
            record["vertex_groups"].append(vg.name)

    if border is not None:
        old = bridge.edge_seams(mesh)
        new_edges = np.nonzero(border & ~old)[0]
        bridge.set_edge_seams(mesh, old | border)
        record["seam_edges"] = new_edges.tolist()

    if colours is not None:
        bridge.write_corner_colours(mesh, COLOUR_ATTRIBUTE, colours)
        record["colour"] = COLOUR_ATTRIBUTE

    obj[RECORD] = json.dumps(record)
    mesh.update()
    return record
