"""Representation choice for targets, vertex groups, seams, colours."""

import numpy as np
import pytest

from addon.core import parts as P
from addon.core import representation as R
from addon.core import write_plan as W


def test_face_maps_become_converted_attributes_from_blender_4():
    parts = P.parts_from_face_maps(["a", "b"], [0, 1], 2)
    assert R.choose_write(parts, (3, 4, 1)).representation == P.FACE_MAPS
    w = R.choose_write(parts, (5, 0, 1))
    assert w == R.WriteChoice(P.ATTRIBUTES, "face_maps")


def test_stored_values_give_back_the_source_values():
    parts = P.parts_from_int_attribute([7, 3, 3, -1], "id", 4)
    w = R.choose_write(parts, (5, 0))
    assert w == R.WriteChoice(P.INT_ATTRIBUTE, "id")
    assert R.stored_values(parts, [1, 0, -1, 1], w).tolist() == [7, 3, -1, 7]
    sets = P.parts_from_face_sets([4, 9, 9], 3)
    ws = R.choose_write(sets, (3, 4))
    assert R.stored_values(sets, [1, -1, 0], ws).tolist() == [9, 0, 4]
    maps = P.parts_from_face_maps(["x", "gone", "y"], [0, 2, 2], 3)
    assert R.stored_values(maps, [1, 0, -1], R.choose_write(maps, (3, 4))).tolist() == [1, 0, -1]


# two quads side by side sharing edge (1, 4): verts 0 1 2 / 3 4 5 ... laid out as
#  3 - 4 - 5
#  |   |   |
#  0 - 1 - 2
SIZES = [4, 4]
CORNERS = [0, 1, 4, 3, 1, 2, 5, 4]
EDGES = [0, 1, 2, 3, 4, 5, 6, 1]  # corner -> edge; edge 1 is (1, 4), shared


def test_vertex_groups_share_border_vertices_or_give_them_to_one_part():
    both = W.vertex_group_members([0, 1], CORNERS, SIZES, 2, 6, W.BOTH)
    assert [g.tolist() for g in both] == [[0, 1, 3, 4], [1, 2, 4, 5]]
    one = W.vertex_group_members([0, 1], CORNERS, SIZES, 2, 6, W.LARGER)
    assert sorted(np.concatenate(one).tolist()) == [0, 1, 2, 3, 4, 5]
    assert set(one[0].tolist()) & set(one[1].tolist()) == set()
    none = W.vertex_group_members([-1, 1], CORNERS, SIZES, 2, 6)
    assert none[0].tolist() == [] and none[1].tolist() == [1, 2, 4, 5]
    with pytest.raises(ValueError):
        W.vertex_group_members([0, 1], CORNERS, SIZES, 2, 6, "HALF")


def test_larger_part_wins_a_tie():
    # face 0 and face 2 in part 1 (larger), face 1 in part 0; vertex 1 and 4 touch parts 0, 1
    sizes = [4, 4, 3]
    corners = [0, 1, 4, 3, 1, 2, 5, 4, 2, 6, 5]
    one = W.vertex_group_members([1, 0, 1], corners, sizes, 2, 7, W.LARGER)
    assert 1 in one[1] and 4 in one[1]


def test_border_edges_only_between_different_parts():
    assert W.border_edges([0, 1], EDGES, SIZES, 8).tolist() == [
        False, True, False, False, False, False, False, False]
    assert not W.border_edges([0, 0], EDGES, SIZES, 8).any()
    assert W.border_edges([-1, 0], EDGES, SIZES, 8)[1]


def test_colours_are_distinct_stable_and_grey_for_none():
    cols = W.part_colours(["a", "b", "c", "d"])
    assert len({c[:3] for c in cols}) == 4
    assert W.part_colour(2) == cols[2]
    corner = W.corner_colours([1, -1], SIZES, 2).reshape(-1, 4)
    assert corner.shape == (8, 4)
    assert tuple(corner[0]) == pytest.approx(W.part_colour(1))
    assert tuple(corner[5]) == pytest.approx(W.part_colour(-1))


def test_parts_are_never_written_under_blender_own_or_taken_attribute_names():
    names = ["head", "position", ".select_poly", "sharp_face", "UVMap", "material_index", "uv"]
    assert R.part_attribute_names(names, taken={"uv"}) == [
        "head", ".temp_face_map_1", ".temp_face_map_2", ".temp_face_map_3", ".temp_face_map_4",
        ".temp_face_map_5", ".temp_face_map_6"]
    groups = R.vertex_group_names(names + ["part position"])
    assert groups == ["head", "part position", "part .select_poly", "part sharp_face",
                      "part UVMap", "part material_index", "uv", "part position.001"]
    assert not any(P.is_blender_attribute(g) for g in groups)
