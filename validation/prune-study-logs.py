#!/usr/bin/env python3
"""Shrinks the run folders of an `eepa-validate study` for committing, keeping everything
`eepa-validate study --analyse-only` reads:

- every curve (consolidation.txt, unconfined_L.txt), stages.csv, skipped.txt, *.platen;
- of each log.*: the first line (the engine's banner), the lines the decks print (`fill: `,
  `consolidation: `, `unconfined `), ERROR lines, the first WARNING about the time step, and of
  the thermo output only the rows where the sphere count changes and the last row, each under
  its header (so the study's loss check finds the same first row below any threshold);
- screen.txt (a copy of the log) is deleted, stderr.txt only kept when it is not empty.

usage: validation/prune-study-logs.py OUT/runs
"""
import os
import sys


def prune_log(text):
    lines = text.splitlines()
    out = lines[:1]
    header = None
    first_atoms = None
    last = None
    warned = False
    for line in lines[1:]:
        words = line.split()
        if words and words[0] == "Step" and "Atoms" in words:
            header = (line, words.index("Atoms"), len(words))
            continue
        if header is not None:
            try:
                values = [float(w) for w in words]
            except ValueError:
                values = None
            if values is not None and len(values) == header[2]:
                atoms = values[header[1]]
                if first_atoms is None or atoms != first_atoms:
                    first_atoms = atoms
                    out += [header[0], line]
                    last = None
                else:
                    last = (header[0], line)
                continue
            header = None
        stripped = line.strip()
        if stripped.startswith(("fill: ", "consolidation: ", "unconfined ")) or "ERROR" in stripped:
            out.append(line)
        elif stripped.startswith("WARNING") and "timestep" in stripped.lower() and not warned:
            out.append(line)
            warned = True
    if last is not None:
        out += list(last)
    return "\n".join(out) + "\n"


def main(root):
    for folder, _, files in os.walk(root):
        for name in files:
            path = os.path.join(folder, name)
            if name == "screen.txt" or name.endswith(".restart") or name == "packing.data" and folder != os.path.join(root, "fill"):
                os.remove(path)
            elif name == "stderr.txt" and os.path.getsize(path) == 0:
                os.remove(path)
            elif name.startswith("log."):
                with open(path, errors="replace") as f:
                    text = f.read()
                with open(path, "w") as f:
                    f.write(prune_log(text))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
