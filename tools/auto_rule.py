#!/usr/bin/env python3
"""How the `auto` method's choice fares on a benchmark run, and what other thresholds would do.

Reads the per-pair JSON of `segtransfer bench --method auto --json FILE` (each pair carries the
accuracy of every method auto ran, under "alternatives", and the signals it decided on, under
data.auto) and prints, per category: the mean accuracy of nearest, skeleton, the per-pair best
of the two (an oracle no rule can beat), and auto's choice, then the same for a grid of
thresholds when --sweep is given. The defaults of AutoOptions were chosen with this script on
the 16 models per category of ../shared/psb (docs/stages/transfer.md says which run).

    .venv/bin/python tools/auto_rule.py out/bench/auto_all.json [--sweep]
"""
from __future__ import annotations

import argparse
import itertools
import json
from collections import defaultdict

GOAL12 = ["Human", "FourLeg", "Ant", "Teddy", "Armadillo", "Bird", "Fish", "Octopus", "Hand",
          "Plier", "Airplane", "Chair"]


def load(path):
    pairs = [p for p in json.load(open(path))["pairs"] if p.get("ok") and "alternatives" in p]
    rows = []
    for p in pairs:
        a = p["data"]["auto"]
        s = a["skeleton"]
        rows.append({
            "category": p["category"], "target": p["target"], "chosen": a["method"],
            "acc": p["label_accuracy"], "nearest": p["alternatives"]["nearest"],
            "skeleton": p["alternatives"].get("skeleton", float("nan")),
            "guided": p["alternatives"].get("nearest_guided", p["alternatives"]["nearest"]),
            "gain": (p["data"].get("auto_guided", {}).get("agreement", 0.0)
                     - p["data"].get("auto_guided", {}).get("agreement_unguided", 0.0)),
            "chamfer": a["nearest"]["chamfer"], "near_share": a["nearest"]["share_distance"],
            "near_thickness": a["nearest"].get("thickness_distance", 0.0),
            "skel_ok": s["ok"], "matched": s.get("matched_share", 0.0),
            "agreement": s.get("agreement", -1.0),
            # the kept realization's part areas and thicknesses, which the comparison uses
            "kept_share": s.get("share_distance", 1.0),
            "kept_thickness": s.get("thickness_distance", 0.0),
            # the plausibility test's: the nearest realization's part areas (auto_method.h)
            "skel_share": s.get("least_share_distance", s.get("share_distance", 1.0))})
    return rows


def rule(r, trust_chamfer, min_matched, max_share, min_gain, min_thickness_gain=0.03,
         disagreement_override=0.2, thickness_weight=1.0, compare_when_tight=True):
    """The decision of choose_auto (transfer/auto_method.cpp) for one pair: the method whose
    accuracy counts ("guided" = the rigid alignment candidate picked by the skeleton).
    min_thickness_gain None: no comparison below the matched share nor on a close fit."""
    rigid = "guided" if r["gain"] >= min_gain else "nearest"
    loose = r["chamfer"] > trust_chamfer
    if not r["skel_ok"]:
        return rigid

    def clearly_better():
        clearly = r["near_thickness"] - r["kept_thickness"] >= min_thickness_gain
        judged = (r["kept_share"] + thickness_weight * r["kept_thickness"]
                  <= r["near_share"] + thickness_weight * r["near_thickness"])
        return clearly and judged

    if r["matched"] < min_matched:
        if (min_thickness_gain is None or (not loose and not compare_when_tight)
                or r["skel_share"] > max_share):
            return rigid
        return "skeleton" if clearly_better() else rigid
    if r["skel_share"] > max_share:
        disagree = 0 <= r["agreement"] < disagreement_override
        return "skeleton" if loose and disagree else rigid
    if not loose:
        if min_thickness_gain is None or not compare_when_tight:
            return rigid
        return "skeleton" if clearly_better() else rigid
    return "skeleton"


def table(rows, pick):
    by = defaultdict(list)
    for r in rows:
        by[r["category"]].append(r)
    out = {}
    for c, rs in sorted(by.items()):
        def m(f):
            return sum(f(r) for r in rs) / len(rs)
        out[c] = {"nearest": m(lambda r: r["nearest"]),
                  "skeleton": m(lambda r: r["skeleton"] if r["skel_ok"] else 0.0),
                  "best": m(lambda r: max(r["nearest"], r["guided"], r["skeleton"] if r["skel_ok"] else 0)),
                  "auto": m(lambda r: r[pick(r)] if pick(r) != "skeleton" or r["skel_ok"]
                            else r["nearest"])}
    return out


def summary(t):
    g = [c for c in GOAL12 if c in t]
    mean12 = sum(t[c]["auto"] for c in g) / max(1, len(g))
    worse = [c for c in t if t[c]["auto"] < max(t[c]["nearest"], t[c]["skeleton"]) - 0.005]
    mean_all = sum(v["auto"] for v in t.values()) / max(1, len(t))
    return mean12, mean_all, worse


def markdown(rows, t, tsv_path):
    import csv
    with open(tsv_path, newline="") as f:
        tsv = list(csv.DictReader(f, delimiter="\t"))
    auto = {r["category"]: r for r in tsv if r["row"] != "reference"}
    ref = {r["category"]: r for r in tsv if r["row"] == "reference"}
    print("| category | nearest | skeleton | **auto** | best of the three per pair | skeleton "
          "chosen | auto CD | reference CD | auto RI | reference RI | s/pair |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for c, v in t.items():
        cats = [r for r in rows if r["category"] == c]
        mark = "" if v["auto"] >= max(v["nearest"], v["skeleton"]) - 0.005 else " (below)"
        print(f"| {c}{' (goal)' if c in GOAL12 else ''} | {v['nearest']:.3f} | {v['skeleton']:.3f} "
              f"| **{v['auto']:.3f}**{mark} | {v['best']:.3f} "
              f"| {sum(r['chosen'] == 'skeleton' for r in cats)}/{len(cats)} "
              f"| {auto[c]['CD']} | {ref[c]['CD']} | {auto[c]['RI']} | {ref[c]['RI']} "
              f"| {auto[c]['sec_pair']} |")
    g = [c for c in GOAL12 if c in t]
    for name, cs in (("mean, 12 goal categories", g), ("mean, all 19", list(t))):
        m = {k: sum(t[c][k] for c in cs) / len(cs) for k in ("nearest", "skeleton", "auto", "best")}
        print(f"| {name} | {m['nearest']:.3f} | {m['skeleton']:.3f} | **{m['auto']:.3f}** "
              f"| {m['best']:.3f} | | | | | | |")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("json")
    ap.add_argument("--sweep", action="store_true", help="try a grid of thresholds")
    ap.add_argument("--table", metavar="TSV",
                    help="print the Markdown table of docs/benchmarks.md, with the partition "
                         "metrics from this bench TSV of the same run")
    args = ap.parse_args()
    rows = load(args.json)
    t = table(rows, lambda r: "acc")  # what auto returned
    print(f"{'category':10s} {'nearest':>8s} {'skeleton':>8s} {'best':>8s} {'auto':>8s}  pairs: chamfer")
    for c, v in t.items():
        cats = [r for r in rows if r["category"] == c]
        chams = sorted(r["chamfer"] for r in cats)
        print(f"{c:10s} {v['nearest']:8.3f} {v['skeleton']:8.3f} {v['best']:8.3f} {v['auto']:8.3f}"
              f"  median chamfer {chams[len(chams) // 2]:.3f}, skeleton chosen "
              f"{sum(r['chosen'] == 'skeleton' for r in cats)}/{len(cats)}")
    m12, mall, worse = summary(t)
    print(f"auto: mean over the 12 goal categories {m12:.3f}, over all {mall:.3f}; "
          f"below the better method in: {', '.join(worse) or 'none'}")
    if args.table:
        markdown(rows, t, args.table)
    if args.sweep:
        results = []
        for tc, mm, mx, mg, tg in itertools.product([0.06, 0.07, 0.08, 0.09, 0.1, 0.12],
                                                    [0.0, 0.3, 0.5, 0.6, 0.7],
                                                    [0.2, 0.25, 0.3, 0.35, 1.0],
                                                    [0.05, 0.1, 0.2, 1.1],
                                                    [None, 0.0, 0.03, 0.05, 0.1]):
            tt = table(rows, lambda r: rule(r, tc, mm, mx, mg, tg))
            m12, mall, worse = summary(tt)
            results.append((len(worse), -mall, tc, mm, mx, mg, tg, m12, worse))
        results.sort(key=lambda x: (x[1], x[0]))
        for w, nm, tc, mm, mx, mg, tg, m12, worse in results[:15]:
            print(f"trust_chamfer={tc} min_matched_share={mm} max_share_distance={mx} "
                  f"min_agreement_gain={mg} min_thickness_gain={tg}: mean12 {m12:.3f} "
                  f"all {-nm:.3f} below the better method in {w}: {', '.join(worse)}")


if __name__ == "__main__":
    main()
