"""Run in a fresh Blender with a clean user folder: installs one add-on zip, enables it, runs a
transfer, writes what happened as JSON. Used by test_installed_zips.py.

    blender -b --factory-startup --python installed_check.py -- legacy ZIP OUT.json     (3.x)
    python installed_check.py extension ZIP OUT.json                                   (bpy 5.0)
"""

import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else sys.argv[1:]
kind, zip_path, out_path = args[:3]
save_scene = args[3] if len(args) > 3 else None  # the scene before the transfer, for headless
# the checkout's module must not be what the installed add-on finds
sys.path[:] = [p for p in sys.path if not p.rstrip("/").endswith(os.path.join("build", "release", "python"))]
sys.path.append(HERE)

import bpy  # noqa: E402

if kind == "legacy":
    bpy.ops.preferences.addon_install(filepath=zip_path)
    bpy.ops.preferences.addon_enable(module="segtransfer_addon")
else:
    bpy.ops.wm.read_userpref()
    bpy.ops.extensions.package_install_files(filepath=zip_path, repo="user_default",
                                             enable_on_install=True)

from fixtures import blob, parts_by_position, select, set_parts  # noqa: E402

for obj in list(bpy.data.objects):  # (reading factory settings would disable the add-on)
    bpy.data.objects.remove(obj)
src = blob("Source")
set_parts(src, parts_by_position(src))
target = blob("Target", segments=30, rings=14, location=(3, 0, 0))
select(src, [target])
if save_scene:
    bpy.ops.wm.save_as_mainfile(filepath=save_scene, copy=True)
result = bpy.ops.segtransfer.transfer()
addon_module = [m for m in bpy.context.preferences.addons.keys() if "segtransfer" in m]
native = sys.modules[addon_module[0] + ".core.native"]  # what the installed add-on loaded
segtransfer = native._cache["module"]
json.dump({
    "result": sorted(result),
    "groups": [g.name for g in target.vertex_groups],
    "module_file": segtransfer.__file__,
    "addons": addon_module,
}, open(out_path, "w"))
