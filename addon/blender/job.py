"""One transfer run in three steps, shared by the operator (GUI: modal + worker thread;
background: synchronous) and the headless script:

1. :func:`gather` (main thread): read the source's parts and every mesh into arrays.
2. :func:`run_native` (any thread, never touches bpy): build the native meshes, transfer.
3. :func:`apply` (main thread): write each successful target, make the report messages.
"""

from __future__ import annotations

import re
import threading
from dataclasses import dataclass, field
from pathlib import Path

import bpy

from ..core import native as N
from ..core import parts as P
from ..core import presets as PR
from ..core import report_text as RT
from ..core import representation as R
from . import read_parts, write_parts

ADDON_DIR = Path(__file__).resolve().parents[1]
ADDON_PACKAGE = __package__.rpartition(".")[0]


class JobError(Exception):
    """Bad input for the whole run: one ERROR message, nothing changed."""

    def __init__(self, message: RT.Message):
        super().__init__(message.text)
        self.message = message


def native():
    """The compiled module (raises JobError with the reason when it cannot be used)."""
    try:
        return N.load(ADDON_PACKAGE, ADDON_DIR)
    except N.NativeMissing as e:
        raise JobError(RT.error(str(e))) from e


def user_presets_dir() -> Path:
    prefs = _prefs()
    if prefs is not None and getattr(prefs, "user_presets_dir", ""):
        return Path(bpy.path.abspath(prefs.user_presets_dir))
    return Path(bpy.utils.user_resource("SCRIPTS", path="presets")) / "segtransfer"


def _prefs():
    addon = bpy.context.preferences.addons.get(ADDON_PACKAGE)
    return addon.preferences if addon else None


def all_presets() -> list[PR.Preset]:
    return PR.list_presets(PR.shipped_dirs(ADDON_DIR), user_presets_dir())


@dataclass
class Settings:
    """What the panel (or the command line) chose."""

    part_source: str = P.AUTO
    int_attribute: str = ""
    method: str = ""  # "" = the preset's
    preset: str = "default"
    options: dict = field(default_factory=dict)  # on top of the preset (e.g. align.samples)
    write: write_parts.WriteSettings = field(default_factory=write_parts.WriteSettings)


@dataclass
class Job:
    source_name: str
    source: read_parts.MeshInput
    parts: P.Parts
    targets: list[read_parts.MeshInput]
    skipped: list[tuple[str, str]]  # (target name, why) never sent to the native code
    options: dict
    write: write_parts.WriteSettings
    choice: R.WriteChoice
    # filled by run_native
    labels: list | None = None
    report: dict | None = None
    error: str | None = None  # the whole run failed (bad source mesh, options)
    cancelled: bool = False
    cancel_token: object = None
    progress: tuple[float, str] = (0.0, "")
    targets_done: int = 0  # targets finished so far (from the native progress messages)
    lock: threading.Lock = field(default_factory=threading.Lock)


def _options(settings: Settings, module) -> dict:
    options: dict = {}
    if settings.preset:
        try:
            options = PR.load(PR.find(all_presets(), settings.preset).path)
        except PR.PresetError as e:
            raise JobError(RT.error(str(e))) from e
    options = PR.merge(options, settings.options)
    if settings.method:
        options["method"] = settings.method
    try:
        module.resolve_options(options)
    except ValueError as e:
        raise JobError(RT.error(f"options: {e}")) from e
    return options


def gather(context, source, targets, settings: Settings) -> Job:
    """Reads everything the native work needs. Raises JobError for bad input."""
    module = native()
    if source is None:
        raise JobError(RT.error("no mesh selected: make the source mesh the active object"))
    if source.type != "MESH":
        raise JobError(RT.error(f"the active object is a {source.type.lower()}, not a mesh",
                                source.name))
    targets = [t for t in targets if t is not source]
    not_mesh = [t.name for t in targets if t.type != "MESH"]
    targets = [t for t in targets if t.type == "MESH"]
    if not targets:
        extra = f" ({', '.join(not_mesh)} not meshes)" if not_mesh else ""
        raise JobError(RT.error("no target meshes selected: select the targets, then the "
                                f"source last (active){extra}", source.name))
    if len(source.data.polygons) == 0:
        raise JobError(RT.error("the source mesh has no faces", source.name))
    options = _options(settings, module)
    context.view_layer.update()  # matrix_world is stale until then
    try:
        parts = read_parts.read_parts(source, settings.part_source, settings.int_attribute)
    except P.PartsError as e:
        raise JobError(RT.error(f"no parts on the source: {e}", source.name)) from e
    skipped = [(n, "not a mesh") for n in not_mesh]
    inputs = []
    for t in targets:
        if len(t.data.polygons) == 0:
            skipped.append((t.name, "the mesh has no faces"))
            continue
        inputs.append(read_parts.mesh_input(t))
    choice = R.choose_write(parts, bpy.app.version)
    return Job(source.name, read_parts.mesh_input(source), parts, inputs, skipped, options,
               settings.write, choice, cancel_token=module.CancelToken())


#: the native pipeline's message when a target finishes: "3 of 24 targets done"
_DONE = re.compile(r"(\d+) of \d+ targets done")


def run_native(job: Job) -> None:
    """The native work; fills job.labels / job.report / job.error. No bpy here."""
    module = N.load(ADDON_PACKAGE, ADDON_DIR)

    def progress(fraction, text):
        done = _DONE.match(str(text))
        with job.lock:
            job.progress = (float(fraction), str(text))
            if done:
                job.targets_done = max(job.targets_done, int(done.group(1)))

    try:
        intake = job.options.get("intake") or None
        src = job.source
        try:
            source_mesh = module.Mesh(src.positions, src.corners, src.sizes, intake)
        except ValueError as e:
            job.error = f"'{job.source_name}': {e}"
            return
        meshes, names = [], []
        for t in job.targets:
            try:
                meshes.append(module.Mesh(t.positions, t.corners, t.sizes, intake))
                names.append(t.name)
            except ValueError as e:
                job.skipped.append((t.name, str(e)))
        kept = [t for t in job.targets if t.name in names]
        job.targets = kept
        if not meshes:
            job.labels, job.report = [], {"targets": [], "source_parts": job.parts.names}
            return
        job.labels, job.report = module.transfer(
            source_mesh, job.parts.labels, meshes, names=job.parts.names,
            options=job.options, target_names=names, progress=progress,
            cancel=job.cancel_token)
    except module.CancelledError:
        job.cancelled = True
    except Exception as e:  # noqa: BLE001 - reported to the user, never lost in a thread
        job.error = f"{type(e).__name__}: {e}"
    finally:
        job.cancelled = job.cancelled or bool(job.cancel_token and job.cancel_token.cancelled)


def apply(job: Job) -> tuple[list[RT.Message], int]:
    """Writes the results; returns (messages, number of targets written)."""
    if job.error:
        return [RT.error(job.error)], 0
    report = job.report or {"targets": [], "source_parts": job.parts.names}
    written = 0
    extra_skipped = []
    for target, labels, entry in zip(job.targets, job.labels or [], report.get("targets", [])):
        if labels is None or not entry.get("ok"):
            continue
        obj = bpy.data.objects.get(target.name)
        if obj is None or obj.type != "MESH":
            extra_skipped.append((target.name, "the object is gone"))
            entry["ok"] = False
            continue
        try:
            write_parts.write_target(obj, labels, job.parts, job.choice, job.write)
            written += 1
        except write_parts.WriteError as e:
            entry.update(ok=False, error=str(e), error_kind="write")
    messages = RT.summarise(report, source=job.source_name,
                            unassigned_source_faces=job.parts.unassigned,
                            skipped=job.skipped + extra_skipped, cancelled=job.cancelled,
                            notes=job.parts.notes)
    return messages, written


def ensure_object_mode(context) -> None:
    """Mesh data is only current (and writable) in object mode."""
    if context.mode != "OBJECT" and context.active_object is not None:
        bpy.ops.object.mode_set(mode="OBJECT")
