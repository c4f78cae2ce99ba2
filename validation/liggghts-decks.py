#!/usr/bin/env python3
"""LIGGGHTS' own tutorial decks (Debian's liggghts-doc) in LIGGGHTS 3.8 and in eepa-dem, side by side.

    validation/liggghts-decks.py [--rounds N] [--twins K] [--work DIR] [--eepa-dem PATH] [--only NAME,...]

For each deck eepa-dem runs (DECKS below) it runs, N interleaved rounds of: LIGGGHTS, eepa-dem
(-threads 1, as LIGGGHTS runs serially), and LIGGGHTS on the deck's twin, whose insertion
velocity differs by 1e-12 relative, in its last 12 of 53 bits (the scatter a deck's outcome has
from the last bits of its insertion alone; a change of one bit is absorbed by the first
additions of the integrator); packing inserts at rest, so its twin moves the insertion
region's lower x bound by 1e-12 relative instead. From the first round it reads:
  - how long every sphere (by id) is at the same place in both runs, to the 6 significant
    digits of LIGGGHTS' VTK output, dump by dump;
  - how long the thermo output agrees: the last thermo step up to which every thermo row is the same
    text in both logs (insertion follows LIGGGHTS' random stream in both; contact-rich granular
    flow then amplifies round-off, the sum order of forces differing);
  - the physical outcome at the end: the bed's mean height (mean z of the spheres, from the
    last VTK dump) and the kinetic energy averaged over the last ten thermo rows; for a deck
    with a `dump mesh/gran/VTK ... wear`, also the wear summed over the triangles of its last
    mesh dump.
--only runs the named decks (e.g. `--only chute_wear`) and keeps the other rows of the last
summary.csv.
In the first round more twins run (velocity times 1 − k·1e-12 up to k = K, `--twins`, default 3);
the verdict is 'agree' when eepa-dem's outcome lies within 3 σ of the mean of the K + 1 LIGGGHTS
runs, for every quantity (z = (eepa-dem − mean) / σ is reported, with the number of runs). A
deck whose outcome scatters widely needs more runs for σ: `--only newModels --twins 15`. Speed: the median of the
rounds' wall-clock ratio LIGGGHTS / eepa-dem. Writes validation/liggghts-decks.md's table
(between its TABLE markers) and validation/results/liggghts-decks/summary.csv.
"""
import argparse
import csv
import math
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
    ("insert_stream", "in.insert_stream", "hertz, insert/stream through a 258-triangle face, free fall"),
    ("meshGran", "in.meshGran", "hooke, rotated STL chute, insert/stream, check/timestep/gran"),
    ("conveyor", "in.conveyor", "hertz, surface_vel belt in an STL box, insert/stream by mass"),
    ("chute_wear", "in.chute_wear", "hertz, STL chute with wear finnie, insert/stream by mass rate, boundary f"),
    ("movingMeshGran", "in.movingMeshGran", "hooke, STL bucket: scale, two rotations, move/mesh linear then rotate"),
    ("packing", "in.packing", "hertz, insert/pack at rest, fix adapt grows every sphere by an atom-style variable"),
]
ROOT = Path(__file__).resolve().parent.parent
# LIGGGHTS twins of each deck by default (insertion velocity times 1 − k·1e-12, k = 1 … TWINS:
# slower, so that insert/stream's interval, int(L / (dt |v_n|)), keeps its value).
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
    return dump_files(work, deck, r"custom/vtk\s+\d+\s+post/(\S+)_\*\.vtk")


def dump_files(work, deck, line_pattern):
    """The files in `work/post` of the deck's dump whose line matches `line_pattern` (group 1:
    the file stem before `_*.vtk`), as (step, path), by step."""
    stem = None
    for line in (work / deck).read_text().splitlines():
        m = re.search(line_pattern, line)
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
        new = perturbed(text, twin)
        assert new != text, f"{deck}: no 'vel constant' to perturb"
        (work / deck).write_text(new)
    start = time.monotonic()
    out = subprocess.run(engine_cmd + ["-in", deck, "-log", "log.txt", "-screen", "/dev/null"], cwd=work, capture_output=True, text=True)
    seconds = time.monotonic() - start
    log = (work / "log.txt").read_bytes().decode("utf-8", "replace") if (work / "log.txt").exists() else ""
    if out.returncode != 0:
        sys.exit(f"{' '.join(engine_cmd)} -in {deck} failed in {work}:\n{out.stderr[-2000:]}\n{log[-2000:]}")
    return seconds, log


def perturbed(text, twin):
    """The deck with its insertion velocity's z times 1 − twin·1e-12; for spheres inserted at
    rest (packing), the insertion region's lower x bound instead, which moves every drawn
    position in its last bits."""
    def bump(m):
        z = float(m.group(3))
        return f"vel constant {m.group(1)} {m.group(2)} {repr(z * (1.0 - twin * 1e-12))}"
    new = re.sub(r"vel constant (\S+) (\S+) ([-+0-9.eE]+)", bump, text)
    if re.search(r"vel constant 0\.? 0\.? 0\.?\s", text):
        def shift(m):
            return f"{m.group(1)}{repr(float(m.group(2)) * (1.0 - twin * 1e-12))}"
        new = re.sub(r"(region\s+reg\s+block\s+)(\S+)", shift, text, count=1)
    return new


def outcome(work, deck, log):
    rows = thermo_rows(log)
    kes = [float(r[1].split()[2]) for r in rows[-10:]]
    dumps = vtk_dumps(work, deck)
    atoms = vtk_atoms(dumps[-1][1]) if dumps else {}
    height = sum(p[2] for p in atoms.values()) / len(atoms) if atoms else float("nan")
    result = {"height": height, "ke": sum(kes) / len(kes), "rows": rows}
    meshes = mesh_dumps(work, deck)
    if meshes:
        result["wear"] = sum(mesh_arrays(meshes[-1][1])["wear"])
    return result


def mesh_dumps(work, deck):
    """The deck's `dump mesh/gran/VTK ... wear` files in `work/post`, as (step, path), by step."""
    return dump_files(work, deck, r"mesh/gran/VTK\s+\d+\s+post/(\S+)_\*\.vtk.*\bwear\b")


def mesh_arrays(path):
    """The cell arrays of a mesh VTK file: LIGGGHTS' (FIELD FieldData) or eepa-dem's (SCALARS)."""
    w = path.read_text().split()
    out = {}
    if "FIELD" in w:
        i = w.index("FIELD")
        k = i + 3
        for _ in range(int(w[i + 2])):
            nc, nt = int(w[k + 1]), int(w[k + 2])
            out[w[k]] = [float(x) for x in w[k + 4:k + 4 + nc * nt]]
            k += 4 + nc * nt
    else:
        ncell = int(w[w.index("CELL_DATA") + 1])
        for i, x in enumerate(w):
            if x == "SCALARS":
                out[w[i + 1]] = [float(v) for v in w[i + 6:i + 6 + ncell]]
    return out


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
        # LIGGGHTS writes floats with 6 significant digits: a coordinate agrees within half a
        # unit of its 6th digit plus a float's rounding.
        if a.keys() != b.keys() or any(abs(a[i][d] - b[i][d]) > printed(b[i][d]) for i in a for d in range(3)):
            return last, step
        last = step
    return last, None


def printed(x):
    """Half a unit of the 6th significant digit of x, plus float32 rounding (LIGGGHTS' VTK)."""
    if x == 0.0:
        return 1e-300
    e = math.floor(math.log10(abs(x)))
    return 0.5 * 10.0 ** (e - 5) + abs(x) * 2.0 ** -24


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
    ap.add_argument("--twins", type=int, default=TWINS, help="LIGGGHTS twins in the first round (the scatter of its outcome)")
    ap.add_argument("--work", default="/tmp/eepa-liggghts-decks")
    ap.add_argument("--eepa-dem", default=str(ROOT / "target/release/eepa-dem"))
    ap.add_argument("--only", default="", help="comma-separated deck names (e.g. chute_wear); the other rows come from the last summary.csv")
    args = ap.parse_args()
    only = [n for n in args.only.split(",") if n]
    if not TUTORIALS.is_dir():
        sys.exit(f"LIGGGHTS' tutorials are not at {TUTORIALS}; install them with {INSTALL}")
    if shutil.which("liggghts") is None:
        sys.exit(f"liggghts is not on PATH; install it with {INSTALL}")
    dem = [args.eepa_dem, "-threads", "1"]
    work = Path(args.work)
    results = []
    out_dir = ROOT / "validation/results/liggghts-decks"
    previous = {}
    if only and (out_dir / "summary.csv").exists():
        with open(out_dir / "summary.csv") as f:
            for row in csv.DictReader(f):
                previous[row["deck"]] = {k: number_or_text(v) for k, v in row.items()}
    for folder, deck, what in DECKS:
        name = deck.removeprefix("in.")
        if only and name not in only:
            if f"{folder}/{deck}" not in previous:
                sys.exit(f"--only: no earlier row for {folder}/{deck} in {out_dir / 'summary.csv'}; run without --only first")
            results.append(previous[f"{folder}/{deck}"])
            continue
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
                for k in range(2, args.twins + 1):
                    _, log_k = run(["liggghts"], folder, deck, work / name / f"twin{k}", twin=k)
                    twins.append(outcome(work / name / f"twin{k}", deck, log_k))
            print(f"{name} round {r + 1}: LIGGGHTS {t_l:.2f} s, eepa-dem {t_d:.2f} s, twin {t_t:.2f} s", file=sys.stderr)
        L, D, T = first["liggghts"], first["dem"], first["twin"]
        same_until, first_differ = positions_agree_until(work / name / "liggghts", work / name / "dem", deck)
        row = {"deck": f"{folder}/{deck}", "what": what, "positions_agree_to": same_until, "positions_first_differ": first_differ,
               "thermo_identical_to": identical_until(L["rows"], D["rows"]),
               "twin_identical_to": identical_until(L["rows"], T["rows"]), "speed_ratio": statistics.median(ratios),
               "liggghts_runs": 1 + len(twins)}
        for q in ("height", "ke", "wear"):
            if q not in L:
                row[f"{q}_liggghts"] = row[f"{q}_dem"] = row[f"{q}_twin"] = row[f"{q}_liggghts_mean"] = row[f"{q}_liggghts_sigma"] = row[f"{q}_z"] = None
                continue
            runs = [L[q]] + [t[q] for t in twins]
            mean = statistics.mean(runs)
            sigma = statistics.stdev(runs)
            row[f"{q}_liggghts"], row[f"{q}_dem"], row[f"{q}_twin"] = L[q], D[q], T[q]
            row[f"{q}_liggghts_mean"], row[f"{q}_liggghts_sigma"] = mean, sigma
        results.append(row)
    for r in results:
        judge(r)
    out_dir.mkdir(parents=True, exist_ok=True)
    with open(out_dir / "summary.csv", "w", newline="") as f:
        fields = list(dict.fromkeys(k for r in results for k in r))
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        w.writerows(results)
    lines = [f"| deck | models | every sphere in place to step | thermo identical to step (twin) | bed mean height, mm: LIGGGHTS mean ± σ (runs) / eepa-dem (z) | kinetic energy (last 10 rows), J: LIGGGHTS mean ± σ / eepa-dem (z) | wear, Σ over the mesh: LIGGGHTS mean ± σ / eepa-dem (z) | verdict | speed LIGGGHTS / eepa-dem |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in results:
        lines.append(
            f"| `{r['deck']}` | {r['what']} | {r['positions_agree_to']} | {r['thermo_identical_to']} ({r['twin_identical_to']}) | "
            f"{1e3 * r['height_liggghts_mean']:.3f} ± {1e3 * r['height_liggghts_sigma']:.3f} ({r.get('liggghts_runs') or TWINS + 1}) / {1e3 * r['height_dem']:.3f} ({z_text(r['height_z'])}) | "
            f"{r['ke_liggghts_mean']:.4g} ± {r['ke_liggghts_sigma']:.2g} / {r['ke_dem']:.4g} ({z_text(r['ke_z'])}) | {wear_cell(r)} | {r['verdict']} | {r['speed_ratio']:.2f}× |"
        )
    doc = ROOT / "validation/liggghts-decks.md"
    text = doc.read_text()
    start, end = text.index("<!-- TABLE -->"), text.index("<!-- /TABLE -->")
    doc.write_text(text[: start + len("<!-- TABLE -->")] + "\n" + "\n".join(lines) + "\n" + text[end:])
    print("\n".join(lines))


def judge(r):
    """z = (eepa-dem − mean) / σ per outcome, and the verdict: 'agree' when every outcome is
    within 3 σ of LIGGGHTS' mean, or within the outcomes' own rounding (1e-5 relative: they come
    from 6-digit output) where LIGGGHTS' runs do not scatter at all."""
    ok = []
    for q in ("height", "ke", "wear"):
        if r.get(f"{q}_dem") is None:
            continue
        mean, sigma, d = r[f"{q}_liggghts_mean"], r[f"{q}_liggghts_sigma"], r[f"{q}_dem"]
        r[f"{q}_z"] = (d - mean) / sigma if sigma > 0 else (0.0 if d == mean else math.copysign(math.inf, d - mean))
        ok.append(abs(d - mean) <= 3.0 * sigma + 1e-5 * abs(mean))
    r["verdict"] = "agree" if all(ok) else "differ"


def z_text(z):
    return "σ = 0" if math.isinf(z) else f"{z:+.1f}"


def wear_cell(r):
    if r.get("wear_dem") is None:
        return "—"
    return f"{r['wear_liggghts_mean']:.4g} ± {r['wear_liggghts_sigma']:.2g} / {r['wear_dem']:.4g} ({z_text(r['wear_z'])})"


def number_or_text(v):
    """A summary.csv cell as it was written: a number, None (empty) or text."""
    if v == "":
        return None
    try:
        return int(v)
    except ValueError:
        pass
    try:
        return float(v)
    except ValueError:
        return v


if __name__ == "__main__":
    main()
