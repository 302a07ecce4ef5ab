"""Run by Blender 3.x: saves a .blend whose source has face maps (one of them empty) and a
target, for the test that opens it in Blender 5.0.

    blender --background --factory-startup --python blender_tests/make_facemaps_blend.py -- OUT
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import bpy  # noqa: E402
from fixtures import blob, parts_by_position, set_face_maps_3x  # noqa: E402

out = sys.argv[sys.argv.index("--") + 1]
bpy.ops.wm.read_factory_settings(use_empty=True)
src = blob("Source", location=(0, 0, 1), rotation=(0, 0, 0.5))
labels = parts_by_position(src)
labels[labels == 3] = 4  # face map 3 ("unused") stays empty
set_face_maps_3x(src, labels, ["head", "belly", "left", "unused", "right"])
blob("Target", segments=30, rings=14, location=(3, 0, 0), scale=(2, 2, 2))
bpy.ops.wm.save_as_mainfile(filepath=out)
