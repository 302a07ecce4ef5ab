#!/usr/bin/env python3
"""Builds both add-on zips into dist/ from the checkout and the built native module:

- ``dist/segtransfer-<version>.zip``: the Blender 4.2+ extension (blender_manifest.toml, the
  native module as a bundled wheel for linux-x64 / CPython 3.11), built and validated with the
  extension tool inside the ``bpy`` module (``bl_pkg/cli/blender_ext.py``);
- ``dist/segtransfer_addon-<version>-legacy.zip``: the Blender 3.x add-on (``bl_info``, the
  module inside the package folder ``segtransfer_addon/``).

Usage: .venv/bin/python tools/package_addon.py [--module-dir build/release/python] [--out dist]
"""

from __future__ import annotations

import argparse
import base64
import hashlib
import importlib.util
import re
import shutil
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
LEGACY_PACKAGE = "segtransfer_addon"  # not "segtransfer": that is the native module's name
PY_TAG = "cp311"
PLATFORM_TAG = "linux_x86_64"
SKIP = re.compile(r"(__pycache__|\.pyc$|^tests(/|$))")


def addon_version() -> str:
    text = (ROOT / "addon" / "blender_manifest.toml").read_text()
    return re.search(r'^version\s*=\s*"([^"]+)"', text, re.M).group(1)


def addon_files():
    """(path in the package, file) for the add-on's own files, without its tests."""
    src = ROOT / "addon"
    for path in sorted(src.rglob("*")):
        rel = path.relative_to(src).as_posix()
        if path.is_file() and not SKIP.search(rel):
            yield rel, path
    for path in sorted((ROOT / "presets").glob("*.json")):
        yield f"presets/{path.name}", path


def module_files(module_dir: Path):
    pkg = module_dir / "segtransfer"
    native = sorted(pkg.glob(f"_native.cpython-311-*.so"))
    if not (pkg / "__init__.py").is_file() or not native:
        sys.exit(f"package_addon: no built native module in {pkg} (run tools/setup.sh first)")
    for path in sorted(pkg.iterdir()):
        if path.is_file() and (path.suffix == ".py" or path in native):
            yield f"segtransfer/{path.name}", path


def _record_hash(data: bytes) -> str:
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return f"sha256={digest}"


def build_wheel(module_dir: Path, out_dir: Path, version: str) -> Path:
    """A plain binary wheel of the native module (what pip would install)."""
    name = f"segtransfer-{version}-{PY_TAG}-{PY_TAG}-{PLATFORM_TAG}.whl"
    dist_info = f"segtransfer-{version}.dist-info"
    entries = [(arc, p.read_bytes()) for arc, p in module_files(module_dir)]
    entries.append((f"{dist_info}/METADATA",
                    f"Metadata-Version: 2.1\nName: segtransfer\nVersion: {version}\n"
                    "Summary: Transfer a part segmentation from one mesh to many\n"
                    "Requires-Python: ==3.11.*\nRequires-Dist: numpy\n".encode()))
    entries.append((f"{dist_info}/WHEEL",
                    f"Wheel-Version: 1.0\nGenerator: segtransfer package_addon\n"
                    f"Root-Is-Purelib: false\nTag: {PY_TAG}-{PY_TAG}-{PLATFORM_TAG}\n".encode()))
    record = "".join(f"{arc},{_record_hash(data)},{len(data)}\n" for arc, data in entries)
    record += f"{dist_info}/RECORD,,\n"
    path = out_dir / name
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        for arc, data in entries:
            z.writestr(arc, data)
        z.writestr(f"{dist_info}/RECORD", record)
    return path


def extension_tool() -> Path:
    spec = importlib.util.find_spec("bpy")
    if spec is None or not spec.submodule_search_locations:
        sys.exit("package_addon: the bpy module is not installed (tools/setup.sh installs it)")
    base = Path(list(spec.submodule_search_locations)[0])
    tools = sorted(base.glob("*/scripts/addons_core/bl_pkg/cli/blender_ext.py"))
    if not tools:
        sys.exit(f"package_addon: no blender_ext.py under {base}")
    return tools[-1]


def build_extension(module_dir: Path, out_dir: Path, version: str) -> Path:
    tool = extension_tool()
    with tempfile.TemporaryDirectory() as tmp:
        stage = Path(tmp) / "segtransfer"
        for arc, path in addon_files():
            (stage / arc).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(path, stage / arc)
        (stage / "wheels").mkdir()
        build_wheel(module_dir, stage / "wheels", version)
        out = out_dir / f"segtransfer-{version}.zip"
        out.unlink(missing_ok=True)
        for cmd in (["build", "--source-dir", str(stage), "--output-filepath", str(out)],
                    ["validate", str(out)]):
            r = subprocess.run([sys.executable, str(tool), *cmd], capture_output=True, text=True)
            if r.returncode != 0:
                sys.exit(f"package_addon: blender_ext {cmd[0]} failed:\n{r.stdout}{r.stderr}")
    return out


def build_legacy(module_dir: Path, out_dir: Path, version: str) -> Path:
    out = out_dir / f"{LEGACY_PACKAGE}-{version}-legacy.zip"
    with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as z:
        for arc, path in list(addon_files()) + list(module_files(module_dir)):
            if arc == "blender_manifest.toml":  # 4.2+ would treat the zip as an extension
                continue
            z.write(path, f"{LEGACY_PACKAGE}/{arc}")
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--module-dir", type=Path, default=ROOT / "build" / "release" / "python",
                   help="folder holding the built segtransfer/ package")
    p.add_argument("--out", type=Path, default=ROOT / "dist", help="output folder")
    args = p.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    version = addon_version()
    for path in (build_extension(args.module_dir, args.out, version),
                 build_legacy(args.module_dir, args.out, version)):
        print(f"{path} ({path.stat().st_size / 1e6:.1f} MB)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
