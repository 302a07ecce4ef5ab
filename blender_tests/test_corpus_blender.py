"""The bad-input corpus (native/tests/corpus) through the operator in headless Blender (3.4 and
the bpy 5.0 module): for every entry the process survives, the operator reports, and a refused
input leaves the file exactly as it was (snapshots before and after).

How an entry reaches Blender is the manifest's ``blender`` field:
- ``object``: the mesh is built as a Blender object exactly as in the file (NaN, non-manifold
  edges, flipped faces and all), the labels become the source's parts, the operator runs;
- ``arrays``: Blender cannot hold the mesh (an out-of-range or repeated index, a 2-corner face;
  ``Mesh.validate`` would change it): the module's intake is called on the arrays in Blender;
- ``module`` / ``file``: a problem of a file (labels, truncated, binary): the module's readers
  and transfer run in Blender;
- ``skip``: nothing to build (no faces; the 1M-face target; a duplicate of an OFF entry).
"""

import json
import re
import sys

import bpy
import numpy as np
import pytest
from conftest import ROOT
from fixtures import link, select, set_face_maps_3x, snapshot_all

from addon.blender import operators
from addon.core import parts as P

sys.path.insert(0, str(ROOT / "tools"))
import make_corpus  # noqa: E402

CORPUS = make_corpus.ensure()  # generated into build/corpus, not committed

MANIFEST = json.loads((CORPUS / "manifest.json").read_text())
ENTRIES = [e for e in MANIFEST["entries"] if e["blender"] != "skip"]
ERRORS = {"io": "IoError", "input": "InputError"}


def run():
    return bpy.ops.segtransfer.transfer("EXEC_DEFAULT", True)


def messages(level):
    return [t for lv, t in operators.last_run.get("messages", []) if lv == level]


def build(name, path):
    pts, faces = make_corpus.read_raw(path)
    me = bpy.data.meshes.new(name)
    me.from_pydata([tuple(p) for p in pts], [], [list(f) for f in faces])
    me.update()
    return link(bpy.data.objects.new(name, me))


def module():
    import segtransfer

    return segtransfer


def source_parts(entry, polygon_count):
    """(labels 0..k-1 / -1, names) of the entry's source, as Blender parts."""
    path = CORPUS / (entry["labels"] if entry["role"] == "source" else MANIFEST["source"]["labels"])
    ids, names = module().read_labels(str(path), polygon_count)
    ids = np.asarray(ids)
    if not names:  # a .seg: name the values
        values = sorted(set(ids[ids >= 0].tolist()))
        remap = {v: k for k, v in enumerate(values)}
        ids = np.array([remap.get(v, -1) for v in ids.tolist()], np.int32)
        names = [f"segment {v}" for v in values]
    return ids.astype(np.int32), list(names)


def set_named_parts(obj, labels, names):
    """Face maps on 3.x; on 4.x+ what Blender's conversion makes of them: INT ``face_maps`` + a
    BOOLEAN per map, renamed ``.temp_face_map_<k>`` where the name is taken (``position``).
    Returns the part names the add-on must read: on 4.x+ a map under a hidden or Blender-own
    name (``sharp_face``, ``.select_poly``) is ``face_map_<k>``, never named after that."""
    if bpy.app.version < (4, 0, 0):
        set_face_maps_3x(obj, labels, names)
        return names
    me = obj.data
    me.attributes.new("face_maps", "INT", "FACE").data.foreach_set("value", labels)
    expected = []
    for k, name in enumerate(names):
        # a taken or reserved name (material_index must be INT) gives None
        attr = None if me.attributes.get(name) is not None else \
            me.attributes.new(name, "BOOLEAN", "FACE")
        own = attr is None or P.is_blender_attribute(name)
        expected.append(f"face_map_{k}" if own else name)
        if attr is None:
            attr = me.attributes.new(f".temp_face_map_{k}", "BOOLEAN", "FACE")
        attr.data.foreach_set("value", labels == k)
    return expected


def blender_own_layers(obj):
    """Face attributes and vertex groups the add-on wrote on ``obj`` under Blender's own names
    (every attribute it writes is in its record)."""
    record = json.loads(obj.get("segtransfer", "{}"))
    written = [a for a in record.get("attributes", []) if a != P.FACE_MAP_ATTRIBUTE
               and not re.match(r"^\.temp_face_map_\d+$", a)]
    return ([a for a in written if P.is_blender_attribute(a)]
            + [g.name for g in obj.vertex_groups if P.is_blender_attribute(g.name)])


def object_entries():
    return [e for e in ENTRIES if e["blender"] == "object"]


@pytest.mark.parametrize("entry", object_entries(), ids=[e["name"] for e in ENTRIES if e["blender"] == "object"])
def test_operator_on_corpus_object(entry, monkeypatch):
    as_target = entry["role"] == "target"
    src_file = CORPUS / (MANIFEST["source"]["mesh"] if as_target
                         else entry.get("mesh", MANIFEST["source"]["mesh"]))
    tgt_file = CORPUS / (entry["mesh"] if as_target else MANIFEST["target"]["mesh"])
    source = build("Source", src_file)
    target = build("Target", tgt_file)
    target.location = (4, 0, 0)
    labels, names = source_parts(entry, len(source.data.polygons))
    names = set_named_parts(source, labels, names)
    bystander = build("Bystander", CORPUS / MANIFEST["target"]["mesh"])
    bpy.context.scene.segtransfer.preset = "default"
    if entry.get("options"):  # e.g. intake.allow_non_manifold, as a user preset would hold it
        from addon.blender import job as J

        real = J._options
        monkeypatch.setattr(J, "_options",
                            lambda settings, mod: {**real(settings, mod), **entry["options"]})
    select(source, [target])
    before = snapshot_all()
    try:
        result, raised = run(), ""
    except RuntimeError as e:  # an ERROR report reaches a Python caller as RuntimeError
        result, raised = None, str(e)
    after = snapshot_all()
    errors = messages("ERROR")
    # the operator reported, and the other objects are untouched either way
    assert operators.last_run.get("messages"), "no report"
    assert after["Source"] == before["Source"]
    assert after["Bystander"] == before["Bystander"]
    entry = {**entry, **entry.get("blender_expect", {})}
    if entry["expect"] == "error":
        assert errors, operators.last_run["messages"]
        assert after == before
        if as_target:
            # the vertex and the axis of the data (the world transform spread a NaN over every
            # axis before: docs/reliability.md, fixed)
            assert any(re.search(entry["message"], m) for m in errors), (entry["message"], errors)
        return
    assert result == {"FINISHED"} and not raised, (raised, errors)
    assert not errors, errors
    assert after["Target"] != before["Target"]  # the parts were written
    assert len(target.vertex_groups) <= len(names)
    # a vertex group per part, named after it ("part <name>" for Blender's own names), and no
    # face attribute or vertex group over Blender's own names (docs/reliability.md)
    allowed = set(names) | {f"part {n}" for n in names}
    assert set(g.name for g in target.vertex_groups) <= allowed
    assert blender_own_layers(target) == []


def arrays_entries():
    return [e for e in ENTRIES if e["blender"] == "arrays"]


@pytest.mark.parametrize("entry", arrays_entries(), ids=[e["name"] for e in arrays_entries()])
def test_module_on_corpus_arrays_in_blender(entry):
    st = module()
    pts, faces = make_corpus.read_raw(CORPUS / entry["mesh"])
    sizes = np.array([len(f) for f in faces], np.int32)
    idx = np.array([v for f in faces for v in f], np.int64)
    with pytest.raises(st.InputError, match=entry["message"]):
        st.Mesh(np.array(pts, np.float64), idx, sizes)


def file_entries():
    return [e for e in ENTRIES if e["blender"] in ("module", "file")]


@pytest.mark.parametrize("entry", file_entries(), ids=[e["name"] for e in file_entries()])
def test_module_on_corpus_files_in_blender(entry):
    st = module()
    entry = {**entry, **entry.get("module", {})}
    as_target = entry["role"] == "target"
    src = CORPUS / (MANIFEST["source"]["mesh"] if as_target
                    else entry.get("mesh", MANIFEST["source"]["mesh"]))
    tgt = CORPUS / (entry["mesh"] if as_target else MANIFEST["target"]["mesh"])
    lab = CORPUS / (entry["labels"] if not as_target else MANIFEST["source"]["labels"])
    before = snapshot_all()
    options = entry.get("options")
    intake = (options or {}).get("intake")
    try:
        s = st.read_mesh(str(src), intake)
        ids, names = st.read_labels(str(lab), s.polygon_count)
        t = st.read_mesh(str(tgt), intake)
        out, report = st.transfer(s, ids, [t], names=names, options=options)
    except st.Error as e:
        assert entry["expect"] == "error", e
        assert type(e).__name__ == ERRORS[entry["error_kind"]]
        assert re.search(entry["message"], str(e)), (entry["message"], str(e))
    else:
        assert entry["expect"] == "ok", report
        assert out[0] is not None and len(out[0]) == t.polygon_count
    assert snapshot_all() == before
