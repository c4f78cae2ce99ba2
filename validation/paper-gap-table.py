#!/usr/bin/env python3
"""The table of validation/paper-gap.md: each candidate's fill, bulk density and sigma_c against
the reference run, the noise floor and the paper's DEM (issue 15).

    validation/paper-gap-table.py OUT.csv REF=FOLDER [LABEL=FOLDER ...] [--twin LABEL ...]

FOLDER is an `eepa-validate consolidation` report (FOLDER/curves/bulk_density_levels.csv,
FOLDER/curves/flow_function.csv, FOLDER/curves/dem/unconfined_L_smoothed.csv) of eepa-dem
(source `dem`); FOLDER may end in `@SOURCE` for another pipeline of the report. The first run
is the reference; runs named with --twin are the reference again from another start (a moved
packing, another rain). The columns "vs ref" compare with the mean of the reference and its
twins; the noise floor is the largest difference between two of them, per quantity. Coordination numbers come from
FOLDER/runs/fill/packing.data when it is there (the harness's fill; sensitivity/coordination.py's
count: centre distance below the mean diameter) with the filled bulk density, the mass over the
mould's area times the top of the highest sphere (kept in FOLDER/fill-state.csv, since the
packings are not committed).
"""
import csv
import math
import sys
from collections import defaultdict
from pathlib import Path

LEVELS = (20, 40, 60, 80)
STATES = ("initial", "20 kPa", "40 kPa", "60 kPa", "80 kPa")
PAPER_DENSITY = {"initial": 1880.0, "20 kPa": 2085.02, "40 kPa": 2237.25, "60 kPa": 2357.11, "80 kPa": 2447.89}
PAPER_SIGMA_C = {20: 2.1, 40: 4.4, 60: 6.9, 80: 9.6}


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def fill_state(packing: Path, rmould=0.0065):
    """(coordination number, filled bulk density kg/m3 = mass / (mould area x top of the
    highest sphere above the base at z = 0), mass kg) of a packing."""
    lines = packing.read_text().splitlines()
    start = next(k for k, l in enumerate(lines) if l.startswith("Atoms"))
    atoms = []
    for l in lines[start + 1:]:
        if not l.strip():
            if atoms:
                break
            continue
        if l[0].isalpha():
            break
        v = [float(x) for x in l.split()[:7]]
        atoms.append((v[2], v[4:7], v[3]))
    cell, grid = 1.1e-3, defaultdict(list)
    key = lambda p: tuple(int(math.floor(c / cell)) for c in p)
    for k, (_, p, _) in enumerate(atoms):
        grid[key(p)].append(k)
    contacts = 0
    for k, (d, p, _) in enumerate(atoms):
        cx, cy, cz = key(p)
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for dz in (-1, 0, 1):
                    for j in grid.get((cx + dx, cy + dy, cz + dz), ()):
                        if j > k and math.dist(p, atoms[j][1]) < (d + atoms[j][0]) / 2:
                            contacts += 1
    mass = sum(rho * math.pi * d ** 3 / 6.0 for d, _, rho in atoms)
    top = max(p[2] + d / 2 for d, p, _ in atoms)
    return 2.0 * contacts / len(atoms), mass / (math.pi * rmould ** 2 * top), mass


def peak(curve: Path, cap: float):
    values = [float(r["stress_pa"]) for r in rows(curve) if float(r["strain"]) <= cap]
    return max(values) / 1e3 if values else float("nan")


def load(label, spec):
    folder, _, source = spec.partition("@")
    folder, source = Path(folder), source or "dem"
    density = {r["state"]: float(r["bulk_density_kgm3"]) for r in rows(folder / "curves/bulk_density_levels.csv") if r["source"] == source}
    sigma = {int(float(r["sigma1_kpa"])): float(r["sigma_c_kpa"]) for r in rows(folder / "curves/flow_function.csv") if r["source"] == source and r["sigma_c_kpa"]}
    sigma10 = {}
    for level in LEVELS:
        curve = folder / "curves" / source / f"unconfined_{level}_smoothed.csv"
        sigma10[level] = peak(curve, 0.10) if curve.exists() else float("nan")
    c, fill_density, mass = None, None, None
    # Every pipeline of a report starts from its one fill. The packing is not committed; its
    # numbers are, in fill-state.csv (written here).
    cache = folder / "fill-state.csv"
    if (folder / "runs/fill/packing.data").exists():
        c, fill_density, mass = fill_state(folder / "runs/fill/packing.data")
        cache.write_text(f"coordination,fill_density_kgm3,mass_kg\n{c:.4f},{fill_density:.2f},{mass:.9e}\n")
    elif cache.exists():
        row = rows(cache)[0]
        c, fill_density, mass = float(row["coordination"]), float(row["fill_density_kgm3"]), float(row["mass_kg"])
    # Bulk density at the end of unloading (where the compression starts): the mass over the
    # mould's area times the platen height then (kept in curves/SOURCE/unloaded.csv).
    rebound = folder / "curves" / source / "unloaded.csv"
    raw = {level: folder / "curves" / source / f"unconfined_{level}.csv" for level in LEVELS}
    if all(f.exists() for f in raw.values()):
        with open(rebound, "w") as f:
            f.write("level_kpa,platen_height_at_start_of_compression_m\n")
            for level, path in raw.items():
                start = next(r for r in rows(path) if float(r["strain"]) == 0.0)
                f.write(f"{level},{start['platen_z_m']}\n")
    heights = {int(r["level_kpa"]): float(r["platen_height_at_start_of_compression_m"]) for r in rows(rebound)} if rebound.exists() else {}
    unloaded = {level: mass / (math.pi * 0.0065 ** 2 * h) for level, h in heights.items()} if mass else {}
    return {
        "label": label,
        "C": c,
        "fill_density": fill_density,
        "density": density,
        "sigma_c": sigma,
        "sigma_c_10": sigma10,
        "unloaded": unloaded,
    }


def rel(a, b):
    return (a - b) / b if a is not None and b and not math.isnan(a) else float("nan")


def main():
    args = sys.argv[1:]
    if len(args) < 2:
        sys.exit(__doc__)
    out, twins, runs = Path(args[0]), set(), []
    k = 1
    while k < len(args):
        if args[k] == "--twin":
            twins.add(args[k + 1])
            k += 2
            continue
        label, _, spec = args[k].partition("=")
        if not spec:
            sys.exit(f"'{args[k]}': expected LABEL=FOLDER")
        runs.append(load(label, spec))
        k += 1
    # The reference: the first run and its twins, averaged; the floor: the largest difference
    # between two of them, relative to that mean.
    group = [runs[0]] + [t for t in runs if t["label"] in twins]
    mean = lambda key, x: sum(t[key][x] for t in group) / len(group) if all(x in t[key] for t in group) else None
    ref = {"label": " and ".join(t["label"] for t in group) if len(group) > 1 else runs[0]["label"],
           "density": {x: mean("density", x) for x in STATES}, "sigma_c": {l: mean("sigma_c", l) for l in LEVELS}}
    spread = lambda key, x: (max(t[key][x] for t in group) - min(t[key][x] for t in group)) / ref[key][x] if ref[key][x] else float("nan")
    per_state = [spread("density", x) for x in STATES]
    per_level = [spread("sigma_c", l) for l in LEVELS]
    floor_d, floor_s = max(per_state), max(per_level)
    fmt = lambda v, f: "–" if v is None or (isinstance(v, float) and math.isnan(v)) else f.format(v)
    with open(out, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["run", "coordination", "fill_density"] + [f"density_{s.split()[0] if s != 'initial' else '3'}kPa" for s in STATES]
                   + [f"sigma_c_{l}kPa" for l in LEVELS] + [f"sigma_c_10pct_{l}kPa" for l in LEVELS] + [f"density_unloaded_{l}kPa" for l in LEVELS])
        for r in runs:
            w.writerow([r["label"], fmt(r["C"], "{:.3f}"), fmt(r["fill_density"], "{:.1f}")] + [fmt(r["density"].get(s), "{:.1f}") for s in STATES]
                       + [fmt(r["sigma_c"].get(l), "{:.3f}") for l in LEVELS] + [fmt(r["sigma_c_10"][l], "{:.3f}") for l in LEVELS] + [fmt(r["unloaded"].get(l), "{:.1f}") for l in LEVELS])
    print(f"Reference: the mean of {ref['label']}; noise floor: the largest difference between two of them: "
          f"bulk density {100 * floor_d:.2f} % (3 / 20 / 40 / 60 / 80 kPa: {' / '.join(f'{100 * v:.1f}' for v in per_state)} %), "
          f"sigma_c {100 * floor_s:.0f} % (20 / 40 / 60 / 80 kPa: {' / '.join(f'{100 * v:.0f}' for v in per_level)} %).\n")
    print("| run | fill C, ρ (kg/m³) | ρ 3 / 20 / 40 / 60 / 80 kPa (kg/m³) | ρ vs ref (%) | ρ vs paper (%) | σc 20 / 40 / 60 / 80 kPa (kPa) | σc vs ref (%) | σc vs paper (%) | σc ≤ 10 % strain vs paper (%) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in runs:
        d = [r["density"].get(s) for s in STATES]
        s = [r["sigma_c"].get(l) for l in LEVELS]
        print(
            f"| {r['label']} | {fmt(r['C'], '{:.2f}')}, {fmt(r['fill_density'], '{:.0f}')} | " + " / ".join(fmt(v, "{:.0f}") for v in d)
            + " | " + " ".join(fmt(100 * rel(r["density"].get(x), ref["density"].get(x)), "{:+.1f}") for x in STATES)
            + " | " + " ".join(fmt(100 * rel(r["density"].get(x), PAPER_DENSITY[x]), "{:+.1f}") for x in STATES)
            + " | " + " / ".join(fmt(v, "{:.2f}") for v in s)
            + " | " + " ".join(fmt(100 * rel(r["sigma_c"].get(l), ref["sigma_c"].get(l)), "{:+.0f}") for l in LEVELS)
            + " | " + " ".join(fmt(100 * rel(r["sigma_c"].get(l), PAPER_SIGMA_C[l]), "{:+.0f}") for l in LEVELS)
            + " | " + " ".join(fmt(100 * rel(r["sigma_c_10"][l], PAPER_SIGMA_C[l]), "{:+.0f}") for l in LEVELS)
            + " |"
        )
    print(f"| paper DEM | ≈ 4, – | " + " / ".join(f"{PAPER_DENSITY[x]:.0f}" for x in STATES) + " | | | "
          + " / ".join(f"{PAPER_SIGMA_C[l]:.1f}" for l in LEVELS) + " | | | |")
    print("\nBulk density at the end of unloading (where the unconfined compression starts), kg/m³, and against the paper's Table 3:\n")
    print("| run | ρ unloaded 20 / 40 / 60 / 80 kPa | vs paper (%) | rebound from the level (%) |")
    print("|---|---|---|---|")
    for r in runs:
        u = r["unloaded"]
        print(f"| {r['label']} | " + " / ".join(fmt(u.get(l), "{:.0f}") for l in LEVELS)
              + " | " + " ".join(fmt(100 * rel(u.get(l), PAPER_DENSITY[f"{l} kPa"]), "{:+.1f}") for l in LEVELS)
              + " | " + " ".join(fmt(100 * rel(u.get(l), r["density"].get(f"{l} kPa")), "{:+.1f}") for l in LEVELS) + " |")


if __name__ == "__main__":
    main()
