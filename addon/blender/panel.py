"""The sidebar panel (3D Viewport > N > SegTransfer)."""

from __future__ import annotations

import bpy

from ..core import native as N
from ..core import parts as P
from . import job as J
from . import read_parts

_describe_cache: dict = {}


def describe_source(obj, props) -> str:
    """'5 parts from face maps (120 faces in none)', cached per mesh state."""
    key = (obj.name, obj.data.name, len(obj.data.polygons), props.part_source,
           props.int_attribute, len(obj.face_maps) if hasattr(obj, "face_maps") else 0,
           len(obj.data.attributes), len(obj.material_slots))
    if _describe_cache.get("key") != key:
        try:
            parts = read_parts.read_parts(obj, props.part_source, props.int_attribute)
            text = f"{len(parts.names)} parts, {P.LABELS[parts.representation].lower()}"
            if parts.unassigned:
                text += f", {parts.unassigned} faces in none"
        except P.PartsError as e:
            text = f"No parts: {e}"
        _describe_cache.update(key=key, text=text)
    return _describe_cache["text"]


class SEGTRANSFER_PT_main(bpy.types.Panel):
    bl_label = "SegTransfer"
    bl_idname = "SEGTRANSFER_PT_main"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "SegTransfer"

    def draw(self, context):
        layout = self.layout
        props = context.scene.segtransfer
        ok, text = N.status(J.ADDON_PACKAGE, J.ADDON_DIR)
        if not ok:
            box = layout.box()
            box.alert = True
            for i, line in enumerate(_wrap(text, 40)):
                box.label(text=line, icon="ERROR" if i == 0 else "BLANK1")
            return

        source = context.active_object
        col = layout.column(align=True)
        if source is None or source.type != "MESH":
            col.label(text="Source: make a mesh active", icon="ERROR")
        else:
            col.label(text=f"Source: {source.name}", icon="OBJECT_DATA")
            col.label(text=describe_source(source, props), icon="BLANK1")
        targets = [o for o in context.selected_objects if o is not source and o.type == "MESH"]
        if targets:
            names = ", ".join(o.name for o in targets[:4]) + (" ..." if len(targets) > 4 else "")
            col.label(text=f"Targets ({len(targets)}): {names}", icon="OUTLINER_OB_MESH")
        else:
            col.label(text="Targets: select them (source last)", icon="INFO")

        layout.prop(props, "part_source")
        if source is not None and source.type == "MESH":
            layout.prop_search(props, "int_attribute", source.data, "attributes")
        layout.prop(props, "method")
        row = layout.row(align=True)
        row.prop(props, "preset")
        layout.prop(props, "samples")
        layout.prop(props, "icp_iterations")
        layout.prop(props, "non_manifold")

        box = layout.box()
        box.label(text="Write")
        box.prop(props, "vertex_groups")
        if props.vertex_groups:
            box.prop(props, "shared_vertices")
        box.prop(props, "materials")
        box.prop(props, "seams")
        box.prop(props, "colour")

        layout.operator("segtransfer.transfer", icon="MOD_DATA_TRANSFER")

        row = layout.row(align=True)
        row.prop(props, "preset_name", text="")
        row.operator("segtransfer.save_preset", text="Save Preset").name = props.preset_name

        layout.prop(props, "show_skeletons")
        if props.overlay_message:
            for line in _wrap(props.overlay_message, 40):
                layout.label(text=line)


def _wrap(text: str, width: int) -> list[str]:
    words, lines, line = text.split(), [], ""
    for w in words:
        if line and len(line) + 1 + len(w) > width:
            lines.append(line)
            line = w
        else:
            line = f"{line} {w}".strip()
    return lines + ([line] if line else [])
