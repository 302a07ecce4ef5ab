"""Runs pytest on blender_tests inside the Blender binary (3.4), with pytest taken from the
project's .venv (the same CPython 3.11 as Debian's Blender).

    blender --background --factory-startup --python-exit-code 1 \
        --python blender_tests/run_in_blender.py -- [pytest arguments]
"""

import glob
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# after Blender's own paths, so that Blender keeps Debian's NumPy
sys.path += glob.glob(os.path.join(ROOT, ".venv", "lib", "python3.*", "site-packages"))

import pytest  # noqa: E402

args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
code = pytest.main(["-p", "no:cacheprovider", "--rootdir", ROOT] +
                   (args or [os.path.join(ROOT, "blender_tests")]))
sys.stdout.flush()
sys.exit(int(code))
