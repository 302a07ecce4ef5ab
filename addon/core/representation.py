"""Which representation the targets get: the one the source used, for this Blender."""

from __future__ import annotations

from dataclasses import dataclass

from . import parts as P


@dataclass(frozen=True)
class WriteChoice:
    """What to write on every target (besides the optional extras)."""

    representation: str  # one of parts.FACE_MAPS, ATTRIBUTES, INT_ATTRIBUTE, FACE_SETS, MATERIALS
    attribute: str | None = None  # the INT attribute written (INT_ATTRIBUTE, FACE_SETS, ATTRIBUTES)


def choose_write(parts: P.Parts, blender_version: tuple[int, ...]) -> WriteChoice:
    """The same representation as the source. Face maps exist only before Blender 4.0: from
    4.0 on they are written as Blender converts them (INT ``face_maps`` + BOOLEAN per part)."""
    rep = parts.representation
    if rep == P.FACE_MAPS:
        if tuple(blender_version[:1]) >= (4,):
            return WriteChoice(P.ATTRIBUTES, P.FACE_MAP_ATTRIBUTE)
        return WriteChoice(P.FACE_MAPS)
    if rep == P.ATTRIBUTES:
        return WriteChoice(P.ATTRIBUTES, P.FACE_MAP_ATTRIBUTE)
    if rep == P.INT_ATTRIBUTE:
        return WriteChoice(P.INT_ATTRIBUTE, parts.attribute)
    if rep == P.FACE_SETS:
        return WriteChoice(P.FACE_SETS, P.FACE_SET_ATTRIBUTE)
    if rep == P.MATERIALS:
        return WriteChoice(P.MATERIALS)
    raise ValueError(f"unknown representation '{rep}'")


def stored_values(parts: P.Parts, labels, choice: WriteChoice):
    """Per-face values to store for ``labels`` (0..n-1, -1 none) in the chosen representation:
    the source's own face-map index / attribute value / face-set id / slot, so that a target
    reads back exactly like the source. Faces with no part get -1 (face maps, attributes),
    0 (face sets: none) or slot 0 (materials)."""
    import numpy as np

    labels = np.asarray(labels, dtype=np.int64)
    if choice.representation in (P.FACE_MAPS, P.ATTRIBUTES, P.MATERIALS):
        # written densely: part k is face map k / attribute value k / slot k on the target
        lut = np.arange(len(parts.names), dtype=np.int64)
        none = 0 if choice.representation == P.MATERIALS else -1
    else:
        lut = np.asarray(parts.values, dtype=np.int64)
        none = 0 if choice.representation == P.FACE_SETS else -1
    out = np.full(labels.shape[0], none, dtype=np.int32)
    ok = labels >= 0
    out[ok] = lut[labels[ok]]
    return out


def part_attribute_names(names: list[str], taken=()) -> list[str]:
    """The BOOLEAN face attribute written for each part (ATTRIBUTES): the part's name, except
    where that is Blender's own (``position``, ``.select_poly``, ...: parts.is_blender_attribute)
    or already used by an attribute of the target this add-on did not write (``taken``, e.g. a
    UV map): then the hidden ``.temp_face_map_<k>``, as Blender's own face-map conversion does
    on a clash. The real name stays in the object's record, which reads it back."""
    taken = set(taken)
    return [f".temp_face_map_{k}" if P.is_blender_attribute(name) or name in taken else name
            for k, name in enumerate(names)]


def vertex_group_names(names: list[str]) -> list[str]:
    """The vertex group written for each part: its name, or ``part <name>`` where the name is
    Blender's own (a vertex group shares the attribute namespace in geometry nodes and would
    shadow or be shadowed by ``position`` or ``.select_poly``); unique, Blender style."""
    out = [f"part {name}" if P.is_blender_attribute(name) else name for name in names]
    return P.unique_names(out)
