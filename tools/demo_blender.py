"""Blender side of the demo (run inside Blender: `blender --background [FILE] --python THIS -- ...`).

  build  INPUTS OUT.blend SOURCE TARGET...   one mesh object per example (OFF files in INPUTS),
                                             placed side by side; the source's parts as face maps
  export OUT_DIR TARGET...                   (on the result .blend) each target's face maps as
                                             OUT_DIR/<target>.seg and <target>_labels.txt, and
                                             OUT_DIR/blender_parts.json (face maps, vertex groups)
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import bpy


def read_off(path: Path):
    words = path.read_text().split()
    assert words[0] == "OFF", f"{path}: not an OFF file"
    nv, nf = int(words[1]), int(words[2])
    at = 4
    verts = [tuple(float(w) for w in words[at + 3 * i:at + 3 * i + 3]) for i in range(nv)]
    at += 3 * nv
    faces = []
    for _ in range(nf):
        n = int(words[at])
        faces.append(tuple(int(w) for w in words[at + 1:at + 1 + n]))
        at += 1 + n
    return verts, faces


def read_labels_txt(path: Path, count: int):
    lines = [line.strip() for line in path.read_text().splitlines() if line.strip()]
    labels = [-1] * count
    names = []
    for name, faces in zip(lines[0::2], lines[1::2]):
        if name not in names:
            names.append(name)
        for f in faces.split():
            labels[int(f) - 1] = names.index(name)
    return labels, names


def build(inputs: Path, out: Path, source: str, targets: list[str]) -> None:
    bpy.ops.wm.read_factory_settings(use_empty=True)
    for k, name in enumerate([source] + targets):
        verts, faces = read_off(inputs / f"{name}.off")
        mesh = bpy.data.meshes.new(name)
        mesh.from_pydata(verts, [], faces)
        mesh.update()
        obj = bpy.data.objects.new(name, mesh)
        bpy.context.scene.collection.objects.link(obj)
        obj.location = (3.0 * k, 0.0, 0.0)  # side by side; the add-on works in world space
        if name == source:
            labels, names = read_labels_txt(inputs / f"{name}_labels.txt", len(faces))
            for value, part in enumerate(names):
                fm = obj.face_maps.new(name=part)
                fm.add([i for i, v in enumerate(labels) if v == value])
    bpy.ops.wm.save_as_mainfile(filepath=str(out))


def export(out_dir: Path, targets: list[str]) -> None:
    summary = {}
    for name in targets:
        obj = bpy.data.objects[name]
        mesh = obj.data
        names = [fm.name for fm in obj.face_maps]
        labels = [-1] * len(mesh.polygons)
        if mesh.face_maps:
            values = [0] * len(mesh.polygons)
            mesh.face_maps[0].data.foreach_get("value", values)
            labels = [int(v) for v in values]
        (out_dir / f"{name}.seg").write_text("".join(f"{v}\n" for v in labels))
        with open(out_dir / f"{name}_labels.txt", "w") as f:
            for value, part in enumerate(names):
                faces = [str(i + 1) for i, v in enumerate(labels) if v == value]
                if faces:
                    f.write(f"{part}\n{' '.join(faces)}\n")
        summary[name] = {"face_maps": names, "vertex_groups": [g.name for g in obj.vertex_groups],
                         "polygons": len(mesh.polygons)}
    (out_dir / "blender_parts.json").write_text(json.dumps(summary, indent=2))


def main(argv: list[str]) -> None:
    mode, rest = argv[0], argv[1:]
    if mode == "build":
        build(Path(rest[0]), Path(rest[1]), rest[2], rest[3:])
    elif mode == "export":
        export(Path(rest[0]), rest[1:])
    else:
        raise SystemExit(f"unknown mode {mode}")


main(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])
