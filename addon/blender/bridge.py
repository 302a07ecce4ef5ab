"""The only bpy <-> NumPy bridge: bulk reads and writes with foreach_get / foreach_set."""

from __future__ import annotations

import bpy
import numpy as np

HAS_FACE_MAPS = bpy.app.version < (4, 0, 0)  # obj.face_maps / mesh.face_maps exist


def _get(collection, attr: str, count: int, dtype, width: int = 1) -> np.ndarray:
    out = np.empty(count * width, dtype=dtype)
    collection.foreach_get(attr, out)
    return out if width == 1 else out.reshape(count, width)


def world_positions(obj) -> np.ndarray:
    """Vertex positions of the mesh data (no modifiers) in world space, float64 N x 3.
    The caller updates the view layer first (matrix_world is stale until then)."""
    mesh = obj.data
    co = _get(mesh.vertices, "co", len(mesh.vertices), np.float64, 3)
    m = np.array(obj.matrix_world, dtype=np.float64)
    with np.errstate(invalid="ignore", over="ignore"):
        world = co @ m[:3, :3].T + m[:3, 3]
    # a NaN or inf would spread over every axis (NaN * 0): such a vertex keeps its local
    # coordinates, so the intake's message names the axis that is bad in the data
    bad = ~np.isfinite(co).all(axis=1)
    world[bad] = co[bad]
    return world


def polygons(mesh) -> tuple[np.ndarray, np.ndarray]:
    """(corner vertex indices flat, corners per polygon), int32."""
    sizes = _get(mesh.polygons, "loop_total", len(mesh.polygons), np.int32)
    corners = _get(mesh.loops, "vertex_index", len(mesh.loops), np.int32)
    return corners, sizes


def corner_edges(mesh) -> np.ndarray:
    return _get(mesh.loops, "edge_index", len(mesh.loops), np.int32)


def loop_starts(mesh) -> np.ndarray:
    return _get(mesh.polygons, "loop_start", len(mesh.polygons), np.int32)


def material_indices(mesh) -> np.ndarray:
    return _get(mesh.polygons, "material_index", len(mesh.polygons), np.int32)


def set_material_indices(mesh, values) -> None:
    mesh.polygons.foreach_set("material_index", np.ascontiguousarray(values, dtype=np.int32))


def face_attributes(mesh, data_type: str) -> list[str]:
    """Names of the FACE-domain attributes of a type, in the mesh's order (hidden included)."""
    return [a.name for a in mesh.attributes if a.domain == "FACE" and a.data_type == data_type]


def read_face_attribute(mesh, name: str):
    attr = mesh.attributes.get(name)
    if attr is None or attr.domain != "FACE":
        return None
    if attr.data_type == "INT":
        return _get(attr.data, "value", len(mesh.polygons), np.int32)
    if attr.data_type == "BOOLEAN":
        return _get(attr.data, "value", len(mesh.polygons), bool)
    return None


def write_face_attribute(mesh, name: str, data_type: str, values) -> None:
    """Creates or replaces a FACE attribute (a same-named attribute of another kind goes)."""
    attr = mesh.attributes.get(name)
    if attr is not None and (attr.domain != "FACE" or attr.data_type != data_type):
        mesh.attributes.remove(attr)
        attr = None
    if attr is None:
        attr = mesh.attributes.new(name, data_type, "FACE")
    dtype = bool if data_type == "BOOLEAN" else np.int32
    attr.data.foreach_set("value", np.ascontiguousarray(values, dtype=dtype))


def remove_attribute(mesh, name: str) -> None:
    attr = mesh.attributes.get(name)
    if attr is not None:
        mesh.attributes.remove(attr)


def face_map_data(obj) -> tuple[list[str], np.ndarray | None]:
    """Blender 3.x face maps: names on the object, per-face index (-1 = none) on the mesh."""
    if not HAS_FACE_MAPS:
        return [], None
    names = [fm.name for fm in obj.face_maps]
    layers = obj.data.face_maps
    if not names or len(layers) == 0:
        return names, None
    return names, _get(layers[0].data, "value", len(obj.data.polygons), np.int32)


def write_face_maps(obj, names: list[str], index) -> None:
    """Replaces the object's face maps by ``names`` with the per-face ``index``."""
    for fm in list(obj.face_maps):
        obj.face_maps.remove(fm)
    for name in names:
        obj.face_maps.new(name=name)
    layers = obj.data.face_maps
    layer = layers[0] if len(layers) else layers.new()
    layer.data.foreach_set("value", np.ascontiguousarray(index, dtype=np.int32))


def write_corner_colours(mesh, name: str, rgba_flat) -> None:
    """A FLOAT_COLOR attribute on the face corners (for viewing; made the active colour)."""
    old = mesh.attributes.get(name)
    if old is not None:
        mesh.attributes.remove(old)
    attr = mesh.color_attributes.new(name, "FLOAT_COLOR", "CORNER")
    attr.data.foreach_set("color", np.ascontiguousarray(rgba_flat, dtype=np.float32))
    try:
        mesh.color_attributes.active_color = attr
    except (AttributeError, TypeError):
        pass


def edge_seams(mesh) -> np.ndarray:
    return _get(mesh.edges, "use_seam", len(mesh.edges), bool)


def set_edge_seams(mesh, values) -> None:
    mesh.edges.foreach_set("use_seam", np.ascontiguousarray(values, dtype=bool))
