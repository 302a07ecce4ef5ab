"""The skeleton and correspondence calls of the Python module, on the conftest blobs and, when
the benchmark is unpacked, on two benchmark humans."""

from __future__ import annotations

import os

import pytest

import segtransfer

from conftest import blob


def _mesh(**kw):
    positions, indices, sizes, _ = blob(**kw)
    return segtransfer.Mesh(positions, indices, sizes)


def test_skeleton_is_a_dict_in_the_json_form():
    s = segtransfer.skeleton(_mesh())
    assert set(s) >= {"nodes", "links", "report"}
    assert s["nodes"] and len(s["nodes"][0]["position"]) == 3
    owned = sorted(v for n in s["nodes"] for v in n["vertices"])
    assert owned == list(range(len(owned)))


def test_match_returns_pairs_costs_and_tree_nodes():
    a, b = _mesh(), _mesh(scale=1.3)
    m = segtransfer.match(a, b)
    for key in ("source", "target", "node_pairs", "link_pairs", "unmatched", "costs",
                "tree_nodes_explored", "stopped_early"):
        assert key in m
    assert all(len(p) == 2 for p in m["node_pairs"])


def test_match_keeps_the_realization_the_others_agree_with():
    a, b = _mesh(), _mesh(scale=1.3)
    d = segtransfer.match(a, b)["report"]["data"]["match_realizations"]
    assert len(d["names"]) == 8 and len(d["consensus"]) == 8
    assert d["chosen"] in d["names"]
    assert d["consensus"][d["names"].index(d["chosen"])] == max(d["consensus"])
    one = segtransfer.match(a, b, {"correspond": {"match_draws": 1}})["report"]["data"]
    assert one["match_realizations"]["names"] == ["first"]
    with pytest.raises(segtransfer.InputError, match="match_draws"):
        segtransfer.match(a, b, {"correspond": {"match_draws": 7}})


def test_bad_options_name_the_key():
    with pytest.raises(segtransfer.InputError, match="correspond.nope"):
        segtransfer.match(_mesh(), _mesh(), {"correspond": {"nope": 1}})


def test_skeleton_correspondence_has_the_overlay_keys():
    d = segtransfer.skeleton_correspondence(_mesh(), _mesh(scale=0.8))
    for side in ("source", "target"):
        nodes, links, match = d[f"{side}_nodes"], d[f"{side}_links"], d[f"{side}_link_match"]
        assert all(len(p) == 3 for p in nodes)
        assert len(match) == len(links)
        other = len(d["target_links" if side == "source" else "source_links"])
        assert all(-1 <= m < other for m in match)
        assert all(0 <= n < len(nodes) for link in links for n in link)


PSB = os.path.join(os.path.dirname(__file__), "..", "..", "..", "build", "psb", "off")


@pytest.mark.skipif(not os.path.exists(os.path.join(PSB, "1.off")),
                    reason="benchmark not unpacked in build/psb")
def test_two_benchmark_humans_match_most_links():
    a = segtransfer.read_mesh(os.path.join(PSB, "1.off"))
    b = segtransfer.read_mesh(os.path.join(PSB, "2.off"))
    d = segtransfer.skeleton_correspondence(a, b)
    matched = sum(1 for m in d["target_link_match"] if m >= 0)
    assert matched >= len(d["target_links"]) // 2
