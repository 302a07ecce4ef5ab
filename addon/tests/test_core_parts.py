"""Reading source parts from each representation, in the documented order."""

import numpy as np
import pytest

from addon.core import parts as P


def data(n=6, **kw):
    return P.SourceData(face_count=n, **kw)


def test_face_maps_keep_order_and_skip_empty_maps():
    d = data(face_map_names=["head", "empty", "arm"], face_map_index=[2, 0, 0, -1, 2, 2])
    parts = P.read_source_parts(d)
    assert parts.representation == P.FACE_MAPS
    assert parts.names == ["head", "arm"]
    assert parts.labels.tolist() == [1, 0, 0, -1, 1, 1]
    assert parts.unassigned == 1
    assert parts.faces_per_part() == [2, 3]
    assert any("'empty'" in n for n in parts.notes)


def test_converted_face_maps_recover_names_from_booleans():
    idx = np.array([0, 0, 1, 3, 3, -1])
    bools = {
        "unrelated": np.array([1, 0, 1, 0, 0, 0], bool),  # not a face map: ignored
        "head": idx == 0,
        ".temp_face_map_1": idx == 1,
        "tail": idx == 3,
    }
    parts = P.read_source_parts(data(int_attributes={"face_maps": idx}, bool_attributes=bools))
    assert parts.representation == P.ATTRIBUTES
    assert parts.names == ["head", "face_map_1", "tail"]
    assert parts.values == [0, 1, 3]
    assert parts.labels.tolist() == [0, 0, 1, 2, 2, -1]
    assert any("clashed" in n for n in parts.notes)


def test_converted_face_maps_without_a_boolean_get_a_numbered_name():
    parts = P.parts_from_converted_face_maps([0, 0, 1, 1], {}, 4)
    assert parts.names == ["face_map_0", "face_map_1"]


def test_face_maps_come_before_attributes_and_materials():
    d = data(4, face_map_names=["a"], face_map_index=[0, 0, -1, -1],
             int_attributes={"face_maps": [0, 0, 0, 0]},
             material_index=[0, 1, 0, 1], material_names=["red", "blue"])
    assert P.read_source_parts(d).representation == P.FACE_MAPS
    assert P.available(d) == [P.FACE_MAPS, P.ATTRIBUTES, P.MATERIALS]
    # face maps present but empty: the next representation is used
    d.face_map_index = [-1] * 4
    assert P.read_source_parts(d).representation == P.ATTRIBUTES


def test_a_chosen_int_attribute_and_an_explicit_choice():
    d = data(5, int_attributes={"part_id": [7, 3, 3, -1, 7], ".sculpt_face_set": [1] * 5},
             material_index=[0] * 5, material_names=["m"])
    parts = P.read_source_parts(d, int_attribute="part_id")
    assert parts.representation == P.INT_ATTRIBUTE
    assert parts.names == ["part_id 3", "part_id 7"] and parts.values == [3, 7]
    assert parts.labels.tolist() == [1, 0, 0, -1, 1]
    assert P.read_source_parts(d).representation == P.FACE_SETS  # no attribute chosen
    assert P.read_source_parts(d, P.MATERIALS).names == ["m"]
    with pytest.raises(P.PartsError, match="no INT face attribute 'nope'"):
        P.read_source_parts(d, P.INT_ATTRIBUTE, "nope")


def test_face_sets_treat_hidden_negative_ids_as_their_set():
    parts = P.parts_from_face_sets([1, -1, 2, 2, 0], 5)
    assert parts.names == ["Face Set 1", "Face Set 2"]
    assert parts.labels.tolist() == [0, 0, 1, 1, -1]


def test_materials_one_part_per_used_slot_named_after_the_material():
    parts = P.parts_from_materials([0, 2, 2, 0, 9], ["skin", "unused", None], 5)
    assert parts.names == ["skin", "slot 2"]
    assert parts.materials == ["skin", None]
    assert parts.labels.tolist() == [0, 1, 1, 0, 1]  # index past the end: last slot


def test_duplicate_names_are_made_unique():
    assert P.unique_names(["a", "a", "b", "a"]) == ["a", "a.001", "b", "a.002"]


def test_no_parts_and_no_faces_say_what_was_looked_for():
    with pytest.raises(P.PartsError, match="no parts found.*face maps.*material slots"):
        P.read_source_parts(data(3))
    with pytest.raises(P.PartsError, match="no faces"):
        P.read_source_parts(data(0))
    with pytest.raises(P.PartsError, match="3 entries for 6 faces"):
        P.read_source_parts(data(face_map_names=["a"], face_map_index=[0, 0, 0]), P.FACE_MAPS)


def test_blender_own_attributes_never_name_a_part():
    # all faces selected: Blender's .select_poly is true on exactly the faces of face map 0;
    # sharp_face happens to match face map 1 (found by the corpus, docs/reliability.md)
    idx = np.array([0, 0, 0, 1, 1, 1])
    bools = {".select_poly": np.ones(6, bool), "sharp_face": idx == 1, ".hide_poly": idx == 1,
             "body": idx == 0}
    parts = P.parts_from_converted_face_maps(idx, bools, 6)
    assert parts.names == ["body", "face_map_1"]


def test_a_hidden_clashing_face_map_gets_its_recorded_name():
    idx = np.array([0, 0, 1, 1])
    bools = {".temp_face_map_0": idx == 0, ".temp_face_map_1": idx == 1}
    parts = P.parts_from_converted_face_maps(idx, bools, 4, recorded=["position", ".select_poly"])
    assert parts.names == ["position", ".select_poly"]
    d = data(4, int_attributes={"face_maps": idx}, bool_attributes=bools, recorded_parts=["a"])
    assert P.read_source_parts(d).names == ["a", "face_map_1"]


@pytest.mark.parametrize("name", ["position", "material_index", "sharp_face", ".select_poly",
                                  ".hide_poly", "face_maps", ".anything"])
def test_is_blender_attribute(name):
    assert P.is_blender_attribute(name)
    assert not P.is_blender_attribute("head " + name)
