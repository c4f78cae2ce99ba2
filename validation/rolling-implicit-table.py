#!/usr/bin/env python3
"""The step study of the implicit rolling friction (issue 13) as one table: per study folder,
engine and step, the bulk density at each stress level (from each point's consolidation
record) and sigma_c (from the folder's study.csv), with errors against the finest stable step of
the same rolling model, scale and engine.

    validation/rolling-implicit-table.py OUT LABEL=FOLDER [LABEL=FOLDER ...]

LABEL is `<rolling>/<scale>` (e.g. implicit/paper); folders with the same label are one sweep
(e.g. an engine's points in two folders). Writes OUT/table.csv and OUT/table.md. Reads the
points' raw records (runs/<engine>/paper/dt_<D>us/consolidate/consolidation.txt), which are not
in git: run the study commands first."""
import csv
import os
import sys

import importlib.util

# The density reading of the step-drift study (one place for it).
_spec = importlib.util.spec_from_file_location("step_drift_table", os.path.join(os.path.dirname(__file__), "step-drift-table.py"))
_drift = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_drift)
LEVELS_KPA = _drift.LEVELS_KPA
densities = _drift.densities


def study_rows(folder):
    path = os.path.join(folder, "study.csv")
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return list(csv.DictReader(f))


def points(label, folder):
    out = []
    for row in study_rows(folder):
        dt = f"{float(row['dt_us']):g}"
        record = os.path.join(folder, "runs", row["engine"], row["variant"], f"dt_{dt}us", "consolidate", "consolidation.txt")
        rho = densities(record) if os.path.exists(record) else {}
        sigma = [row[f"sigma_c_{l}_pa"] for l in (20, 40, 60, 80)]
        out.append({
            "label": label,
            "folder": folder,
            "engine": row["engine"],
            "variant": row["variant"],
            "dt_us": float(dt),
            "status": row["status"],
            "cpu_s": row["cpu_s"],
            "rho": rho,
            "sigma": [float(s) / 1000.0 if s else None for s in sigma],
        })
    return out


def rel(a, b):
    return None if a is None or b is None or b == 0 else (a - b) / b


def fmt(x, digits=0):
    return "–" if x is None else f"{x:.{digits}f}"


def pct(x):
    return "–" if x is None else f"{100 * x:+.2f} %"


def main(out, specs):
    rows = []
    for spec in specs:
        label, folder = spec.split("=", 1)
        rows.extend(points(label, folder))
    # The reference of each (label, engine): its finest stable paper point.
    refs = {}
    for r in rows:
        if r["variant"] != "paper" or r["status"] != "stable" or not r["rho"]:
            continue
        key = (r["label"], r["engine"])
        if key not in refs or r["dt_us"] < refs[key]["dt_us"]:
            refs[key] = r
    rows.sort(key=lambda r: (r["label"], r["engine"], r["variant"] != "paper", r["variant"], r["dt_us"]))
    os.makedirs(out, exist_ok=True)
    header = ["sweep", "engine", "variant", "dt_us", "status", "cpu_s"]
    header += [f"rho_{l}_kgm3" for l in LEVELS_KPA] + [f"err_rho_{l}" for l in LEVELS_KPA]
    header += [f"sigma_c_{l}_kpa" for l in (20, 40, 60, 80)] + [f"err_sigma_c_{l}" for l in (20, 40, 60, 80)]
    md = [
        "| sweep | engine | variant | dt (µs) | status | CPU (s) | ρ 3 / 20 / 40 / 60 / 80 kPa (kg/m³) | ρ error, max over levels | σc 20 / 40 / 60 / 80 kPa (kPa) | σc error, max |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    with open(os.path.join(out, "table.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for r in rows:
            ref = refs.get((r["label"], r["engine"]))
            stable = r["status"] == "stable"
            e_rho = [rel(r["rho"].get(l), ref["rho"].get(l)) if ref and stable else None for l in LEVELS_KPA]
            e_sig = [rel(a, b) if ref and stable else None for a, b in zip(r["sigma"], ref["sigma"] if ref else [None] * 4)]
            w.writerow(
                [r["label"], r["engine"], r["variant"], f"{r['dt_us']:g}", r["status"], r["cpu_s"]]
                + [fmt(r["rho"].get(l), 1) for l in LEVELS_KPA]
                + [fmt(e, 5) for e in e_rho]
                + [fmt(s, 3) for s in r["sigma"]]
                + [fmt(e, 5) for e in e_sig]
            )
            worst = lambda es: max((abs(e) for e in es if e is not None), default=None)
            status = r["status"] if len(r["status"]) < 40 else r["status"][:40] + "…"
            is_ref = ref is r
            md.append(
                f"| {r['label']} | {r['engine']} | {r['variant']} | {r['dt_us']:g} | {status} | {fmt(float(r['cpu_s']) if r['cpu_s'] else None)} | "
                + " / ".join(fmt(r["rho"].get(l)) for l in LEVELS_KPA)
                + f" | {'reference' if is_ref else pct(worst(e_rho))} | "
                + " / ".join(fmt(s, 2) for s in r["sigma"])
                + f" | {'reference' if is_ref else pct(worst(e_sig))} |"
            )
    with open(os.path.join(out, "table.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    print("\n".join(md))


if __name__ == "__main__":
    if len(sys.argv) < 3:
        print(__doc__)
        sys.exit(2)
    main(sys.argv[1], sys.argv[2:])
