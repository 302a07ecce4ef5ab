"""The parts model: a per-face label array plus part names, read from plain data.

A source mesh can carry its parts in several representations. The Blender layer reads the
raw data of each one that is present (plain lists / NumPy arrays, no bpy objects) into a
:class:`SourceData`; :func:`read_source_parts` then picks one in the documented order
(or the one the user asked for) and returns :class:`Parts`.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

import numpy as np

# Representations, in the order they are tried when the choice is AUTO.
FACE_MAPS = "FACE_MAPS"  # Blender 3.x face maps (object names + one index layer)
ATTRIBUTES = "ATTRIBUTES"  # 4.x/5.x converted face maps: INT `face_maps` + BOOLEAN per map
INT_ATTRIBUTE = "INT_ATTRIBUTE"  # a chosen INT face attribute (value = part)
FACE_SETS = "FACE_SETS"  # sculpt face sets (`.sculpt_face_set`)
MATERIALS = "MATERIALS"  # one part per used material slot
AUTO = "AUTO"

ORDER = (FACE_MAPS, ATTRIBUTES, INT_ATTRIBUTE, FACE_SETS, MATERIALS)

LABELS = {
    AUTO: "Automatic",
    FACE_MAPS: "Face maps (3.x)",
    ATTRIBUTES: "Face map attributes",
    INT_ATTRIBUTE: "Integer attribute",
    FACE_SETS: "Sculpt face sets",
    MATERIALS: "Material slots",
}

FACE_MAP_ATTRIBUTE = "face_maps"  # the INT attribute Blender 4.0 converts face maps into
FACE_SET_ATTRIBUTE = ".sculpt_face_set"
_TEMP_FACE_MAP = re.compile(r"^\.temp_face_map_(\d+)$")

#: Attribute names Blender itself gives meaning to (3.4 to 5.0, every domain), besides every
#: hidden ``.``-prefixed name (``.select_poly``, ``.hide_poly``, ``.edge_verts``, ...). A part
#: is never named after one of these when reading, and never written under one (a BOOLEAN
#: ``sharp_face`` would change the shading, ``.select_poly`` the selection, ``position`` or
#: ``material_index`` cannot even be replaced by a BOOLEAN).
BLENDER_ATTRIBUTES = frozenset({
    "position", "normal", "material_index", "sharp_face", "sharp_edge", "shade_smooth",
    "crease", "crease_vert", "crease_edge", "bevel_weight_vert", "bevel_weight_edge",
    "id", "radius", "velocity", "resolution", "curve_type", "cyclic", "tilt", "UVMap",
    "sculpt_mask", FACE_MAP_ATTRIBUTE,
})


def is_blender_attribute(name: str) -> bool:
    """True for a name Blender reserves (:data:`BLENDER_ATTRIBUTES`) or hides (``.`` prefix)."""
    return name.startswith(".") or name in BLENDER_ATTRIBUTES


class PartsError(ValueError):
    """The source has no usable parts (the message says what was looked for)."""


@dataclass
class Parts:
    """Per-face labels (int32, -1 = none) and the names of the parts, in order."""

    labels: np.ndarray
    names: list[str]
    representation: str
    #: what each part was in the source representation: face-map index, attribute value,
    #: face-set id or material slot index (written back the same way on targets)
    values: list[int] = field(default_factory=list)
    #: INT_ATTRIBUTE: the attribute's name
    attribute: str | None = None
    #: MATERIALS: per part, the name of the source material (None for an empty slot)
    materials: list[str | None] = field(default_factory=list)
    #: things worth telling the user (empty face maps skipped, names recovered, ...)
    notes: list[str] = field(default_factory=list)

    @property
    def face_count(self) -> int:
        return int(len(self.labels))

    @property
    def unassigned(self) -> int:
        return int(np.count_nonzero(self.labels < 0))

    def faces_per_part(self) -> list[int]:
        counts = np.bincount(self.labels[self.labels >= 0], minlength=len(self.names))
        return [int(c) for c in counts]


@dataclass
class SourceData:
    """Raw per-face data of a mesh, one optional field per representation.

    ``face_count`` is the number of polygons; every array has that length.
    """

    face_count: int
    #: part names this add-on wrote on the object last time (its record), by dense index: names
    #: the converted face maps whose BOOLEAN had to be hidden as ``.temp_face_map_<k>``
    recorded_parts: list[str] | None = None
    #: FACE_MAPS: names of obj.face_maps and the per-face index layer (-1 = none)
    face_map_names: list[str] | None = None
    face_map_index: object | None = None
    #: INT face attributes by name (includes `face_maps` and `.sculpt_face_set`)
    int_attributes: dict[str, object] = field(default_factory=dict)
    #: BOOLEAN face attributes by name, in the mesh's attribute order
    bool_attributes: dict[str, object] = field(default_factory=dict)
    #: MATERIALS: per-face material_index and per-slot material names (None = empty slot)
    material_index: object | None = None
    material_names: list[str | None] | None = None


def _as_labels(values, face_count: int, what: str) -> np.ndarray:
    arr = np.asarray(values, dtype=np.int64).reshape(-1)
    if arr.shape[0] != face_count:
        raise PartsError(f"{what} has {arr.shape[0]} entries for {face_count} faces")
    return arr


def _compact(raw: np.ndarray, keys: list[int], names: list[str]) -> tuple[np.ndarray, list[int], list[str]]:
    """Maps each key in ``keys`` (in that order) to 0..n-1, everything else to -1, dropping keys
    that no face uses."""
    used = set(np.unique(raw).tolist())
    out = np.full(raw.shape[0], -1, dtype=np.int32)
    kept_keys, kept_names = [], []
    for key, name in zip(keys, names):
        if key not in used:
            continue
        out[raw == key] = len(kept_keys)
        kept_keys.append(key)
        kept_names.append(name)
    return out, kept_keys, kept_names


def unique_names(names: list[str]) -> list[str]:
    """Makes names unique the way Blender does (``name.001``), keeping the first as it is."""
    seen: set[str] = set()
    out = []
    for name in names:
        candidate, n = name, 0
        while candidate in seen:
            n += 1
            candidate = f"{name}.{n:03d}"
        seen.add(candidate)
        out.append(candidate)
    return out


def parts_from_face_maps(names: list[str], index, face_count: int) -> Parts:
    """Blender 3.x face maps: ``names`` of obj.face_maps, ``index`` the per-face layer."""
    raw = _as_labels(index, face_count, "the face map layer")
    labels, keys, kept = _compact(raw, list(range(len(names))), list(names))
    notes = [f"face map '{names[k]}' has no faces; skipped" for k in range(len(names)) if k not in keys]
    return Parts(labels, kept, FACE_MAPS, values=keys, notes=notes)


def parts_from_converted_face_maps(index, booleans: dict[str, object], face_count: int,
                                   recorded: list[str] | None = None) -> Parts:
    """Blender 4.x/5.x converted face maps (or our own earlier output): the INT ``face_maps``
    attribute holds the former face-map index; the BOOLEAN attribute that is true on exactly
    the faces of index k carries its name. Blender's own attributes (``.select_poly`` when all
    faces are selected, ``sharp_face``, ...) never name a part. A name that clashed on
    conversion became a hidden ``.temp_face_map_<n>``: its name is the ``recorded`` one (this
    add-on's record of what it wrote) or ``face_map_<k>``; an index without a BOOLEAN gets
    ``face_map_<k>``."""
    raw = _as_labels(index, face_count, f"the '{FACE_MAP_ATTRIBUTE}' attribute")
    present = sorted(int(v) for v in np.unique(raw) if v >= 0)
    names_by_key: dict[int, str] = {}
    notes: list[str] = []
    for name, values in booleans.items():
        temp = _TEMP_FACE_MAP.match(name)
        if is_blender_attribute(name) and not temp:
            continue
        mask = np.asarray(values, dtype=bool).reshape(-1)
        if mask.shape[0] != face_count or not mask.any():
            continue
        keys = np.unique(raw[mask])
        if len(keys) != 1 or keys[0] < 0:
            continue
        key = int(keys[0])
        if key in names_by_key or not np.array_equal(mask, raw == key):
            continue
        if temp and recorded and 0 <= key < len(recorded) and recorded[key]:
            names_by_key[key] = recorded[key]
        elif temp:
            names_by_key[key] = f"face_map_{key}"
            notes.append(f"face map {key} was renamed '{name}' by Blender (its name clashed "
                         f"with another attribute); called it 'face_map_{key}'")
        else:
            names_by_key[key] = name
    names = []
    for key in present:
        if key not in names_by_key:
            names_by_key[key] = f"face_map_{key}"
            notes.append(f"face map {key} has no named attribute; called it 'face_map_{key}'")
        names.append(names_by_key[key])
    labels, keys, kept = _compact(raw, present, unique_names(names))
    return Parts(labels, kept, ATTRIBUTES, values=keys, notes=notes)


def parts_from_int_attribute(values, name: str, face_count: int, *, none_below: int = 0,
                             representation: str = INT_ATTRIBUTE,
                             label: str | None = None) -> Parts:
    """A chosen INT face attribute: one part per distinct value >= ``none_below`` (smaller values
    mean "no part"), in increasing order, named ``<label> <value>``."""
    raw = _as_labels(values, face_count, f"the '{name}' attribute")
    keys = sorted(int(v) for v in np.unique(raw) if v >= none_below)
    prefix = label if label is not None else name
    labels, keys, kept = _compact(raw, keys, [f"{prefix} {k}" for k in keys])
    return Parts(labels, kept, representation, values=keys, attribute=name)


def parts_from_face_sets(values, face_count: int) -> Parts:
    """Sculpt face sets (``.sculpt_face_set``): one part per face-set id (ids are >= 1, 0 means
    none), named ``Face Set <id>``."""
    # Blender 3.x stores a hidden face's set as the negative id: it is still in that set.
    values = np.abs(_as_labels(values, face_count, f"the '{FACE_SET_ATTRIBUTE}' attribute"))
    return parts_from_int_attribute(values, FACE_SET_ATTRIBUTE, face_count, none_below=1,
                                    representation=FACE_SETS, label="Face Set")


def parts_from_materials(material_index, material_names: list[str | None], face_count: int) -> Parts:
    """Material slots: one part per slot that faces use, named after its material (an empty
    slot: ``slot <i>``). Indices past the last slot count as the last slot, as Blender draws."""
    if not material_names:
        raise PartsError("the mesh has no material slots")
    raw = _as_labels(material_index, face_count, "material_index")
    raw = np.clip(raw, 0, len(material_names) - 1)
    names = [n if n else f"slot {i}" for i, n in enumerate(material_names)]
    labels, keys, kept = _compact(raw, list(range(len(names))), unique_names(names))
    return Parts(labels, kept, MATERIALS, values=keys,
                 materials=[material_names[k] for k in keys])


def available(data: SourceData, int_attribute: str = "") -> list[str]:
    """The representations present on the mesh (with at least one face in a part), in order."""
    out = []
    for rep in ORDER:
        try:
            parts = _read(data, rep, int_attribute)
        except PartsError:
            continue
        if parts.names:
            out.append(rep)
    return out


def _read(data: SourceData, rep: str, int_attribute: str) -> Parts:
    n = data.face_count
    if rep == FACE_MAPS:
        if not data.face_map_names or data.face_map_index is None:
            raise PartsError("the object has no face maps")
        return parts_from_face_maps(data.face_map_names, data.face_map_index, n)
    if rep == ATTRIBUTES:
        if FACE_MAP_ATTRIBUTE not in data.int_attributes:
            raise PartsError(f"the mesh has no INT face attribute '{FACE_MAP_ATTRIBUTE}'")
        return parts_from_converted_face_maps(data.int_attributes[FACE_MAP_ATTRIBUTE],
                                              data.bool_attributes, n, data.recorded_parts)
    if rep == INT_ATTRIBUTE:
        if not int_attribute:
            raise PartsError("no integer attribute chosen")
        if int_attribute not in data.int_attributes:
            raise PartsError(f"the mesh has no INT face attribute '{int_attribute}'")
        return parts_from_int_attribute(data.int_attributes[int_attribute], int_attribute, n)
    if rep == FACE_SETS:
        if FACE_SET_ATTRIBUTE not in data.int_attributes:
            raise PartsError("the mesh has no sculpt face sets")
        return parts_from_face_sets(data.int_attributes[FACE_SET_ATTRIBUTE], n)
    if rep == MATERIALS:
        if data.material_index is None:
            raise PartsError("the mesh has no material slots")
        return parts_from_materials(data.material_index, data.material_names or [], n)
    raise PartsError(f"unknown part representation '{rep}'")


def read_source_parts(data: SourceData, choice: str = AUTO, int_attribute: str = "") -> Parts:
    """The source's parts: from ``choice``, or with AUTO from the first representation in
    :data:`ORDER` that has parts. Raises :class:`PartsError` saying what was looked for."""
    if data.face_count == 0:
        raise PartsError("the mesh has no faces")
    if choice != AUTO:
        parts = _read(data, choice, int_attribute)
        if not parts.names:
            raise PartsError(f"no face is in a part ({LABELS.get(choice, choice).lower()})")
        return parts
    tried = []
    for rep in ORDER:
        if rep == INT_ATTRIBUTE and not int_attribute:
            continue
        try:
            parts = _read(data, rep, int_attribute)
        except PartsError as e:
            tried.append(str(e))
            continue
        if parts.names:
            return parts
        tried.append(f"{LABELS[rep].lower()}: no face is in a part")
    raise PartsError("no parts found (looked for face maps, face map attributes"
                     + (f", the attribute '{int_attribute}'" if int_attribute else "")
                     + ", sculpt face sets and material slots)")
