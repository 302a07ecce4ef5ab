"""The README's main job after set-up: transfer the parts of a generated example character onto
generated example targets in headless Blender (the add-on's headless entry point), then
summarise and draw. With --cli the transfer runs through the `segtransfer` command line instead.

Writes under out/demo/: input/ (the example meshes with their ground-truth parts), scene.blend
(source with face maps + targets) and result.blend (targets with face maps and one vertex group
per part), one <target>.seg and <target>_labels.txt per target, report.json and demo.png.
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))

# name, generator arguments: a source and targets in other poses, proportions and resolutions.
EXAMPLES = {
    "source": ["--body", "biped", "--seed", "1", "--faces", "8000"],
    "walker": ["--body", "biped", "--seed", "2", "--pose", "0.4", "--proportion", "0.3",
               "--faces", "6000"],
    "stretcher": ["--body", "biped", "--seed", "3", "--pose", "0.8", "--proportion", "0.7",
                  "--faces", "12000"],
    "bumpy": ["--body", "biped", "--seed", "4", "--pose", "0.3", "--noise", "0.3",
              "--faces", "20000"],
    "coarse": ["--body", "biped", "--seed", "5", "--pose", "0.6", "--proportion", "1.0",
               "--faces", "3000"],
}


def run(cmd: list[str]) -> subprocess.CompletedProcess:
    return subprocess.run([str(c) for c in cmd], check=True, capture_output=True, text=True)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--build", default=str(ROOT / "build" / "release"))
    parser.add_argument("--out", default=str(ROOT / "out" / "demo"))
    parser.add_argument("--method", default=None, help="transfer method (default: the preset's)")
    parser.add_argument("--cli", action="store_true", help="transfer with the command line, not Blender")
    args = parser.parse_args()
    bin_dir = Path(args.build) / "bin"
    out = Path(args.out)
    inputs = out / "input"
    inputs.mkdir(parents=True, exist_ok=True)

    for name, gen in EXAMPLES.items():
        run([bin_dir / "segtransfer_shapes", *gen, "--out", inputs / f"{name}.off"])

    targets = [n for n in EXAMPLES if n != "source"]
    start = time.perf_counter()
    if args.cli or not shutil.which("blender"):
        if not args.cli:
            print("blender not found: transferring with the command line instead")
        cmd = [bin_dir / "segtransfer", "transfer", inputs / "source.off",
               inputs / "source_labels.txt", *[inputs / f"{t}.off" for t in targets],
               "--out", out, "--report", out / "report.json"]
        if args.method:
            cmd += ["--method", args.method]
        steps = [cmd]
    else:
        blender = ["blender", "--background", "--factory-startup", "--python-exit-code", "1"]
        script = ROOT / "tools" / "demo_blender.py"
        headless = [*blender, out / "scene.blend", "--python", ROOT / "addon" / "headless.py",
                    "--", "--source", "source", "--targets", *targets,
                    "--save", out / "result.blend", "--report", out / "report.json"]
        if args.method:
            headless += ["--method", args.method]
        steps = [
            [*blender, "--python", script, "--", "build", inputs, out / "scene.blend", "source",
             *targets],
            headless,
            [*blender, out / "result.blend", "--python", script, "--", "export", out, *targets],
        ]
    for cmd in steps:
        proc = subprocess.run([str(c) for c in cmd], capture_output=True, text=True)
        if proc.returncode != 0:
            sys.stderr.write(proc.stdout[-3000:] + proc.stderr[-3000:])
            sys.stderr.write(f"demo: step failed with exit code {proc.returncode}: "
                             f"{' '.join(str(c) for c in cmd)}\n")
            return proc.returncode
    wall = time.perf_counter() - start
    report = json.loads((out / "report.json").read_text())

    import segtransfer
    from render_parts import View, render, triangle_labels

    source = segtransfer.read_mesh(str(inputs / "source.off"))
    src_labels, names = segtransfer.read_labels(str(inputs / "source_labels.txt"),
                                                source.polygon_count)
    views = [View(source.positions, source.triangles, triangle_labels(source, src_labels), names,
                  "source")]
    via = "the command line" if "addon" not in report else f"Blender {report['addon']['blender']}"
    print(f"segtransfer demo: {len(names)} parts on the source ({', '.join(names)}), "
          f"{len(targets)} targets, method {report['options']['method']}, via {via}")
    groups_file = out / "blender_parts.json"
    groups = json.loads(groups_file.read_text()) if "addon" in report and groups_file.exists() else {}
    print(f"{'target':<10} {'faces':>6} {'parts':>5} {'groups':>6} {'accuracy':>8} {'seconds':>8}")
    accuracies = []
    for entry, name in zip(report["targets"], targets):
        mesh = segtransfer.read_mesh(str(inputs / f"{name}.off"))
        got, got_names = segtransfer.read_labels(str(out / f"{name}_labels.txt"),
                                                 mesh.polygon_count)
        truth, truth_names = segtransfer.read_labels(str(inputs / f"{name}_labels.txt"),
                                                     mesh.polygon_count)
        acc = segtransfer.label_accuracy(mesh, got, got_names, truth, truth_names)
        accuracies.append(acc)
        n_groups = len(groups.get(name, {}).get("vertex_groups", [])) if groups else "-"
        print(f"{name:<10} {mesh.polygon_count:>6} {entry['part_count']:>5} {n_groups:>6} {acc:>8.3f} "
              f"{entry['seconds_total']:>8.3f}")
        views.append(View(mesh.positions, mesh.triangles, triangle_labels(mesh, got), got_names,
                          f"{name}: {acc:.0%} correct"))
    render(views, str(out / "demo.png"), up="z", azimuth=-60.0, elevation=10.0)
    print(f"mean label accuracy {sum(accuracies) / len(accuracies):.3f}; "
          f"{wall / len(targets):.2f} s per target including "
          f"{'starting Blender, ' if 'addon' in report else 'starting the program, '}"
          "file input/output")
    print(f"wrote {out}/<target>.seg, <target>_labels.txt, report.json, demo.png"
          + ("" if "addon" not in report else ", scene.blend, result.blend"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
