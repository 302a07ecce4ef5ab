"""Drives the real Blender 3.4 GUI (under Xvfb): invokes the modal transfer from the 3D view
with the sidebar open, waits for progress, presses Esc, records the outcome as JSON, quits.

    xvfb-run -a blender --factory-startup --enable-event-simulate \
        --python blender_tests/gui_driver.py -- OUT.json
"""

import json
import os
import sys
import time
import traceback

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
out_path = sys.argv[sys.argv.index("--") + 1]
module_dir = os.environ.get("SEGTRANSFER_MODULE_DIR") or os.path.join(ROOT, "build", "release", "python")
sys.path[:0] = [module_dir, ROOT, HERE]

import bpy  # noqa: E402

import addon  # noqa: E402
from fixtures import blob, parts_by_position, select, set_parts  # noqa: E402

state = {"phase": "start", "t0": time.monotonic(), "status_texts": []}

# Times of the 3D view's redraws. Right after the scene is built the viewport keeps redrawing
# while it accumulates its anti-aliasing samples (8 by default), and under Mesa's software GL
# with 25 dense meshes one redraw takes about a second, more while the transfer uses every
# core. Blender handles events only between redraws, so an Esc pressed then waited for them
# (often until the job had finished: the "late Esc" of docs/addon.md). A user clicks Transfer
# in a settled view; so does this driver.
view_draws: list[float] = []
SETTLED_AFTER = 1.5  # seconds without a 3D-view redraw


def _view_drawn():
    view_draws.append(time.monotonic())


def finish(extra):
    from addon.blender import operators

    data = dict(operators.last_run)
    data.pop("report", None)
    data.update(extra)
    data["targets"] = {o.name: len(o.vertex_groups) for o in bpy.data.objects
                       if o.name.startswith("Target")}
    with open(out_path, "w") as f:
        json.dump(data, f, default=str)
    bpy.ops.wm.quit_blender()


def view3d():
    win = bpy.context.window_manager.windows[0]
    for area in win.screen.areas:
        if area.type == "VIEW_3D":
            region = next(r for r in area.regions if r.type == "WINDOW")
            return win, area, region
    raise RuntimeError("no 3D view")


def setup():
    addon.register()
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    src = blob("Source", segments=64, rings=32)
    set_parts(src, parts_by_position(src))
    # Enough work (24 targets of 9k faces) that Esc lands while targets are still waiting, even
    # on a fast machine: the job takes several seconds, the driver polls every 50 ms.
    targets = [blob(f"Target{i}", segments=96, rings=48, location=(3 * (i + 1), 0, 0),
                    rotation=(0.1 * i, 0.2, 0.3 * i)) for i in range(24)]
    select(src, targets)
    props = bpy.context.scene.segtransfer
    props.samples = 8000  # slow enough to see progress and cancel in between targets
    props.icp_iterations = 60
    win, area, region = view3d()
    area.spaces[0].show_region_ui = True  # the sidebar, so the panel draws
    state["draw_handler"] = bpy.types.SpaceView3D.draw_handler_add(_view_drawn, (), "WINDOW",
                                                                   "POST_PIXEL")


def tick():
    from addon.blender import operators

    try:
        phase = state["phase"]
        if time.monotonic() - state["t0"] > 150:
            finish({"error": "timed out in phase " + phase})
            return None
        if phase == "start":
            setup()
            state["phase"] = "invoke"
            return 0.5
        if phase == "invoke":
            now = time.monotonic()
            if not view_draws or now - view_draws[-1] < SETTLED_AFTER:
                return 0.1  # the viewport is still redrawing (anti-aliasing samples)
            bpy.types.SpaceView3D.draw_handler_remove(state.pop("draw_handler"), "WINDOW")
            state["view_redraws_before_invoke"] = len(view_draws)
            win, area, region = view3d()
            with bpy.context.temp_override(window=win, area=area, region=region):
                state["invoke_result"] = sorted(bpy.ops.segtransfer.transfer("INVOKE_DEFAULT"))
            state["phase"] = "running"
            return 0.05
        if phase == "running":
            progress = operators.last_run.get("progress", [])
            if "written" in operators.last_run:
                finish({"error": "finished before Esc", **state})
                return None
            # Esc once a first target is done (with the auto method one target takes about a
            # second here), so the test sees finished targets written and the rest unchanged.
            if operators.last_run.get("targets_done", 0) >= 1:
                win = bpy.context.window_manager.windows[0]
                win.event_simulate(type="ESC", value="PRESS")
                win.event_simulate(type="ESC", value="RELEASE")
                state["esc_sent"] = time.monotonic()
                state["phase"] = "cancelling"
            return 0.05
        if phase == "cancelling":
            if operators.last_run.get("esc") and "esc_seconds" not in state:
                state["esc_seconds"] = time.monotonic() - state["esc_sent"]  # +- one 0.1 s tick
            if "written" in operators.last_run:
                finish({k: v for k, v in state.items() if k not in ("t0", "esc_sent")})
                return None
            return 0.1
    except Exception:
        finish({"error": traceback.format_exc()})
        return None
    return None


bpy.app.timers.register(tick, first_interval=1.0)
