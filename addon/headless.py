"""Headless entry point, runnable from a checkout or from an installed add-on folder.

    blender --background FILE.blend --python-exit-code 1 --python addon/headless.py -- \
        --source NAME --targets NAME... [--preset P] [--method M] [--save OUT.blend] \
        [--report FILE.json]
    .venv/bin/python addon/headless.py --blend FILE.blend --source NAME --targets NAME...

Options: --help. The work is in blender/headless.py.
"""

import importlib
import os
import sys


def _package():
    """The add-on package this file belongs to: an already enabled one (installed extension
    or legacy add-on), else the folder imported by its name."""
    here = os.path.dirname(os.path.realpath(__file__))
    init = os.path.join(here, "__init__.py")
    for name, module in list(sys.modules.items()):
        path = getattr(module, "__file__", None)
        if path and os.path.realpath(path) == init:
            return name, module
    parent, name = os.path.split(here)
    if parent not in sys.path:
        sys.path.insert(0, parent)
    return name, importlib.import_module(name)


def main():
    import bpy  # noqa: F401 - fails clearly outside Blender / without the bpy module

    name, package = _package()
    headless = importlib.import_module(name + ".blender.headless")
    if not hasattr(bpy.types, "SEGTRANSFER_OT_transfer"):
        package.register()
    return headless.main()


if __name__ == "__main__":
    sys.exit(main())
