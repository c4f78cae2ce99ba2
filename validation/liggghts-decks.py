#!/usr/bin/env python3
"""LIGGGHTS' own tutorial decks (Debian's liggghts-doc) in LIGGGHTS 3.8 and in eepa-dem, side by side.

    validation/liggghts-decks.py [--rounds N] [--work DIR] [--eepa-dem PATH]

For each deck eepa-dem runs (DECKS below) it runs, N interleaved rounds of: LIGGGHTS, eepa-dem
(-threads 1, as LIGGGHTS runs serially), and LIGGGHTS on the deck's twin, whose insertion
velocity differs by 1e-12 relative, in its last 12 of 53 bits (the scatter a deck's outcome has
from the last bits of its insertion alone; a change of one bit is absorbed by the first
additions of the integrator). From the first round it reads:
  - how long every sphere (by id) is at the same place in both runs, to the 6 significant
    digits of LIGGGHTS' VTK output, dump by dump;
  - how long the thermo output agrees: the last thermo step up to which every thermo row is the same
    text in both logs (insertion follows LIGGGHTS' random stream in both; contact-rich granular
    flow then amplifies round-off, the sum order of forces differing);
  - the physical outcome at the end: the bed's mean height (mean z of the spheres, from the
    last VTK dump) and the kinetic energy averaged over the last ten thermo rows.
In the first round two more twins run (velocity times 1 + 2e-12 and 1 + 3e-12); the verdict is
'agree' when eepa-dem's outcome lies within 3 σ of the mean of the four LIGGGHTS runs, for both
quantities (z = (eepa-dem − mean) / σ is reported). Speed: the median of the
rounds' wall-clock ratio LIGGGHTS / eepa-dem. Writes validation/liggghts-decks.md's table
(between its TABLE markers) and validation/results/liggghts-decks/summary.csv.
"""
import argparse
import csv
import os
import re
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

TUTORIALS = Path("/usr/share/doc/liggghts/examples/LIGGGHTS/Tutorials_public")
INSTALL = "scripts/install-deps (it installs liggghts-doc, which holds the tutorials)"
# (folder, deck, what it shows)
DECKS = [
    ("cohesion", "in.cohesion", "hertz + cohesion sjkr, insert/pack into a cylinder"),
    ("cohesion", "in.noCohesion", "hertz, insert/pack into a cylinder"),
    ("hysteresis", "in.hysteresis", "hooke/hysteresis pairs, hooke walls"),
    ("hysteresis", "in.noHysteresis", "hooke"),
    ("contactModels", "in.newModels", "hertz, 1800 spheres inserted at once"),
]
ROOT = Path(__file__).resolve().parent.parent
# LIGGGHTS twins of each deck (insertion velocity times 1 + k·1e-12, k = 1 … TWINS).
TWINS = 3


def thermo_rows(log):
    rows = []
    for line in log.splitlines():
        words = line.split()
        if len(words) >= 3 and all(re.fullmatch(r"[-+0-9.eE]+", w) for w in words) and words[0].isdigit():
            rows.append((int(words[0]), line.strip()))
    return rows


def vtk_dumps(work, deck):
    """The deck's `dump custom/vtk` files in `work/post`, as (step, path), by step."""
    stem = None
    for line in (work / deck).read_text().splitlines():
        m = re.search(r"custom/vtk\s+\d+\s+post/(\S+)_\*\.vtk", line)
        if m:
            stem = m.group(1)
    if stem is None:
        return []
    found = ((re.fullmatch(rf"{re.escape(stem)}_(\d+)\.vtk", f.name), f) for f in (work / "post").glob(f"{stem}_*.vtk"))
    return sorted((int(m.group(1)), f) for m, f in found if m)


def run(engine_cmd, folder, deck, work, twin=0):
    if work.exists():
        shutil.rmtree(work)
    shutil.copytree(TUTORIALS / folder, work)
    (work / "post").mkdir(exist_ok=True)
    text = (work / deck).read_text()
    if twin:
        def bump(m):
            z = float(m.group(3))
            return f"vel constant {m.group(1)} {m.group(2)} {repr(z * (1.0 + twin * 1e-12))}"
        new = re.sub(r"vel constant (\S+) (\S+) (\S+)", bump, text)
        assert new != text, f"{deck}: no 'vel constant' to perturb"
        (work / deck).write_text(new)
    start = time.monotonic()
    out = subprocess.run(engine_cmd + ["-in", deck, "-log", "log.txt", "-screen", "/dev/null"], cwd=work, capture_output=True, text=True)
    seconds = time.monotonic() - start
    log = (work / "log.txt").read_bytes().decode("utf-8", "replace") if (work / "log.txt").exists() else ""
    if out.returncode != 0:
        sys.exit(f"{' '.join(engine_cmd)} -in {deck} failed in {work}:\n{out.stderr[-2000:]}\n{log[-2000:]}")
    return seconds, log


def outcome(work, deck, log):
    rows = thermo_rows(log)
    kes = [float(r[1].split()[2]) for r in rows[-10:]]
    dumps = vtk_dumps(work, deck)
    atoms = vtk_atoms(dumps[-1][1]) if dumps else {}
    height = sum(p[2] for p in atoms.values()) / len(atoms) if atoms else float("nan")
    return {"height": height, "ke": sum(kes) / len(kes), "rows": rows}


def vtk_atoms(path):
    """{id: (x, y, z)} of a legacy ASCII VTK dump (LIGGGHTS' FIELD or eepa-dem's SCALARS layout)."""
    w = path.read_text().split()
    k = w.index("POINTS")
    n = int(w[k + 1])
    if n == 0:
        return {}
    points = [tuple(map(float, w[k + 3 + 3 * i:k + 6 + 3 * i])) for i in range(n)]
    j = w.index("POINT_DATA")
    start = w.index("default", j) + 1 if w[j + 2] == "SCALARS" else w.index("id", j) + 4
    return dict(zip((int(float(x)) for x in w[start:start + n]), points))


def positions_agree_until(work_a, work_b, deck):
    """The last VTK dump step up to which every sphere (by id) is at the same place in both runs,
    to the 6 significant digits of LIGGGHTS' VTK output, and the first step where one is not."""
    last = None
    for step, path in vtk_dumps(work_a, deck):
        a, b = vtk_atoms(path), vtk_atoms(work_b / "post" / path.name)
        # LIGGGHTS writes 6 significant digits: a coordinate agrees within half a unit of its last.
        if a.keys() != b.keys() or any(abs(a[i][d] - b[i][d]) > 5e-6 * abs(b[i][d]) + 1e-15 for i in a for d in range(3)):
            return last, step
        last = step
    return last, None


def identical_until(a, b):
    last = None
    for (sa, la), (sb, lb) in zip(a, b):
        if sa != sb or la != lb:
            break
        last = sa
    return last


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--work", default="/tmp/eepa-liggghts-decks")
    ap.add_argument("--eepa-dem", default=str(ROOT / "target/release/eepa-dem"))
    args = ap.parse_args()
    if not TUTORIALS.is_dir():
        sys.exit(f"LIGGGHTS' tutorials are not at {TUTORIALS}; install them with {INSTALL}")
    if shutil.which("liggghts") is None:
        sys.exit(f"liggghts is not on PATH; install it with {INSTALL}")
    dem = [args.eepa_dem, "-threads", "1"]
    work = Path(args.work)
    results = []
    for folder, deck, what in DECKS:
        name = deck.removeprefix("in.")
        ratios, first = [], {}
        for r in range(args.rounds):
            t_l, log_l = run(["liggghts"], folder, deck, work / name / "liggghts")
            t_d, log_d = run(dem, folder, deck, work / name / "dem")
            t_t, log_t = run(["liggghts"], folder, deck, work / name / "twin", twin=1)
            ratios.append(t_l / t_d)
            if r == 0:
                first = {
                    "liggghts": outcome(work / name / "liggghts", deck, log_l),
                    "dem": outcome(work / name / "dem", deck, log_d),
                    "twin": outcome(work / name / "twin", deck, log_t),
                }
                # More twins, for the scatter of LIGGGHTS' own outcome.
                twins = [first["twin"]]
                for k in range(2, TWINS + 1):
                    _, log_k = run(["liggghts"], folder, deck, work / name / f"twin{k}", twin=k)
                    twins.append(outcome(work / name / f"twin{k}", deck, log_k))
            print(f"{name} round {r + 1}: LIGGGHTS {t_l:.2f} s, eepa-dem {t_d:.2f} s, twin {t_t:.2f} s", file=sys.stderr)
        L, D, T = first["liggghts"], first["dem"], first["twin"]
        same_until, first_differ = positions_agree_until(work / name / "liggghts", work / name / "dem", deck)
        row = {"deck": f"{folder}/{deck}", "what": what, "positions_agree_to": same_until, "positions_first_differ": first_differ,
               "thermo_identical_to": identical_until(L["rows"], D["rows"]),
               "twin_identical_to": identical_until(L["rows"], T["rows"]), "speed_ratio": statistics.median(ratios)}
        verdicts = []
        for q in ("height", "ke"):
            runs = [L[q]] + [t[q] for t in twins]
            mean = statistics.mean(runs)
            sigma = statistics.stdev(runs)
            row[f"{q}_liggghts"], row[f"{q}_dem"], row[f"{q}_twin"] = L[q], D[q], T[q]
            row[f"{q}_liggghts_mean"], row[f"{q}_liggghts_sigma"] = mean, sigma
            row[f"{q}_z"] = (D[q] - mean) / sigma if sigma > 0 else float("inf")
            verdicts.append(abs(D[q] - mean) <= 3.0 * sigma)
        row["verdict"] = "agree" if all(verdicts) else "differ"
        results.append(row)
    out_dir = ROOT / "validation/results/liggghts-decks"
    out_dir.mkdir(parents=True, exist_ok=True)
    with open(out_dir / "summary.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(results[0].keys()))
        w.writeheader()
        w.writerows(results)
    lines = [f"| deck | models | every sphere in place to step | thermo identical to step (twin) | bed mean height, mm: LIGGGHTS {TWINS + 1} runs mean ± σ / eepa-dem (z) | kinetic energy (last 10 rows), µJ: LIGGGHTS mean ± σ / eepa-dem (z) | verdict | speed LIGGGHTS / eepa-dem |",
             "|---|---|---|---|---|---|---|---|"]
    for r in results:
        lines.append(
            f"| `{r['deck']}` | {r['what']} | {r['positions_agree_to']} | {r['thermo_identical_to']} ({r['twin_identical_to']}) | "
            f"{1e3 * r['height_liggghts_mean']:.3f} ± {1e3 * r['height_liggghts_sigma']:.3f} / {1e3 * r['height_dem']:.3f} ({r['height_z']:+.1f}) | "
            f"{1e6 * r['ke_liggghts_mean']:.3g} ± {1e6 * r['ke_liggghts_sigma']:.2g} / {1e6 * r['ke_dem']:.3g} ({r['ke_z']:+.1f}) | {r['verdict']} | {r['speed_ratio']:.2f}× |"
        )
    doc = ROOT / "validation/liggghts-decks.md"
    text = doc.read_text()
    start, end = text.index("<!-- TABLE -->"), text.index("<!-- /TABLE -->")
    doc.write_text(text[: start + len("<!-- TABLE -->")] + "\n" + "\n".join(lines) + "\n" + text[end:])
    print("\n".join(lines))


if __name__ == "__main__":
    main()
