#!/usr/bin/env python3
"""The scatter of a tutorial deck's outcome in LIGGGHTS 3.8 and in eepa-dem, from the last bits of
the insertion alone.

    validation/liggghts-scatter.py --deck newModels [--runs 8] [--work DIR] [--eepa-dem PATH]

liggghts-decks.py compares eepa-dem's one run with four LIGGGHTS runs; where the outcome of a
chaotic deck scatters, four runs estimate σ loosely, and eepa-dem's own scatter is not
measured. Here both engines run the same `runs` decks: the deck itself (k = 0) and its twins,
the insertion velocity times 1 − k·1e-12 (liggghts-decks.py's `perturbed`), one LIGGGHTS and
one eepa-dem run side by side on the two cores. For each outcome (the bed's mean height, the
kinetic energy of the last ten thermo rows) it prints and writes both samples, their means and
standard deviations, and the difference of the means over its standard error
t = (mean_d − mean_L) / sqrt(σ_L²/n + σ_d²/n): |t| of a few says the engines' outcomes come from
distributions whose means differ; |t| ≤ 2 that the runs cannot tell them apart.
Writes validation/results/liggghts-decks/scatter-NAME.csv (one row per run).
"""
import argparse
import concurrent.futures
import csv
import importlib.util
import math
import shutil
import statistics
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
spec = importlib.util.spec_from_file_location("decks", ROOT / "validation/liggghts-decks.py")
decks = importlib.util.module_from_spec(spec)
spec.loader.exec_module(decks)


def one(engine, folder, deck, work, k):
    seconds, log = decks.run(engine, folder, deck, work, twin=k)
    result = decks.outcome(work, deck, log)
    result["seconds"] = seconds
    return result


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--deck", required=True, help="a deck name of liggghts-decks.py (e.g. newModels)")
    ap.add_argument("--runs", type=int, default=8)
    ap.add_argument("--work", default="/tmp/eepa-liggghts-scatter")
    ap.add_argument("--eepa-dem", default=str(ROOT / "target/release/eepa-dem"))
    args = ap.parse_args()
    found = [(f, d) for f, d, _ in decks.DECKS if d.removeprefix("in.") == args.deck]
    if not found:
        sys.exit(f"--deck {args.deck}: not one of {', '.join(d.removeprefix('in.') for _, d, _ in decks.DECKS)}")
    if shutil.which("liggghts") is None:
        sys.exit(f"liggghts is not on PATH; install it with {decks.INSTALL}")
    folder, deck = found[0]
    work = Path(args.work) / args.deck
    dem = [args.eepa_dem, "-threads", "1"]
    rows = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        for k in range(args.runs):
            lig = pool.submit(one, ["liggghts"], folder, deck, work / f"liggghts{k}", k)
            ours = pool.submit(one, dem, folder, deck, work / f"dem{k}", k)
            L, D = lig.result(), ours.result()
            rows.append({"k": k, "height_liggghts": L["height"], "height_dem": D["height"], "ke_liggghts": L["ke"], "ke_dem": D["ke"],
                         "seconds_liggghts": L["seconds"], "seconds_dem": D["seconds"]})
            print(f"{args.deck} run {k}: height {1e3 * L['height']:.4f} / {1e3 * D['height']:.4f} mm, "
                  f"KE {L['ke']:.4g} / {D['ke']:.4g} J ({L['seconds']:.0f} s / {D['seconds']:.0f} s)", file=sys.stderr, flush=True)
    out = ROOT / f"validation/results/liggghts-decks/scatter-{args.deck}.csv"
    out.parent.mkdir(parents=True, exist_ok=True)
    with open(out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    n = len(rows)
    for q, unit, scale in (("height", "mm", 1e3), ("ke", "J", 1.0)):
        a, b = [r[f"{q}_liggghts"] for r in rows], [r[f"{q}_dem"] for r in rows]
        ma, mb, sa, sb = statistics.mean(a), statistics.mean(b), statistics.stdev(a), statistics.stdev(b)
        t = (mb - ma) / math.sqrt(sa * sa / n + sb * sb / n)
        inside = sum(min(a) <= x <= max(a) for x in b)
        print(f"{q}: LIGGGHTS {scale * ma:.5g} ± {scale * sa:.2g} {unit}, eepa-dem {scale * mb:.5g} ± {scale * sb:.2g} {unit} "
              f"({n} runs each); t = {t:+.2f}; {inside} of {n} eepa-dem runs inside LIGGGHTS' range")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
