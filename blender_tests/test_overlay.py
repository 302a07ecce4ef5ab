"""'Show skeletons': a clear message until the module has the skeleton method; the drawing
helpers make (and remove) temporary curve objects in their own collection."""

import bpy
from fixtures import blob, parts_by_position, select, set_parts

from addon.blender import skeleton_overlay


def test_toggle_says_it_needs_the_skeleton_method():
    import segtransfer

    src, tgt = blob("Source"), blob("Target", location=(3, 0, 0))
    set_parts(src, parts_by_position(src))
    select(src, [tgt])
    props = bpy.context.scene.segtransfer
    props.show_skeletons = True
    if "skeleton" not in segtransfer.methods():
        assert "needs the skeleton method" in props.overlay_message
        assert skeleton_overlay.COLLECTION not in bpy.data.collections
    else:  # both skeletons drawn, matched links in the same colours on both sides
        assert props.overlay_message == ""
        coll = bpy.data.collections[skeleton_overlay.COLLECTION]
        curves = {o.name: o for o in coll.objects}
        assert set(curves) == {"skeleton Source", "skeleton Target"}
        colours = [{o.data.materials[s.material_index].name for s in o.data.splines}
                   for o in curves.values()]
        assert all(colours) and (colours[0] & colours[1]) - {"SegTransfer link (unmatched)"}
    props.show_skeletons = False
    assert props.overlay_message == ""
    assert skeleton_overlay.COLLECTION not in bpy.data.collections


def test_drawn_skeletons_colour_matched_links_alike_and_are_removed():
    coll = bpy.data.collections.new(skeleton_overlay.COLLECTION)
    bpy.context.scene.collection.children.link(coll)
    nodes = [(0, 0, 0), (0, 0, 1), (1, 0, 1), (-1, 0, 1)]
    links = [(0, 1), (1, 2), (1, 3)]
    a = skeleton_overlay.draw_skeleton(coll, "skeleton A", nodes, links, [0, 1, -1])
    b = skeleton_overlay.draw_skeleton(coll, "skeleton B", nodes, links, [1, 0, 2])
    assert len(a.data.splines) == 3
    mat = lambda obj, i: obj.data.materials[obj.data.splines[i].material_index].name  # noqa: E731
    assert mat(a, 0) == mat(b, 1) and mat(a, 1) == mat(b, 0)  # same match, same colour
    assert mat(a, 2) == "SegTransfer link (unmatched)"
    skeleton_overlay.hide()
    assert skeleton_overlay.COLLECTION not in bpy.data.collections
    assert "skeleton A" not in bpy.data.objects
