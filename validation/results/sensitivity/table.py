#!/usr/bin/env python3
"""Sensitivity table of the CI-scale eepa-dem runs: sigma_c and bulk density per level, per
variant, relative to the baseline (mean of the baseline and its two perturbed twins)."""
import csv, math, os, subprocess, sys
OUT = sys.argv[1]; variants = sys.argv[2:]
LV = [20, 40, 60, 80]
def read(v):
    sc = {}; rho = {}
    for r in csv.DictReader(open(f"{OUT}/{v}/curves/flow_function.csv")):
        if r['source'].startswith('dem'):
            sc.setdefault(r['source'], {})[int(float(r['sigma1_kpa']))] = float(r['sigma_c_kpa']) if r['sigma_c_kpa'] else math.nan
    for r in csv.DictReader(open(f"{OUT}/{v}/curves/bulk_density_levels.csv")):
        if r['source'].startswith('dem'):
            k = 3 if r['state'] == 'initial' else int(float(r['stress_kpa']))
            rho.setdefault(r['source'], {})[k] = float(r['bulk_density_kgm3'])
    return sc, rho
def filled(v):
    p = f"{OUT}/{v}/runs/fill/packing.data"
    line = subprocess.run(["python3", os.path.join(os.path.dirname(os.path.abspath(__file__)), "coordination.py"), p], capture_output=True, text=True).stdout
    c = float(line.split("mean coordination ")[1].split(",")[0]); top = float(line.split("top=")[1].split(" mm")[0])
    return c, top
def mean(x): return sum(x) / len(x)
def sd(x):
    m = mean(x); return math.sqrt(sum((a - m) ** 2 for a in x) / (len(x) - 1))
bsc, brho = read("base")
base_sc = {l: mean([bsc[s][l] for s in bsc]) for l in LV}
base_rho = {l: mean([brho[s][l] for s in brho]) for l in [3] + LV}
sd_sc = {l: sd([bsc[s][l] for s in bsc]) / base_sc[l] for l in LV}
sd_rho = {l: sd([brho[s][l] for s in brho]) / base_rho[l] for l in [3] + LV}
paper_sc = {20: 2.1, 40: 4.4, 60: 6.9, 80: 9.6}; paper_rho = {3: 1880, 20: 2085.02, 40: 2237.25, 60: 2357.11, 80: 2447.89}
hdr = "| variant | fill: C, top (mm) | " + " | ".join(f"σc {l}" for l in LV) + " | " + " | ".join(f"ρ {l}" for l in ["3"] + [str(l) for l in LV]) + " |"
print(hdr); print("|" + "---|" * (2 + 4 + 5))
c, top = filled("base")
print(f"| baseline (mean of 3: base + 2 twins) | {c:.2f}, {top:.1f} | " + " | ".join(f"{base_sc[l]:.2f} kPa" for l in LV) + " | " + " | ".join(f"{base_rho[l]:.0f}" for l in [3] + LV) + " |")
print("| baseline scatter (1 s.d. of the 3, relative) | | " + " | ".join(f"±{100*sd_sc[l]:.0f} %" for l in LV) + " | " + " | ".join(f"±{100*sd_rho[l]:.1f} %" for l in [3] + LV) + " |")
print("| paper DEM, relative to the baseline | | " + " | ".join(f"{100*(paper_sc[l]/base_sc[l]-1):+.0f} %" for l in LV) + " | " + " | ".join(f"{100*(paper_rho[l]/base_rho[l]-1):+.1f} %" for l in [3] + LV) + " |")
for v in variants:
    if not os.path.exists(f"{OUT}/{v}/curves/flow_function.csv"):
        print(f"| {v} | (no result) |"); continue
    sc, rho = read(v); sc = sc["dem"]; rho = rho["dem"]
    c, top = filled(v)
    cells = []
    for l in LV:
        x = sc.get(l, math.nan)
        cells.append("–" if math.isnan(x) else f"{100*(x/base_sc[l]-1):+.0f} %")
    rcells = [f"{100*(rho[l]/base_rho[l]-1):+.1f} %" if l in rho else "–" for l in [3] + LV]
    print(f"| {v} | {c:.2f}, {top:.1f} | " + " | ".join(cells) + " | " + " | ".join(rcells) + " |")
