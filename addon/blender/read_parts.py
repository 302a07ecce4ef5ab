"""Reading a mesh object's parts and geometry into plain data for the core."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..core import parts as P
from . import bridge
from .write_parts import previous_record


@dataclass
class MeshInput:
    """A mesh object's data as arrays (read on the main thread, used by the worker)."""

    name: str
    positions: np.ndarray  # world space, N x 3
    corners: np.ndarray  # flat vertex index per corner
    sizes: np.ndarray  # corners per polygon
    vertex_count: int
    face_count: int


def mesh_input(obj) -> MeshInput:
    mesh = obj.data
    corners, sizes = bridge.polygons(mesh)
    return MeshInput(obj.name, bridge.world_positions(obj), corners, sizes,
                     len(mesh.vertices), len(mesh.polygons))


def source_data(obj) -> P.SourceData:
    """Every representation's raw per-face data present on the object."""
    mesh = obj.data
    n = len(mesh.polygons)
    names, index = bridge.face_map_data(obj)
    ints = {name: bridge.read_face_attribute(mesh, name)
            for name in bridge.face_attributes(mesh, "INT")}
    bools = {name: bridge.read_face_attribute(mesh, name)
             for name in bridge.face_attributes(mesh, "BOOLEAN")}
    mats = [slot.material.name if slot.material else None for slot in obj.material_slots]
    recorded = previous_record(obj).get("parts")  # the names this add-on wrote here last time
    return P.SourceData(
        face_count=n,
        recorded_parts=[str(x) for x in recorded] if isinstance(recorded, list) else None,
        face_map_names=names or None,
        face_map_index=index,
        int_attributes=ints,
        bool_attributes=bools,
        material_index=bridge.material_indices(mesh) if mats else None,
        material_names=mats or None,
    )


def read_parts(obj, choice: str = P.AUTO, int_attribute: str = "") -> P.Parts:
    """The object's parts (raises parts.PartsError when there are none)."""
    return P.read_source_parts(source_data(obj), choice, int_attribute)


def int_face_attributes(obj) -> list[str]:
    """Visible INT face attributes, for choosing one in the panel."""
    return [n for n in bridge.face_attributes(obj.data, "INT") if not n.startswith(".")]
