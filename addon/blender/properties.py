"""The panel's settings, stored on the scene (``scene.segtransfer``)."""


import bpy
from bpy.props import BoolProperty, EnumProperty, IntProperty, StringProperty

from ..core import native as N
from ..core import parts as P
from ..core import write_plan as W
from . import job as J
from . import write_parts

# Blender keeps only pointers to dynamic enum strings: hold them here.
_items_cache: dict[str, list] = {}


def _method_items(self, context):
    try:
        methods = list(N.load(J.ADDON_PACKAGE, J.ADDON_DIR).methods())
    except N.NativeMissing:
        methods = []
    items = [("PRESET", "From preset", "The method the preset names")]
    items += [(m, m.capitalize(), f"The '{m}' method") for m in methods]
    _items_cache["method"] = items
    return items


def _preset_items(self, context):
    items = [(p.name, p.label + (" (user)" if p.user else ""), p.description or p.name)
             for p in J.all_presets()]
    if not items:
        items = [("default", "Default", "The built-in defaults")]
    _items_cache["preset"] = items
    return items


def _toggle_skeletons(self, context):
    from . import skeleton_overlay

    skeleton_overlay.toggle(context, self.show_skeletons)


class SEGTRANSFER_PG_settings(bpy.types.PropertyGroup):
    part_source: EnumProperty(
        name="Parts from",
        description="Where the source's parts are read from",
        items=[(k, P.LABELS[k], "") for k in (P.AUTO,) + P.ORDER],
        default=P.AUTO,
    )
    int_attribute: StringProperty(
        name="Attribute",
        description="An INT face attribute whose values are the parts (tried after the face "
        "maps when Parts from is Automatic)",
    )
    method: EnumProperty(name="Method", items=_method_items,
                         description="The transfer method")
    preset: EnumProperty(name="Preset", items=_preset_items,
                         description="Options for a kind of shape (presets/*.json and yours)")
    samples: IntProperty(name="Samples", min=0, soft_max=20000, default=0,
                         description="Surface samples per mesh for the alignment "
                         "(0 = the preset's value)")
    icp_iterations: IntProperty(name="ICP iterations", min=0, soft_max=200, default=0,
                                description="Alignment refinement iterations (0 = the preset's)")
    non_manifold: EnumProperty(
        name="Non-manifold",
        items=[("PRESET", "From preset", ""), ("ALLOW", "Allow", "Accept with a warning"),
               ("REFUSE", "Refuse", "Refuse non-manifold meshes")],
        default="PRESET",
        description="What to do with non-manifold edges and vertices",
    )
    vertex_groups: BoolProperty(name="Vertex groups", default=True,
                                description="One vertex group per part, for rigging")
    shared_vertices: EnumProperty(
        name="Shared vertices",
        items=[(W.BOTH, "In both", "A vertex on a part border is in both groups"),
               (W.LARGER, "Larger part", "Only in the group of the part with most of its faces")],
        default=W.BOTH,
    )
    materials: BoolProperty(name="Material slots", default=False,
                            description="A material slot per part (replaces the targets' slots)")
    seams: BoolProperty(name="Seams on borders", default=False,
                        description="Mark the part borders as UV seams")
    colour: BoolProperty(name="Colour attribute", default=False,
                         description="A colour attribute showing the parts")
    preset_name: StringProperty(name="Name", description="Name of the preset to save")
    show_skeletons: BoolProperty(name="Show skeletons", default=False, update=_toggle_skeletons,
                                 description="Draw both skeletons and their correspondence")
    overlay_message: StringProperty()


def settings_from(props) -> J.Settings:
    options: dict = {}
    align = {}
    if props.samples:
        align["samples"] = props.samples
    if props.icp_iterations:
        align["icp_iterations"] = props.icp_iterations
    if align:
        options["align"] = align
    if props.non_manifold != "PRESET":
        options["intake"] = {"allow_non_manifold": props.non_manifold == "ALLOW"}
    method = props.method if props.method != "PRESET" else ""
    return J.Settings(
        part_source=props.part_source,
        int_attribute=props.int_attribute,
        method=method,
        preset=props.preset,
        options=options,
        write=write_parts.WriteSettings(
            vertex_groups=props.vertex_groups, shared=props.shared_vertices,
            materials=props.materials, seams=props.seams, colour=props.colour),
    )


def register():
    bpy.types.Scene.segtransfer = bpy.props.PointerProperty(type=SEGTRANSFER_PG_settings)


def unregister():
    del bpy.types.Scene.segtransfer
