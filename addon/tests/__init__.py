"""Plain pytest for addon/core (no Blender needed)."""
