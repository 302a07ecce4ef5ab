"""segtransfer: transfer a part segmentation from the active mesh to the selected meshes."""

bl_info = {
    "name": "SegTransfer",
    "author": "segtransfer contributors",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "3D Viewport > Sidebar (N) > SegTransfer",
    "description": "Transfer parts (face maps, attributes, face sets, materials) from the "
    "active mesh onto the selected meshes, with vertex groups per part",
    "category": "Mesh",
}


# The Blender classes are imported on register only, so that `addon.core` (no bpy) can be
# imported and tested outside Blender.
def register():
    from .blender import register_all

    register_all()


def unregister():
    from .blender import unregister_all

    unregister_all()
