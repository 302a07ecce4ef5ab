"""Turns the TSV of `segtransfer bench --out FILE.tsv` into a Markdown table for docs/benchmarks.md.

Usage: tools/bench_table.py FILE.tsv [--stages]
"""

from __future__ import annotations

import argparse
import csv
import sys


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("tsv")
    parser.add_argument("--stages", action="store_true", help="add the per-stage seconds columns")
    args = parser.parse_args()
    with open(args.tsv, newline="") as f:
        rows = list(csv.DictReader(f, delimiter="\t"))
    if not rows:
        return 1
    stages = [k for k in rows[0] if k.startswith("sec_") and k != "sec_pair"] if args.stages else []
    head = ["category", "row", "pairs", "acc mean", "acc min", "CD", "HD", "RI", "GCE", "LCE",
            "s/pair"] + [s[4:] for s in stages]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for r in rows:
        cells = [r["category"], r["row"], r["pairs"] + (f" ({r['failed']} failed)" if r["failed"] not in ("", "0") else ""),
                 r["acc_mean"], r["acc_min"], r["CD"], r["HD"], r["RI"], r["GCE"], r["LCE"],
                 r["sec_pair"]] + [r[s] for s in stages]
        if r["row"] == "reference":
            cells = [c if i > 1 else ("" if i == 0 else "reference") for i, c in enumerate(cells)]
        print("| " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
