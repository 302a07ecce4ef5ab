"""The add-on's Blender-free core: parts model, representation choice, presets, report text.

Nothing here imports bpy, bmesh or mathutils (a test checks it); the Blender layer in
``addon/blender/`` turns Blender data into the plain arrays these functions take.
"""
