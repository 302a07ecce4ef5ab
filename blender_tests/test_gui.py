"""One test drives the real Blender 3.4 GUI under Xvfb: the modal operator runs with the
sidebar drawn, reports progress, and Esc cancels (finished targets written, the rest left
unchanged)."""

import json
import os
import shutil
import subprocess

import bpy
import pytest
from conftest import IS_3X, MODULE_DIR

HERE = os.path.dirname(os.path.abspath(__file__))


@pytest.mark.skipif(not IS_3X or not bpy.app.binary_path, reason="drives the 3.4 GUI binary")
@pytest.mark.skipif(not shutil.which("xvfb-run"), reason="needs xvfb-run (package xvfb)")
def test_modal_transfer_reports_progress_and_esc_cancels(tmp_path):
    env = dict(os.environ, SEGTRANSFER_MODULE_DIR=str(MODULE_DIR))
    out = tmp_path / "gui.json"
    r = subprocess.run(["xvfb-run", "-a", "-s", "-screen 0 1280x800x24", bpy.app.binary_path,
                        "--factory-startup", "--enable-event-simulate", "--python",
                        os.path.join(HERE, "gui_driver.py"), "--", str(out)],
                       capture_output=True, text=True, env=env, timeout=300)
    log = r.stdout + r.stderr
    assert out.exists(), log
    data = json.loads(out.read_text())
    assert "error" not in data, data.get("error")
    assert "Traceback" not in log, log  # the panel drew and the modal ran without errors
    assert data["invoke_result"] == ["RUNNING_MODAL"] and data["mode"] == "modal"
    assert any(f > 0 for f, _ in data["progress"]), data["progress"]
    assert data["status"].startswith("SegTransfer: ")
    assert data["esc"] and data["cancelled"], data
    # Esc is handled at the next event (docs/addon.md: it once waited for the viewport's
    # anti-aliasing redraws, seconds each in software GL, often past the end of the job)
    assert data["esc_seconds"] < 2.0, data
    done = [n for n, groups in data["targets"].items() if groups]
    assert 0 < data["written"] == len(done) < len(data["targets"])
    assert all(groups in (0, 4) for groups in data["targets"].values())
    assert data["messages"][0][1].startswith("Cancelled: transferred 4 parts")
    assert sum("cancelled, left unchanged" in m for _, m in data["messages"]) == \
        len(data["targets"]) - len(done)
