"""Operators: transfer (modal with a worker thread in the GUI, synchronous in background or
when called from Python) and save preset."""


import threading
import time

import bpy

from ..core import presets as PR
from ..core import report_text as RT
from . import job as J
from . import preferences, properties

#: the last run's progress updates and outcome, for tests and scripts
last_run: dict = {}


def _selection(context):
    source = context.active_object
    targets = [o for o in context.selected_objects if o is not source]
    return source, targets


def _emit(op, messages: list[RT.Message], job: J.Job | None = None) -> None:
    for m in messages:
        op.report({m.level}, m.text)
    if job is not None and job.report and preferences.console_detail():
        for line in RT.detail_lines(job.report):
            print(f"segtransfer: {line}")
    last_run["messages"] = [(m.level, m.text) for m in messages]


class SEGTRANSFER_OT_transfer(bpy.types.Operator):
    """Transfer the active mesh's parts onto the selected meshes"""

    bl_idname = "segtransfer.transfer"
    bl_label = "Transfer Parts"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        if obj is None or obj.type != "MESH":
            cls.poll_message_set("Make a mesh the active object (the source)")
            return False
        if not any(o is not obj for o in context.selected_objects):
            cls.poll_message_set("Select the target meshes too (the source active)")
            return False
        return True

    def _gather(self, context):
        J.ensure_object_mode(context)
        source, targets = _selection(context)
        settings = properties.settings_from(context.scene.segtransfer)
        return J.gather(context, source, targets, settings)

    def _finish(self, context, job: J.Job):
        messages, written = J.apply(job)
        _emit(self, messages, job)
        last_run.update(written=written, cancelled=job.cancelled, report=job.report)
        return {"FINISHED"} if written else {"CANCELLED"}

    def execute(self, context):
        last_run.clear()
        last_run["mode"] = "sync"
        try:
            job = self._gather(context)
        except J.JobError as e:
            _emit(self, [e.message])
            return {"CANCELLED"}
        J.run_native(job)
        return self._finish(context, job)

    def invoke(self, context, event):
        if bpy.app.background:
            return self.execute(context)
        last_run.clear()
        last_run.update(mode="modal", progress=[])
        try:
            self._job = self._gather(context)
        except J.JobError as e:
            _emit(self, [e.message])
            return {"CANCELLED"}
        self._thread = threading.Thread(target=J.run_native, args=(self._job,), daemon=True)
        self._thread.start()
        wm = context.window_manager
        self._timer = wm.event_timer_add(0.05, window=context.window)
        wm.progress_begin(0, 100)
        wm.modal_handler_add(self)
        self._started = time.monotonic()
        return {"RUNNING_MODAL"}

    def _status(self, context, text):
        try:
            context.workspace.status_text_set(text)
        except AttributeError:
            pass

    def modal(self, context, event):
        job = self._job
        if event.type == "ESC":
            if event.value == "PRESS" and not job.cancel_token.cancelled:
                job.cancel_token.cancel()
                last_run["esc"] = True
                self._status(context, "SegTransfer: cancelling...")
            return {"RUNNING_MODAL"}
        if event.type != "TIMER":
            return {"PASS_THROUGH"}  # the rest of Blender stays usable meanwhile
        with job.lock:
            fraction, text = job.progress
            done = job.targets_done
        context.window_manager.progress_update(int(fraction * 100))
        status = (f"SegTransfer: {text or 'starting'} ({fraction * 100:.0f}%, "
                  f"{done} of {len(job.targets)} targets done)  Esc: cancel")
        last_run["targets_done"] = done
        if not last_run["progress"] or last_run["progress"][-1] != (fraction, text):
            last_run["progress"].append((fraction, text))
        last_run["status"] = status
        self._status(context, status)
        if self._thread.is_alive():
            return {"RUNNING_MODAL"}
        self._thread.join()
        wm = context.window_manager
        wm.event_timer_remove(self._timer)
        wm.progress_end()
        self._status(context, None)
        return self._finish(context, job)


class SEGTRANSFER_OT_save_preset(bpy.types.Operator):
    """Save the panel's options as a preset in your user presets folder"""

    bl_idname = "segtransfer.save_preset"
    bl_label = "Save Preset"
    bl_options = {"REGISTER"}

    name: bpy.props.StringProperty(name="Name")

    def execute(self, context):
        props = context.scene.segtransfer
        name = self.name or props.preset_name
        if not name.strip():
            self.report({"ERROR"}, "Type a name for the preset")
            return {"CANCELLED"}
        settings = properties.settings_from(props)
        try:
            module = J.native()
            base = PR.load(PR.find(J.all_presets(), settings.preset).path) if settings.preset else {}
            options = PR.merge(base, settings.options)
            if settings.method:
                options["method"] = settings.method
            path = PR.save(J.user_presets_dir(), name, options,
                           f"Saved from the panel (based on '{settings.preset}')",
                           validate=module.resolve_options)
        except J.JobError as e:
            self.report({"ERROR"}, e.message.text)
            return {"CANCELLED"}
        except (PR.PresetError, ValueError, OSError) as e:
            self.report({"ERROR"}, f"Preset not saved: {e}")
            return {"CANCELLED"}
        props.preset = path.stem
        self.report({"INFO"}, f"Saved preset '{name}' to {path}")
        return {"FINISHED"}
