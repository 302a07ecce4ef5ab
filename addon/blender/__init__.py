"""The Blender layer: reads Blender data into arrays, calls the core, writes results back."""

from __future__ import annotations

import bpy

from . import operators, panel, preferences, properties

classes = (
    properties.SEGTRANSFER_PG_settings,
    preferences.SEGTRANSFER_AP_preferences,
    operators.SEGTRANSFER_OT_transfer,
    operators.SEGTRANSFER_OT_save_preset,
    panel.SEGTRANSFER_PT_main,
)


def register_all():
    for cls in classes:
        bpy.utils.register_class(cls)
    properties.register()


def unregister_all():
    properties.unregister()
    for cls in reversed(classes):
        bpy.utils.unregister_class(cls)
