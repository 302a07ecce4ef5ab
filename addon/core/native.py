"""Finding the compiled ``segtransfer`` module, lazily, with a message when it is missing.

Looked up in this order: ``$SEGTRANSFER_MODULE_DIR`` when set, an importable ``segtransfer`` (the extension's bundled wheel, or the
project's venv), the copy bundled inside the add-on package (legacy zip), the build tree of a
checkout (``<repo>/build/release/python``). A module built for another Python gives a message
naming both versions instead of an ImportError at register time.
"""

from __future__ import annotations

import importlib
import importlib.util
import os
import sys
from pathlib import Path

NEEDED_PYTHON = (3, 11)
_cache: dict[str, object] = {}


class NativeMissing(ImportError):
    """The native module cannot be used here (the message says why and what to do)."""


def _describe_failure(errors: list[str]) -> str:
    here = f"{sys.version_info.major}.{sys.version_info.minor}"
    need = ".".join(map(str, NEEDED_PYTHON))
    if sys.version_info[:2] != NEEDED_PYTHON:
        return (f"the native module segtransfer is built for CPython {need}, but this Blender "
                f"runs Python {here}: build it for Python {here} (see the README)")
    detail = "; ".join(e for e in errors if e) or "not found"
    return f"the native module segtransfer is missing or does not load ({detail})"


def _try(import_name: str, errors: list[str]):
    try:
        module = importlib.import_module(import_name)
        module.methods  # noqa: B018 - the compiled part is really there
        return module
    except Exception as e:  # ImportError, or a .so for another Python
        errors.append(f"{import_name}: {e}")
        sys.modules.pop(import_name, None)
        return None


def load(addon_package: str, addon_dir: Path):
    """The module, or raises :class:`NativeMissing`. Cached once found."""
    if "module" in _cache:
        return _cache["module"]
    errors: list[str] = []
    module = None
    override = os.environ.get("SEGTRANSFER_MODULE_DIR")
    if override:  # a build of the module to use instead (a folder holding segtransfer/)
        if override not in sys.path:
            sys.path.insert(0, override)
        module = _try("segtransfer", errors)
    bundled = Path(addon_dir) / "segtransfer"
    if module is None and (bundled / "__init__.py").is_file():
        module = _try(f"{addon_package}.segtransfer", errors)
    if module is None and importlib.util.find_spec("segtransfer") is not None:
        module = _try("segtransfer", errors)
    if module is None:
        build = Path(addon_dir).resolve().parent / "build" / "release" / "python"
        if (build / "segtransfer").is_dir():
            sys.path.append(str(build))
            module = _try("segtransfer", errors)
    if module is None:
        raise NativeMissing(_describe_failure(errors))
    _cache["module"] = module
    return module


def status(addon_package: str, addon_dir: Path) -> tuple[bool, str]:
    """(usable, text) for the panel and preferences."""
    try:
        module = load(addon_package, addon_dir)
    except NativeMissing as e:
        return False, str(e)
    return True, f"segtransfer {getattr(module, '__version__', '?')}: {', '.join(module.methods())}"
