#!/usr/bin/env python3
"""sigma_c read in several ways from the smoothed unconfined curves a consolidation report has
committed (FOLDER/curves/ENGINE/unconfined_L_smoothed.csv: strain, stress_pa, the harness's own
moving average), for issue 15's question of how much of the strength gap is the reading.

    validation/sigma-c-readings.py OUT.csv LABEL=FOLDER/curves/ENGINE ...

Readings, per level (20/40/60/80 kPa), kPa:
  peak<=E    the largest smoothed stress up to strain E (0.02, 0.05, 0.10, 0.15); peak<=0.15 is
             the harness's sigma_c (the deck stops at 15 %)
  corr<=0.15 the same with the area of a sample that bulges at constant volume, A0 / (1 - eps):
             stress x (1 - eps)
  plateau    the mean smoothed stress from 5 % to 10 % strain (where a ductile sample holds its
             strength; the paper's DEM "peak strength is achieved and maintained")
Prints a markdown table (one row per folder and reading) and writes every number to OUT.csv.
"""
import csv
import sys
from pathlib import Path

LEVELS = (20, 40, 60, 80)
READINGS = ("peak<=0.02", "peak<=0.05", "peak<=0.10", "peak<=0.15", "corr<=0.15", "plateau 5-10%")


def curve(folder: Path, level: int):
    path = folder / f"unconfined_{level}_smoothed.csv"
    with open(path) as f:
        rows = [(float(r["strain"]), float(r["stress_pa"])) for r in csv.DictReader(f)]
    if not rows:
        sys.exit(f"{path}: no points")
    return rows


def readings(rows):
    def peak(cap):
        values = [s for e, s in rows if e <= cap]
        return max(values) if values else float("nan")

    plateau = [s for e, s in rows if 0.05 <= e <= 0.10]
    return {
        "peak<=0.02": peak(0.02),
        "peak<=0.05": peak(0.05),
        "peak<=0.10": peak(0.10),
        "peak<=0.15": peak(0.15),
        "corr<=0.15": max(s * (1.0 - e) for e, s in rows if e <= 0.15),
        "plateau 5-10%": sum(plateau) / len(plateau) if plateau else float("nan"),
    }


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    out = Path(sys.argv[1])
    table = []
    for arg in sys.argv[2:]:
        label, _, folder = arg.partition("=")
        if not folder:
            sys.exit(f"'{arg}': expected LABEL=FOLDER")
        per_level = {level: readings(curve(Path(folder), level)) for level in LEVELS}
        for name in READINGS:
            table.append((label, name, [per_level[level][name] / 1e3 for level in LEVELS]))
    with open(out, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["run", "reading"] + [f"sigma_c_{level}kPa_kPa" for level in LEVELS])
        for label, name, values in table:
            w.writerow([label, name] + [f"{v:.4f}" for v in values])
    print("| run | reading | " + " | ".join(f"{level} kPa" for level in LEVELS) + " |")
    print("|---|---|" + "---|" * len(LEVELS))
    for label, name, values in table:
        print(f"| {label} | {name} | " + " | ".join(f"{v:.2f}" for v in values) + " |")


if __name__ == "__main__":
    main()
