#!/usr/bin/env python3
"""Tables of validation/step-drift.sh: bulk density at each stress level per variant and step,
and each variant's change from 0.5 to 2 us against the paper set-up's.
    validation/step-drift-table.py OUT      (writes OUT/table.csv and OUT/table.md)"""
import csv
import os
import sys

LEVELS_KPA = (3, 20, 40, 60, 80)
STEPS_US = ("0.5", "1", "2")


def densities(path):
    """Bulk density at the first record whose platen stress reaches each level, kg/m^3."""
    rows = []
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            rows.append([float(x) for x in line.split()])
    out = {}
    for level in LEVELS_KPA:
        row = next((r for r in rows if r[3] >= level * 1000.0), None)
        out[level] = row[4] if row else None
    return out


def mean_erot(point):
    """Mean rotational kinetic energy over the thermo rows of thermo.txt, J (None without it)."""
    path = os.path.join(point, "thermo.txt")
    if not os.path.exists(path):
        return None
    values = [float(line.split()[2]) for line in open(path) if line.strip()]
    return sum(values) / len(values) if values else None


def main(out):
    variants = sorted(v for v in os.listdir(out) if os.path.isdir(os.path.join(out, v)))
    variants.sort(key=lambda v: v != "paper")
    table = {}
    erots = {}
    with open(os.path.join(out, "table.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["variant", "dt_us", "cpu_s"] + [f"density_{l}_kgm3" for l in LEVELS_KPA] + ["mean_erotate_j"])
        for v in variants:
            for dt in STEPS_US:
                p = os.path.join(out, v, f"dt{dt}")
                rec = os.path.join(p, "consolidation.txt")
                if not os.path.exists(rec):
                    continue
                d = densities(rec)
                cpu = open(os.path.join(p, "cpu.txt")).read().strip() if os.path.exists(os.path.join(p, "cpu.txt")) else ""
                erot = mean_erot(p)
                table[(v, dt)] = d
                erots[(v, dt)] = erot
                w.writerow([v, dt, cpu] + ["" if d[l] is None else f"{d[l]:.1f}" for l in LEVELS_KPA] + ["" if erot is None else f"{erot:.4e}"])
    lines = [
        "| variant | ρ (kg/m³) at 20 / 40 / 60 / 80 kPa, dt 0.5 µs | dt 1 µs | dt 2 µs | ρ change 0.5 → 2 µs (mean of the levels) | mean rotational KE at 0.5 / 1 / 2 µs (nJ) |",
        "|---|---|---|---|---|---|",
    ]
    for v in variants:
        cells = []
        for dt in STEPS_US:
            d = table.get((v, dt))
            cells.append(" / ".join("–" if d is None or d[l] is None else f"{d[l]:.0f}" for l in LEVELS_KPA[1:]) if d else "–")
        a, b = table.get((v, "0.5")), table.get((v, "2"))
        change = "–"
        if a and b:
            rel = [b[l] / a[l] - 1 for l in LEVELS_KPA[1:] if a[l] and b[l]]
            if rel:
                change = f"{100 * sum(rel) / len(rel):+.1f} %"
        rot = " / ".join("–" if erots.get((v, dt)) is None else f"{1e9 * erots[(v, dt)]:.2f}" for dt in STEPS_US)
        lines.append(f"| {v} | {cells[0]} | {cells[1]} | {cells[2]} | {change} | {rot} |")
    with open(os.path.join(out, "table.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
