#!/usr/bin/env python3
"""Seed sets of 1-3 pairs (`--pairs`) drawn systematically from examples/*.pairs, run through
`metamorph match`, and judged: accepted or refused, and where the dense map sends every landmark
of the example file (/work/shared/tools/correspondence_error.py: median / max of the target
diagonal). Kinds of sets:
  right       the example's own pairs (singles, all pairs and some triples of its first 5)
  mirrored    the same sets with every left/right landmark's target swapped for its partner's
              (found by the names: "left" <-> "right"); sets with no lateral landmark are
              skipped, singles only with kind mirrored-single (one point cannot ask for a
              reflection: pulled in and flagged unsure by design)
  contradict  two seeds whose targets are exchanged between a landmark on the mirror plane and
              a foot/ear (no map keeps both)
Usage: seed_sets.py METAMORPH [--pairs cow-horse,...] [--out TABLE.md] [--kinds right,mirrored]
"""
import argparse
import itertools
import os
import re
import resource
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MODELS = "/work/shared/models"
TOOLS = "/work/shared/tools"
PAIRS = {
    "cow-horse": ("cow.off", "horse.off"),
    "pig-triceratops": ("pig.off", "triceratops.off"),
    "max-planck-venus": ("max-planck.obj", "venus.off"),
    "bunny-horse": ("bunny.off", "horse.off"),
}


def read_pairs(path):
    out = []
    for line in open(path):
        body, _, comment = line.partition("#")
        fields = body.split()
        if len(fields) == 2:
            out.append((int(fields[0]), int(fields[1]), comment.strip().split("|")[0].strip()))
    return out


def mirror_name(name):
    swapped = re.sub(r"left|right", lambda m: "right" if m.group(0) == "left" else "left", name)
    return swapped if swapped != name else None


def run(metamorph, src, tgt, seeds, all_pairs, workdir):
    pairs_file = os.path.join(workdir, "seeds.pairs")
    with open(pairs_file, "w") as f:
        for s, t in seeds:
            f.write(f"{s} {t}\n")
    out = os.path.join(workdir, "match")
    args = [metamorph, "match", src, tgt, "-o", out, "--force"]
    if seeds:
        args += ["--pairs", pairs_file]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    p = subprocess.run(args, capture_output=True, text=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime
    if p.returncode != 0:
        return {"accepted": False, "cpu": cpu,
                "message": (p.stderr.strip().splitlines() or ["?"])[-1]}
    lm = os.path.join(workdir, "landmarks.pairs")
    with open(lm, "w") as f:
        for s, t, _ in all_pairs:
            f.write(f"{s} {t}\n")
    e = subprocess.run(["/usr/bin/python3", os.path.join(TOOLS, "correspondence_error.py"),
                        os.path.join(out, "source_to_target.txt"), tgt, lm],
                       capture_output=True, text=True)
    last = e.stdout.strip().splitlines()[-1]
    m = re.search(r"median ([0-9.]+) max ([0-9.]+)", last)
    unsure = "(unsure" in open(os.path.join(out, "pairs.txt")).read()
    return {"accepted": True, "cpu": cpu, "median": float(m.group(1)), "max": float(m.group(2)),
            "unsure": unsure, "message": (p.stdout + p.stderr).strip().splitlines()[-1]}


def seed_sets(pairs, kinds, landmarks, triples):
    base = pairs[:landmarks]
    names = {name: (s, t) for s, t, name in pairs}
    sets = []
    for r in (1, 2, 3):
        combos = list(itertools.combinations(base, r))
        if r == 3 and len(combos) > triples:  # evenly drawn
            combos = [combos[i * len(combos) // triples] for i in range(triples)]
        for combo in combos:
            label = " + ".join(name for _, _, name in combo)
            if "right" in kinds:
                sets.append(("right", label, [(s, t) for s, t, _ in combo]))
            lateral = [name for _, _, name in combo if mirror_name(name) in names]
            if "mirrored" in kinds and lateral:
                seeds = [(s, names[mirror_name(n)][1] if mirror_name(n) in names else t)
                         for s, t, n in combo]
                if r > 1 or "mirrored-single" in kinds:
                    kind = "mirrored-single" if r == 1 else "mirrored"
                    sets.append((kind, label + " (left/right swapped)", seeds))
    if "contradict" in kinds:
        central = [p for p in base if mirror_name(p[2]) is None][:2]
        lateral = [p for p in base if mirror_name(p[2]) is not None][:2]
        for (cs, ct, cn), (ls, lt, ln) in list(itertools.product(central, lateral))[:2]:
            sets.append(("contradict", f"{cn} -> {ln}'s target + {ln} -> {cn}'s target",
                         [(cs, lt), (ls, ct)]))
    return sets


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("metamorph")
    ap.add_argument("--pairs", default=",".join(PAIRS))
    ap.add_argument("--kinds", default="right,mirrored,contradict")
    ap.add_argument("--out", default="")
    ap.add_argument("--landmarks", type=int, default=5, help="the first N pairs of each file")
    ap.add_argument("--triples", type=int, default=6, help="at most N triples, evenly drawn")
    a = ap.parse_args()
    if not os.path.isdir(MODELS):
        sys.exit("no /work/shared/models")
    kinds = a.kinds.split(",")
    rows, summary = [], []
    with tempfile.TemporaryDirectory() as work:
        for name in a.pairs.split(","):
            src, tgt = (os.path.join(MODELS, m) for m in PAIRS[name])
            pairs = read_pairs(os.path.join(ROOT, "examples", name + ".pairs"))
            none = run(a.metamorph, src, tgt, [], pairs, work)
            rows.append((name, "unseeded", "-", none))
            counts = {}
            for kind, label, seeds in seed_sets(pairs, kinds, a.landmarks, a.triples):
                r = run(a.metamorph, src, tgt, seeds, pairs, work)
                rows.append((name, kind, label, r))
                c = counts.setdefault(kind, [0, 0, 0])
                c[0] += 1
                c[1] += r["accepted"]
                if r["accepted"] and r["median"] <= none["median"] + 0.005:
                    c[2] += 1
                print(name, kind, label, r, flush=True)
            summary.append((name, none, counts))
    lines = ["| pair | kind | seeds | verdict | median | max |", "|---|---|---|---|---|---|"]
    for name, kind, label, r in rows:
        if r["accepted"]:
            verdict = "accepted" + (" (unsure)" if r.get("unsure") else "")
            lines.append(f"| {name} | {kind} | {label} | {verdict} | {r['median']:.3f} | "
                         f"{r['max']:.3f} |")
        else:
            lines.append(f"| {name} | {kind} | {label} | refused | | |")
    lines += ["", "| pair | unseeded median / max | kind: accepted of sets (median no worse "
              "than unseeded + 0.005) |", "|---|---|---|"]
    for name, none, counts in summary:
        text = "; ".join(f"{k}: {c[1]} of {c[0]} ({c[2]})" for k, c in counts.items())
        lines.append(f"| {name} | {none['median']:.3f} / {none['max']:.3f} | {text} |")
    table = "\n".join(lines)
    print(table)
    if a.out:
        open(a.out, "w").write(table + "\n")


if __name__ == "__main__":
    main()
