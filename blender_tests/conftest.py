"""Shared set-up for the tests run inside Blender (Debian's 3.4 binary or the bpy 5.0 module).

The add-on is imported from the checkout as the package ``addon``; the native module from
``$SEGTRANSFER_MODULE_DIR`` or ``build/release/python``.
"""

import os
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
MODULE_DIR = Path(os.environ.get("SEGTRANSFER_MODULE_DIR") or ROOT / "build" / "release" / "python")
for p in (str(MODULE_DIR), str(ROOT), str(Path(__file__).parent)):
    if p not in sys.path:
        sys.path.insert(0, p)

import bpy  # noqa: E402

import addon  # noqa: E402

IS_3X = bpy.app.version < (4, 0, 0)


def pytest_report_header(config):
    return f"Blender {bpy.app.version_string} ({'binary' if bpy.app.binary_path else 'bpy module'})"


@pytest.fixture(scope="session", autouse=True)
def registered():
    addon.register()
    yield
    addon.unregister()


@pytest.fixture(autouse=True)
def empty_file():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    yield
