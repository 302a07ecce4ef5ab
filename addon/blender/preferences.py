"""Add-on preferences: where user presets go, console detail, the native module's state."""


import bpy
from bpy.props import BoolProperty, StringProperty

from ..core import native as N
from . import job as J


class SEGTRANSFER_AP_preferences(bpy.types.AddonPreferences):
    bl_idname = J.ADDON_PACKAGE

    user_presets_dir: StringProperty(
        name="User presets folder", subtype="DIR_PATH",
        description="Where saved presets go (empty: Blender's user presets folder)")
    console_detail: BoolProperty(
        name="Report detail in the console", default=True,
        description="Print every target's parts, warnings and seconds to the console")

    def draw(self, context):
        layout = self.layout
        ok, text = N.status(J.ADDON_PACKAGE, J.ADDON_DIR)
        layout.label(text=text, icon="CHECKMARK" if ok else "ERROR")
        layout.prop(self, "user_presets_dir")
        layout.label(text=f"Presets are saved to: {J.user_presets_dir()}")
        layout.prop(self, "console_detail")


def console_detail() -> bool:
    prefs = J._prefs()
    return True if prefs is None else bool(prefs.console_detail)
