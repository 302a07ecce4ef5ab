"""Headless transfer: the same three steps as the operator, synchronously.

In Blender:  blender --background FILE.blend --python-exit-code 1 --python addon/headless.py \
                 -- --source NAME --targets NAME... [--preset P] [--method M] [--save OUT.blend]
                 [--report FILE.json]
With bpy:    python addon/headless.py --blend FILE.blend --source NAME --targets NAME ...
Exit codes: 0 every target done; 1 some target failed (the others are written); 2 bad input
(unknown object, no parts, bad options, the native module missing): nothing changed.
"""

from __future__ import annotations

import argparse
import json
import sys

import bpy

from ..core import parts as P
from ..core import report_text as RT
from ..core import write_plan as W
from . import job as J
from . import write_parts

EXIT_OK, EXIT_TARGET_FAILED, EXIT_BAD_INPUT = 0, 1, 2


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="headless.py", description="Transfer the parts of SOURCE onto TARGETS in a .blend.")
    p.add_argument("--blend", help="open this .blend first (with the bpy module; in Blender "
                   "pass the file before --python)")
    p.add_argument("--source", required=True, help="name of the source mesh object")
    p.add_argument("--targets", nargs="+", required=True, help="names of the target objects")
    p.add_argument("--preset", default="default", help="preset name or JSON file")
    p.add_argument("--method", default="", help="transfer method (default: the preset's)")
    p.add_argument("--parts-from", default=P.AUTO, choices=(P.AUTO,) + P.ORDER,
                   help="where the source's parts are read from (default: AUTO)")
    p.add_argument("--attribute", default="", help="INT face attribute holding the parts")
    p.add_argument("--no-vertex-groups", action="store_true", help="no vertex group per part")
    p.add_argument("--shared", default=W.BOTH, choices=(W.BOTH, W.LARGER),
                   help="border vertices in both groups or only the larger part's")
    p.add_argument("--materials", action="store_true", help="a material slot per part")
    p.add_argument("--seams", action="store_true", help="mark part borders as UV seams")
    p.add_argument("--colour", action="store_true", help="a colour attribute per part")
    p.add_argument("--jobs", type=int, default=None, help="targets in parallel (0 = all cores)")
    p.add_argument("--save", help="save the result to this .blend")
    p.add_argument("--report", help="write the report as JSON to this file")
    return p


def _write_report(path, job, messages, code):
    out = dict(job.report or {}) if job else {}
    out["addon"] = {
        "exit_code": code,
        "messages": [{"level": m.level, "text": m.text} for m in messages],
        "source": job.source_name if job else None,
        "representation": job.parts.representation if job else None,
        "written_as": job.choice.representation if job else None,
        "skipped": [{"name": n, "why": w} for n, w in (job.skipped if job else [])],
        "blender": bpy.app.version_string,
    }
    with open(path, "w", encoding="utf-8") as f:
        json.dump(out, f, indent=2)


def run(args) -> int:
    if args.blend:
        bpy.ops.wm.open_mainfile(filepath=args.blend)
    context = bpy.context
    job = None
    messages: list[RT.Message]
    source = bpy.data.objects.get(args.source)
    missing = [n for n in [args.source] + args.targets if n not in bpy.data.objects]
    if missing:
        messages = [RT.error(f"no object named '{missing[0]}' in the file")]
        code = EXIT_BAD_INPUT
    else:
        options = {"jobs": args.jobs} if args.jobs is not None else {}
        preset = args.preset
        if preset.endswith(".json"):
            from ..core import presets as PR

            try:
                options = PR.merge(PR.load(preset), options)
            except PR.PresetError as e:
                messages, code = [RT.error(str(e))], EXIT_BAD_INPUT
                return _finish(args, None, messages, code)
            preset = ""
        settings = J.Settings(
            part_source=args.parts_from, int_attribute=args.attribute, method=args.method,
            preset=preset, options=options,
            write=write_parts.WriteSettings(vertex_groups=not args.no_vertex_groups,
                                            shared=args.shared, materials=args.materials,
                                            seams=args.seams, colour=args.colour))
        if context.mode != "OBJECT":
            bpy.ops.object.mode_set(mode="OBJECT")
        try:
            job = J.gather(context, source, [bpy.data.objects[n] for n in args.targets],
                           settings)
        except J.JobError as e:
            messages, code = [e.message], EXIT_BAD_INPUT
        else:
            J.run_native(job)
            messages, written = J.apply(job)
            if job.error:
                code = EXIT_BAD_INPUT
            else:
                failed = written < len(job.targets) + len(job.skipped)
                code = EXIT_TARGET_FAILED if failed else EXIT_OK
            if args.save and written:
                bpy.ops.wm.save_as_mainfile(filepath=args.save, copy=True)
    return _finish(args, job, messages, code)


def _finish(args, job, messages, code) -> int:
    for m in messages:
        print(f"segtransfer: {m.level}: {m.text}", file=sys.stderr if m.level == RT.ERROR
              else sys.stdout)
    if job is not None and job.report:
        for line in RT.detail_lines(job.report):
            print(f"segtransfer:   {line}")
    if args.report:
        _write_report(args.report, job, messages, code)
    return code


def main(argv=None) -> int:
    if argv is None:
        argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else sys.argv[1:]
    return run(parser().parse_args(argv))
