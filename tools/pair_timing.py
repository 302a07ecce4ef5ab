#!/usr/bin/env python3
"""Seconds of one source -> target transfer through the CLI, for several option variants.

Runs `segtransfer transfer` `--runs` times per variant, the variants interleaved (so load from
others hits them alike), and prints the median of the report's seconds: preparing the source,
the target, and their sum (the pair). Each variant is one `--set` value (or "" for the defaults);
`--cli` given more than once times each program with each variant (two builds of the same code,
say a unity and a file-by-file one).

    .venv/bin/python tools/pair_timing.py build/psb/off/2.off build/psb/seg/2/2_0.seg \\
        build/psb/off/6.off --variant skeleton_transfer.second_opinion=true \\
        --variant skeleton_transfer.second_opinion=false
"""
from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("source")
    ap.add_argument("labels")
    ap.add_argument("target")
    ap.add_argument("--variant", action="append", default=[], help="one --set value; repeatable")
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--stage", action="append", default=[],
                    help="also the median seconds of this report stage, the source's and the "
                         "target's (e.g. thickness); repeatable")
    ap.add_argument("--cli", action="append", default=[],
                    help="the segtransfer program (default build/release/bin/segtransfer); repeatable")
    args = ap.parse_args()
    clis = args.cli or [str(ROOT / "build/release/bin/segtransfer")]
    runs = [(cli, v) for cli in clis for v in (args.variant or [""])]
    times: dict[tuple[str, str], list[tuple[float, float]]] = {run: [] for run in runs}
    stages: dict[tuple[str, str], list[tuple[float, float]]] = {
        (run, s): [] for run in runs for s in args.stage}
    with tempfile.TemporaryDirectory() as tmp:
        report = Path(tmp) / "report.json"
        for _ in range(args.runs):
            for cli, v in runs:
                cmd = [cli, "transfer", args.source, args.labels, args.target, "--out", tmp,
                       "--jobs", str(args.jobs), "--report", str(report)]
                if v:
                    cmd += ["--set", v]
                subprocess.run(cmd, check=True, capture_output=True)
                r = json.loads(report.read_text())
                times[(cli, v)].append((r["seconds"]["prepare_source"],
                                        r["targets"][0]["seconds"]["total"]))
                for s in args.stage:
                    stages[((cli, v), s)].append((r["seconds"].get(s, 0.0),
                                                  r["targets"][0]["seconds"].get(s, 0.0)))
    for (cli, v), ts in times.items():
        prep = statistics.median(t[0] for t in ts)
        target = statistics.median(t[1] for t in ts)
        pair = statistics.median(t[0] + t[1] for t in ts)
        name = (cli + ": " if len(clis) > 1 else "") + (v or "defaults")
        print(f"{name}: prepare the source {prep:.3f} s, the target {target:.3f} s, "
              f"the pair {pair:.3f} s (median of {len(ts)})")
        for s in args.stage:
            st = stages[((cli, v), s)]
            print(f"    {s}: the source {statistics.median(t[0] for t in st):.3f} s, "
                  f"the target {statistics.median(t[1] for t in st):.3f} s")


if __name__ == "__main__":
    main()
