"""Both zips built by tools/package_addon.py, installed into a clean user folder, run a
transfer with the module they bundle."""

import json
import os
import subprocess
import sys

import bpy
import pytest
from conftest import IS_3X, MODULE_DIR, ROOT

HERE = os.path.dirname(os.path.abspath(__file__))


@pytest.fixture(scope="module")
def dist(tmp_path_factory):
    out = tmp_path_factory.mktemp("dist")
    python = ROOT / ".venv" / "bin" / "python"
    r = subprocess.run([str(python), str(ROOT / "tools" / "package_addon.py"),
                        "--module-dir", str(MODULE_DIR), "--out", str(out)],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    return out


def _clean_env(user):
    env = {k: v for k, v in os.environ.items() if not k.startswith(("SEGTRANSFER", "BLENDER_"))}
    env.update(BLENDER_USER_RESOURCES=str(user), BLENDER_USER_CONFIG=str(user / "config"),
               BLENDER_USER_SCRIPTS=str(user / "scripts"))
    return env


@pytest.mark.skipif(not IS_3X, reason="the legacy zip is for Blender 3.x")
def test_legacy_zip_installs_and_transfers_in_3_x(dist, tmp_path):
    zip_path = next(dist.glob("segtransfer_addon-*-legacy.zip"))
    out = tmp_path / "out.json"
    r = subprocess.run([bpy.app.binary_path, "--background", "--factory-startup",
                        "--python-exit-code", "1", "--python", os.path.join(HERE, "installed_check.py"),
                        "--", "legacy", str(zip_path), str(out), str(tmp_path / "scene.blend")],
                       capture_output=True, text=True, env=_clean_env(tmp_path / "user"), timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    data = json.loads(out.read_text())
    assert data["result"] == ["FINISHED"]
    assert len(data["groups"]) == 4
    installed = tmp_path / "user" / "scripts" / "addons" / "segtransfer_addon"
    assert data["module_file"].startswith(str(installed))
    # the installed add-on's own headless.py, without the add-on enabled
    r = subprocess.run([bpy.app.binary_path, "--background", "--factory-startup",
                        str(tmp_path / "scene.blend"), "--python-exit-code", "1", "--python",
                        str(installed / "headless.py"), "--", "--source", "Source", "--targets",
                        "Target", "--report", str(tmp_path / "report.json")],
                       capture_output=True, text=True, env=_clean_env(tmp_path / "user"), timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    assert json.loads((tmp_path / "report.json").read_text())["targets"][0]["ok"] is True


@pytest.mark.skipif(IS_3X, reason="extensions need Blender 4.2+")
def test_extension_zip_installs_and_transfers_in_5_0(dist, tmp_path):
    zip_path = next(dist.glob("segtransfer-*.zip"))
    out = tmp_path / "out.json"
    r = subprocess.run([sys.executable, os.path.join(HERE, "installed_check.py"),
                        "extension", str(zip_path), str(out)],
                       capture_output=True, text=True, env=_clean_env(tmp_path / "user"), timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    data = json.loads(out.read_text())
    assert data["result"] == ["FINISHED"]
    assert len(data["groups"]) == 4
    assert data["addons"] == ["bl_ext.user_default.segtransfer"]
    assert data["module_file"].startswith(str(tmp_path / "user")), data["module_file"]
