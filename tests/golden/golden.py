#!/usr/bin/env python3
"""Golden hashes: the CLI's frames, morph files, morph.glb and stats.json, byte for byte.

Runs `metamorph morph` on a few generated pairs (a disk pair, the overlay baseline, closed
genus-0 pairs (one with arap trajectories), a disk against a one-hole sphere, a pair with two boundary loops, a torus pair)
and, when ../shared/models exists, on shared pairs with their examples/ pairs and features; then
compares the SHA-256 of every output file, and of every top-level key of stats.json (timings
under "seconds" left out, file names reduced to their base name), with tests/golden/hashes.json.

A refactor must leave every hash unchanged. When a change is meant to change the output (a new
frame quality, a new trajectory), regenerate the file and commit it with that change:

    tests/golden/golden.py build/app/metamorph --update

Machine variants: a case may also pass with a known variant of some of its hashes, stored under
"variants" in hashes.json with the machine it was measured on. The cow -> horse --features case
differs on an AMD EPYC machine (2026-12-17) from every earlier machine: the layout, embedding and
correspondence keys are equal, the popping, frame, morph-file and map hashes are not, the same for
main's binary of the day before; not the thread count, not ASLR, not glibc's FMA dispatch
(GLIBC_TUNABLES=glibc.cpu.hwcaps=-FMA,-AVX2 changes eight cases). A variant is taken only as a
whole (every key it lists must match), so it cannot hide a change on either machine:

    tests/golden/golden.py build/app/metamorph --add-variant "what machine"

stores, for each failing case, the measured hashes that differ (regenerate them with --update
on either machine when outputs change on purpose; --update drops the variants of the cases it
rewrites, which are then stale).

Exit 0: all equal; 1: a difference (each one listed); 77: skipped (no such CLI).
"""
import argparse
import hashlib
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
HASHES = os.path.join(HERE, "hashes.json")
MODELS = os.path.join(ROOT, "..", "shared", "models")
EXAMPLES = os.path.join(ROOT, "examples")

# Generated meshes: name -> `metamorph generate` arguments.
MESHES = {
    "disk_a": ["--vertices", "300", "--seed", "1"],
    "disk_b": ["--vertices", "420", "--seed", "2"],
    "sphere": ["--shape", "sphere", "--vertices", "400", "--seed", "3"],
    "blobby": ["--shape", "blobby", "--vertices", "500", "--seed", "4"],
    "one_hole": ["--shape", "sphere", "--holes", "1", "--vertices", "380", "--seed", "5"],
    "holed_a": ["--shape", "sphere", "--holes", "2", "--vertices", "450", "--seed", "6"],
    "holed_b": ["--shape", "blobby", "--holes", "2", "--vertices", "520", "--seed", "7"],
    "torus_a": ["--shape", "torus", "--vertices", "400", "--seed", "8"],
    "torus_b": ["--shape", "torus", "--vertices", "520", "--seed", "9"],
}

FRAMES = ["--frames", "4", "--format", "ply,glb"]


def write_fan(path, n=16):
    """A disk whose interior edges all leave vertex 0: dividing edges, so the disk is refined
    (Steiner vertices; generated disks have none)."""
    import math
    vertices = [(math.cos(2 * math.pi * i / n), math.sin(2 * math.pi * i / n),
                 0.1 * math.cos(6 * math.pi * i / n)) for i in range(n)]
    with open(path, "w") as file:
        file.write("OFF\n%d %d 0\n" % (n, n - 2))
        for v in vertices:
            file.write("%.17g %.17g %.17g\n" % v)
        for i in range(1, n - 1):
            file.write("3 0 %d %d\n" % (i, i + 1))

# Cases: name -> (source, target, extra `morph` arguments). Sources and targets are generated
# mesh names or "models:FILE" (skipped without ../shared/models).
CASES = {
    "disk": ("disk_a", "disk_b", FRAMES),
    "disk_pcf_split_obj": ("disk_b", "disk_a", ["--frames", "3", "--format", "obj", "--pcf", "split",
                                                "--no-geomorph"]),
    "disk_overlay": ("disk_a", "disk_b", ["--frames", "2", "--method", "overlay"]),
    "closed": ("sphere", "blobby", FRAMES),
    "closed_linear_off": ("blobby", "sphere", ["--frames", "3", "--format", "off", "--pcf", "linear",
                                              "--no-second-pass"]),
    "disk_one_hole": ("disk_a", "one_hole", FRAMES),
    "disk_fan_source": ("fan", "disk_b", FRAMES),
    "disk_fan_target": ("disk_a", "fan", ["--frames", "3"]),
    "two_loops": ("holed_a", "holed_b", FRAMES),
    "torus": ("torus_a", "torus_b", FRAMES),
    "closed_arap": ("sphere", "blobby", ["--frames", "3", "--interpolation", "arap"]),
    "cow_horse_pairs": ("models:cow.off", "models:horse.off",
                        FRAMES + ["--pairs", "examples:cow-horse.pairs"]),
    "cow_horse_features": ("models:cow.off", "models:horse.off",
                           ["--frames", "2", "--features", "examples:cow-horse.features"]),
    "pig_triceratops_pairs": ("models:pig.off", "models:triceratops.off",
                              ["--frames", "2", "--pairs", "examples:pig-triceratops.pairs"]),
    "sphere_bunny_pairs": ("models:sphere.off", "models:bunny.off",
                           ["--frames", "2", "--pairs", "examples:sphere-bunny.pairs"]),
    "face_devil": ("models:face.obj", "models:mannequin-devil.off", ["--frames", "2"]),
    "torus_shared": ("models:torus.obj", "torus_b", ["--frames", "2"]),
}
# Frames the morph file must reproduce (`metamorph extract --at`), per case.
EXTRACT = {"closed": "0.37", "disk": "0.61", "closed_arap": "0.5"}


def sha(data):
    return hashlib.sha256(data).hexdigest()


def stats_hashes(path):
    """One hash per top-level key of stats.json, without timings and directories."""
    stats = json.load(open(path))
    stats.pop("seconds", None)
    for side in ("source", "target"):
        if isinstance(stats.get(side), dict) and "file" in stats[side]:
            stats[side]["file"] = os.path.basename(stats[side]["file"])
    return {"stats.json:" + key: sha(json.dumps(value, sort_keys=True).encode())
            for key, value in stats.items()}


def resolve(arg, work):
    if arg.startswith("models:"):
        return os.path.join(MODELS, arg[len("models:"):])
    if arg.startswith("examples:"):
        return os.path.join(EXAMPLES, arg[len("examples:"):])
    if arg in MESHES:
        return os.path.join(work, arg + ".ply")
    if arg == "fan":
        return os.path.join(work, "fan.off")
    return arg


def run(cmd):
    result = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    if result.returncode != 0:
        raise RuntimeError(" ".join(cmd) + ": exit " + str(result.returncode) + "\n" +
                           result.stderr.decode(errors="replace"))
    return result


def run_case(cli, name, work):
    source, target, extra = CASES[name]
    out = os.path.join(work, name)
    run([cli, "morph", resolve(source, work), resolve(target, work), "-o", out, "-q"] +
        [resolve(a, work) for a in extra])
    hashes = {}
    for file in sorted(os.listdir(out)):
        path = os.path.join(out, file)
        if file == "stats.json":
            hashes.update(stats_hashes(path))
        else:
            hashes[file] = sha(open(path, "rb").read())
    if name in EXTRACT:
        frame = os.path.join(work, name + "-extract.ply")
        run([cli, "extract", os.path.join(out, "morph.morph"), "--at", EXTRACT[name], "-o", frame])
        hashes["extract@" + EXTRACT[name]] = sha(open(frame, "rb").read())
    return hashes


def differing_keys(want, got):
    return [key for key in sorted(set(want) | set(got)) if want.get(key) != got.get(key)]


def matching_variant(golden, name, want, got):
    """The machine of the first stored variant that, taken whole, turns `want` into `got`."""
    for variant in golden.get("variants", {}).get(name, []):
        if not differing_keys(dict(want, **variant["hashes"]), got):
            return variant["machine"]
    return None


def write_hashes(golden):
    with open(HASHES, "w") as file:
        json.dump(golden, file, indent=1, sort_keys=True)
        file.write("\n")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("cli", help="the metamorph executable")
    parser.add_argument("--update", action="store_true", help="rewrite tests/golden/hashes.json")
    parser.add_argument("--case", action="append", help="run only this case (repeatable)")
    parser.add_argument("--add-variant", metavar="MACHINE",
                        help="store the failing cases' differing hashes as a variant for MACHINE")
    args = parser.parse_args()
    if not os.access(args.cli, os.X_OK):
        print("no CLI at " + args.cli)
        return 77
    have_models = os.path.isdir(MODELS)
    golden = json.load(open(HASHES)) if os.path.exists(HASHES) else {}
    names = args.case or list(CASES)
    measured, failures = {}, []
    with tempfile.TemporaryDirectory() as work:
        for mesh, gen in MESHES.items():
            run([args.cli, "generate", os.path.join(work, mesh + ".ply")] + gen)
        write_fan(os.path.join(work, "fan.off"))
        for name in names:
            uses_models = any(str(a).startswith("models:") for a in CASES[name][:2])
            if uses_models and not have_models:
                print("skip " + name + " (no ../shared/models)")
                continue
            measured[name] = run_case(args.cli, name, work)
            if args.update:
                continue
            want = golden.get(name)
            if want is None:
                failures.append(name + ": no golden hashes (run with --update)")
                continue
            differing = differing_keys(want, measured[name])
            variant = matching_variant(golden, name, want, measured[name])
            if differing and variant is None and args.add_variant:
                golden.setdefault("variants", {}).setdefault(name, []).append(
                    {"machine": args.add_variant,
                     "hashes": {key: measured[name].get(key) for key in differing}})
                variant = args.add_variant + " (added)"
            if differing and variant is None:
                failures += [name + ": " + key + " differs" +
                             (" (missing)" if key not in measured[name] else "") +
                             (" (new)" if key not in want else "") for key in differing]
            print(("ok   " if not differing else
                   "ok   (variant: " + variant + ") " if variant else "FAIL ") +
                  name + " (" + str(len(measured[name])) + " hashes)")
    if args.add_variant:
        write_hashes(golden)
        return 1 if failures else 0
    if args.update:
        golden.update(measured)
        for name in measured:
            golden.get("variants", {}).pop(name, None)
        write_hashes(golden)
        print("wrote " + HASHES + " (" + str(len(measured)) + " cases)")
        return 0
    for failure in failures:
        print(failure)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
