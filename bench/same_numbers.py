"""The guard that a change to the engine changes no number.

Runs four sweeps through the command line (so it works on any version of the code)
and writes every design's ``height_m`` and ``checked_height_m`` to a CSV; with
``--compare OLD.csv`` it also says whether the two tables are identical to the last
digit (exit status 1 if they are not).

    python bench/same_numbers.py --out /tmp/before.csv              # old code
    python bench/same_numbers.py --out /tmp/after.csv --compare /tmp/before.csv
"""

from __future__ import annotations

import argparse
import csv
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SWEEPS = [  # (preset, hip range, knee range or None)
    ("seed-1dof", "1:40:1", None),
    ("mini-cheetah-1dof", "2:30:2", None),
    ("seed-2dof", "8:12:1", "8:12:1"),
    ("mini-cheetah-2dof", "3:11:2", "3:11:2"),
]
# The engine compared as it was measured: the physical presets now keep the body 0.05 m
# clear of the ground (leg.hip_clearance), which moves their numbers on purpose.
OVERRIDES = {"mini-cheetah-1dof": ["leg.hip_clearance=0"],
             "mini-cheetah-2dof": ["leg.hip_clearance=0"]}
COLUMNS = ["height_m", "checked_height_m"]


def run_sweeps(actuopt: str, workers: int) -> list[dict]:
    rows = []
    with tempfile.TemporaryDirectory() as scratch:
        for preset, hip, knee in SWEEPS:
            out = Path(scratch) / preset
            cmd = [actuopt, "sweep", "--preset", preset, "--hip", hip, "--out", str(out),
                   "--quiet", "--no-figures", "--workers", str(workers)]
            if knee:
                cmd += ["--knee", knee]
            for override in OVERRIDES.get(preset, []):
                cmd += ["--set", override]
            start = time.perf_counter()
            subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
            print(f"{preset}: {time.perf_counter() - start:.0f} s", file=sys.stderr)
            with open(out / "results.csv", newline="") as f:
                for row in csv.DictReader(f):
                    rows.append({"preset": preset, "hip_ratio": row["hip_ratio"],
                                 "knee_ratio": row.get("knee_ratio", ""),
                                 **{c: row[c] for c in COLUMNS}})
    return rows


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, type=Path)
    parser.add_argument("--compare", type=Path)
    parser.add_argument("--actuopt", default=str(Path(sys.executable).with_name("actuopt")))
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    rows = run_sweeps(args.actuopt, args.workers)
    with open(args.out, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    if args.compare is None:
        return 0
    with open(args.compare, newline="") as f:
        old = list(csv.DictReader(f))
    with open(args.out, newline="") as f:
        new = list(csv.DictReader(f))
    changed = [(a, b) for a, b in zip(old, new) if a != b]
    print(f"{len(new)} designs; {len(old)} before; {len(changed)} differ")
    for a, b in changed[:20]:
        print(f"  before {a}\n  after  {b}")
    return 0 if len(old) == len(new) and not changed else 1


if __name__ == "__main__":
    sys.exit(main())
