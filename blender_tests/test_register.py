"""Register / unregister, twice; the panel and operator exist while registered."""

import bpy

import addon


def test_register_and_unregister_twice():
    # the session fixture has registered the add-on once already
    assert hasattr(bpy.types, "SEGTRANSFER_OT_transfer")
    for _ in range(2):
        addon.unregister()
        assert not hasattr(bpy.types, "SEGTRANSFER_OT_transfer")
        assert not hasattr(bpy.types, "SEGTRANSFER_PT_main")
        assert not hasattr(bpy.types.Scene, "segtransfer")
        addon.register()
        assert hasattr(bpy.types, "SEGTRANSFER_OT_transfer")
        assert hasattr(bpy.types, "SEGTRANSFER_PT_main")
        assert bpy.context.scene.segtransfer.vertex_groups is True


def test_operator_poll_needs_a_mesh_source_and_targets():
    from fixtures import blob, select

    assert not bpy.ops.segtransfer.transfer.poll()
    a, b = blob("a"), blob("b", location=(3, 0, 0))
    select(a, [])
    assert not bpy.ops.segtransfer.transfer.poll()
    select(a, [b])
    assert bpy.ops.segtransfer.transfer.poll()


def test_method_and_preset_lists_come_from_the_module_and_presets():
    import segtransfer

    from addon.blender import properties

    props = bpy.context.scene.segtransfer
    methods = {i[0] for i in properties._method_items(props, bpy.context)}
    assert set(segtransfer.methods()) <= methods
    presets = {i[0] for i in properties._preset_items(props, bpy.context)}
    assert {"default", "humanoid", "quadruped"} <= presets
    props.method = segtransfer.methods()[0]
    props.preset = "quadruped"
    assert props.preset == "quadruped"
