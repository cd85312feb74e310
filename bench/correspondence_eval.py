#!/usr/bin/python3
"""Correspondence benchmark of metamorph's automatic stage (issue 14, "How it is measured").

Runs the CLI on each case and prints one checked table row per case:
  dense-map median / max error (distance of each mapped source vertex to its true image,
  relative to the target's bounding-box diagonal), landmark median / max (mapped landmark to its
  partner vertex), the orientation-preserving fraction (patches of radius 0.04 of the diagonal
  whose least-squares tangent map has a positive determinant; and, as a diagnostic, the fraction
  of single triangles that keep their facing), and the time.

Cases:
  --case DIR      a folder written by bench/make_ground_truth (case.json, source.off, target.off,
                  true_map.txt, landmarks.pairs), or a folder of such folders
  --pair S T P    a real pair with hand-picked landmarks P (a --pairs file); no dense truth
  --shared DIR    the four shared pairs in DIR (cow->horse, pig->triceratops, bunny->horse,
                  max-planck->venus) against examples/*.pairs
  --suite DIR     generate cases (with --make-ground-truth BIN) from the shared meshes in DIR and
                  from Debian's libcgal-demo meshes, then evaluate them

The map comes from `metamorph match SOURCE TARGET -o OUT` (OUT/source_to_target.txt) when the
binary has that command (`metamorph match --help` exits 0), else from
`metamorph morph SOURCE TARGET -o OUT` (where OUT/morph.morph sends each source vertex: its end
position on the target). `--use-map NAME` reads NAME from each generated case folder instead of
running the CLI (true_map.txt must give 0 error; reflected_map.txt must fail the orientation).

Thresholds (issue 14), shown per row and enforced with --assert (exit 1 when any row fails):
  generated cases with a true map: dense median <= 0.03; every case: orientation >= 0.9;
  shared pairs: landmark median <= 0.03 and max <= 0.10 (bunny->horse: median <= 0.10).
Uses numpy and scipy only.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tarfile
import tempfile
import time

import numpy as np
from scipy.spatial import cKDTree

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from correspondence_io import (CaseError, morph_file_images, read_mesh, read_pairs,  # noqa: E402
                               read_points)

EXAMPLES = os.path.join(os.path.dirname(HERE), 'examples')
CGAL_DATA = '/usr/share/doc/libcgal-dev/data.tar.gz'

DENSE_MEDIAN = 0.03
ORIENTATION = 0.9
# A dense median above this is a wrong map, not an imprecise one: parts land a tenth of the
# diagonal from where they belong. Such a map must come with the "unsure" warning.
WRONG = 0.1
SHARED = [  # source, target, pairs file, landmark median, landmark max
    ('cow.off', 'horse.off', 'cow-horse.pairs', 0.03, 0.10),
    ('pig.off', 'triceratops.off', 'pig-triceratops.pairs', 0.03, 0.10),
    ('bunny.off', 'horse.off', 'bunny-horse.pairs', 0.10, None),
    ('max-planck.obj', 'venus.off', 'max-planck-venus.pairs', 0.03, 0.10),
]


# ---------------------------------------------------------------- running the CLI

def has_match(metamorph):
    """`metamorph match --help` exits 0 and is the help of a match command (a binary without one
    prints its top-level help, also with exit 0)."""
    try:
        r = subprocess.run([metamorph, 'match', '--help'], stdout=subprocess.PIPE,
                           stderr=subprocess.DEVNULL, text=True, timeout=60)
    except (OSError, subprocess.TimeoutExpired):
        return False
    return r.returncode == 0 and 'metamorph match' in r.stdout


def run_cli(metamorph, runner, source, target, ns, work):
    out = os.path.join(work, 'out')
    shutil.rmtree(out, ignore_errors=True)
    if runner == 'match':
        cmd = [metamorph, 'match', source, target, '-o', out]
    else:
        cmd = [metamorph, 'morph', source, target, '-o', out, '--frames', '1', '--quiet']
    t0 = time.monotonic()
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    seconds = time.monotonic() - t0
    if r.returncode != 0:
        last = (r.stderr.strip().splitlines() or ['exit %d' % r.returncode])[-1]
        raise CaseError('metamorph %s failed: %s' % (runner, last))
    if runner == 'match':
        images = read_points(os.path.join(out, 'source_to_target.txt'), ns)
    else:
        images = morph_file_images(os.path.join(out, 'morph.morph'), ns)
    unsure = 'unsure' in r.stdout + r.stderr  # the stage's one warning line
    return images, seconds, stage_seconds(os.path.join(out, 'stats.json')), unsure


def stage_seconds(stats):
    """`seconds.correspondence` of OUT/stats.json when the CLI writes it (issue 14), else None."""
    try:
        value = json.load(open(stats))['seconds']['correspondence']
        return float(value)
    except (OSError, ValueError, KeyError, TypeError):
        return None


# ---------------------------------------------------------------- measures

def diagonal(V):
    return float(np.linalg.norm(V.max(axis=0) - V.min(axis=0)))


def face_normals(V, F):
    return np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])


def triangle_orientation(S, SF, M, T, TF):
    """Fraction of the source surface (by triangle area) whose mapped triangles face the way the
    target does where they land (the target face with the nearest centroid); a collapsed mapped
    triangle does not count. Exact maps score 0.97 to 1, a reflected one about 0 — but a right
    map with noise at the scale of one triangle flips many small triangles (0.6 to 0.8 for a map
    with a dense median error of 0.01), so this is a diagnostic, not the verdict."""
    n = face_normals(M, SF)
    area = np.linalg.norm(face_normals(S, SF), axis=1)
    centroids = M[SF].mean(axis=1)
    _, nearest = cKDTree(T[TF].mean(axis=1)).query(centroids)
    nt = face_normals(T, TF)[nearest]
    length = np.linalg.norm(n, axis=1)
    alive = length > 1e-12 * diagonal(T) ** 2
    agree = np.einsum('ij,ij->i', n, nt) > 0
    return float(np.sum(area * (agree & alive)) / np.sum(area))


def vertex_normals(V, F):
    n = face_normals(V, F)  # area-weighted
    out = np.zeros_like(V)
    for k in range(3):
        np.add.at(out, F[:, k], n)
    return out / np.maximum(np.linalg.norm(out, axis=1), 1e-300)[:, None]


NEIGHBOURHOOD = 0.04  # radius of the orientation patches, relative to the source diagonal
SAMPLES = 2000        # patch centres (a seeded random subset of the source vertices)
MEMBERS = 4000        # patch members are drawn from this many source vertices, so that a patch
PATCH = 32            # of at most 32 members spans the radius on dense meshes too


def tangent_bases(n):
    """Rows: unit e1, e2 with (e1, e2, n) right-handed, for each row of n (unit)."""
    a = np.where((np.abs(n[:, 0]) < 0.9)[:, None], [1.0, 0, 0], [0, 1.0, 0])
    e1 = np.cross(n, a)
    e1 /= np.linalg.norm(e1, axis=1)[:, None]
    return e1, np.cross(n, e1)


def unit_rows(v):
    length = np.linalg.norm(v, axis=1)
    return v / np.maximum(length, 1e-300)[:, None], length > 0


def orientation_fraction(S, SF, M, T, TF):
    """Fraction of the source surface whose map preserves orientation at the scale of a patch
    (radius 0.04 of the diagonal): around each sampled source vertex, the least-squares linear
    map A from the patch's source tangent plane to the tangent plane where it lands must have
    det A > 0 (det A has the sign of det(X^T Y), X and Y the centred patch coordinates in the
    two planes). The planes' normals are patch averages (source: the vertex normals of the
    members facing the centre's way, so not the far side of a thin part; target: the normal of
    the target face nearest each mapped member), so one vertex mapped to the far side of a leg
    does not flip its patch. A reflected map gives 0, the true maps 0.985 to 1, and noise smaller
    than a patch does not count against a right map (it does in triangle_orientation)."""
    ns = vertex_normals(S, SF)
    nt = unit_rows(face_normals(T, TF))[0]
    _, near = cKDTree(T[TF].mean(axis=1)).query(M)
    image_normal = nt[near]  # the target's normal where each source vertex lands
    rng = np.random.default_rng(1)
    members = rng.choice(len(S), size=min(MEMBERS, len(S)), replace=False)
    centres = members[:min(SAMPLES, len(members))]
    dist, idx = cKDTree(S[members]).query(S[centres], k=min(PATCH, len(members)))
    idx = members[idx]  # (C, k) source vertices
    use = (dist <= NEIGHBOURHOOD * diagonal(S)) & (np.einsum('ckj,cj->ck', ns[idx], ns[centres]) > 0.3)
    use[:, :4] = True  # the nearest few always: a patch needs 3 points to have a plane
    w = use[:, :, None].astype(float)
    source_n, ok_s = unit_rows((ns[idx] * w).sum(axis=1))
    target_n, ok_t = unit_rows((image_normal[idx] * w).sum(axis=1))
    e1, e2 = tangent_bases(source_n)
    f1, f2 = tangent_bases(target_n)
    count = w.sum(axis=1)
    P = S[idx] - (S[idx] * w).sum(axis=1)[:, None] / count[:, None]
    Q = M[idx] - (M[idx] * w).sum(axis=1)[:, None] / count[:, None]
    X = np.stack([np.einsum('ckj,cj->ck', P, e1), np.einsum('ckj,cj->ck', P, e2)], axis=2) * w
    Y = np.stack([np.einsum('ckj,cj->ck', Q, f1), np.einsum('ckj,cj->ck', Q, f2)], axis=2) * w
    det = np.linalg.det(np.einsum('cki,ckj->cij', X, Y))
    return float(np.mean((det > 0) & ok_s & ok_t))


def measure(S, SF, T, TF, M, truth, pairs):
    diag = diagonal(T)
    row = {'source_vertices': len(S), 'target_vertices': len(T)}
    if truth is not None:
        e = np.linalg.norm(M - truth, axis=1) / diag
        row['dense_median'], row['dense_max'] = float(np.median(e)), float(e.max())
    if len(pairs):
        e = np.linalg.norm(M[pairs[:, 0]] - T[pairs[:, 1]], axis=1) / diag
        row['landmark_median'], row['landmark_max'] = float(np.median(e)), float(e.max())
    row['orientation'] = orientation_fraction(S, SF, M, T, TF)
    row['triangles_preserved'] = triangle_orientation(S, SF, M, T, TF)
    return row


def verdict(row):
    """The thresholds this row misses (empty: passes)."""
    misses = []
    if 'dense_median' in row and row['dense_median'] > DENSE_MEDIAN:
        misses.append('dense median > %g' % DENSE_MEDIAN)
    if row.get('landmark_limits'):
        med, mx = row['landmark_limits']
        if row['landmark_median'] > med:
            misses.append('landmark median > %g' % med)
        if mx is not None and row['landmark_max'] > mx:
            misses.append('landmark max > %g' % mx)
    if row['orientation'] < ORIENTATION:
        misses.append('orientation < %g' % ORIENTATION)
    return misses


# ---------------------------------------------------------------- cases

def generated_cases(folder):
    if not os.path.isdir(folder):
        raise CaseError('%s: not a folder' % folder)
    if os.path.isfile(os.path.join(folder, 'case.json')):
        return [folder]
    subs = sorted(os.path.join(folder, d) for d in os.listdir(folder))
    found = [d for d in subs if os.path.isfile(os.path.join(d, 'case.json'))]
    if not found:
        raise CaseError('%s: no case.json in it or its sub-folders' % folder)
    return found


def load_generated(folder):
    try:
        info = json.load(open(os.path.join(folder, 'case.json')))
        info['kind'], info['dense_truth']
    except (ValueError, KeyError) as e:
        raise CaseError('%s/case.json: not a make_ground_truth case (%s)' % (folder, e))
    source, target = os.path.join(folder, 'source.off'), os.path.join(folder, 'target.off')
    S, SF = read_mesh(source)
    T, TF = read_mesh(target)
    for key, n in (('source_vertices', len(S)), ('target_vertices', len(T))):
        if info.get(key) != n:
            raise CaseError('%s: case.json says %s %s, the mesh has %d' % (folder, key, info.get(key), n))
    truth = read_points(os.path.join(folder, 'true_map.txt'), len(S)) if info['dense_truth'] else None
    if truth is not None and not info.get('true_map_max_distance_to_target', 1.0) < 1e-6:
        raise CaseError('%s: the true map is not on the target (case.json: %s)' % (
            folder, info.get('true_map_max_distance_to_target')))
    pairs = read_pairs(os.path.join(folder, 'landmarks.pairs'), len(S), len(T))
    name = '%s/%s' % (os.path.basename(os.path.dirname(os.path.abspath(folder))), info['kind'])
    return dict(name=name, source=source, target=target, S=S, SF=SF, T=T, TF=TF, truth=truth,
                pairs=pairs, folder=folder, limits=None)


def load_pair(source, target, pairs_file, limits=None):
    S, SF = read_mesh(source)
    T, TF = read_mesh(target)
    pairs = read_pairs(pairs_file, len(S), len(T))
    name = '%s -> %s' % (os.path.splitext(os.path.basename(source))[0],
                         os.path.splitext(os.path.basename(target))[0])
    return dict(name=name, source=source, target=target, S=S, SF=SF, T=T, TF=TF, truth=None,
                pairs=pairs, folder=None, limits=limits)


# ---------------------------------------------------------------- the suite

SUITE_SHARED = [  # mesh, landmarks file, side, resize
    ('cow.off', 'cow-horse.pairs', 'source', 0),
    ('horse.off', 'cow-horse.pairs', 'target', 0),
    ('pig.off', 'pig-triceratops.pairs', 'source', 0),
    ('triceratops.off', 'pig-triceratops.pairs', 'target', 0),
    ('bunny.off', 'bunny-horse.pairs', 'source', 0),
    ('max-planck.obj', 'max-planck-venus.pairs', 'source', 0),
    ('venus.off', 'max-planck-venus.pairs', 'target', 10000),
]
SUITE_CGAL = ['bull.off', 'camel.off', 'dino.off', 'homer.off']  # closed genus 0


def make_suite(models, make_gt, work, notes):
    """Generates every case kind from the shared meshes and the libcgal-demo meshes."""
    folders = []
    meshes = [(os.path.join(models, m), os.path.join(EXAMPLES, p), side, resize)
              for m, p, side, resize in SUITE_SHARED]
    if os.path.isfile(CGAL_DATA):
        with tarfile.open(CGAL_DATA) as tar:
            for m in SUITE_CGAL:
                member = tar.getmember('data/meshes/' + m)
                member.name = m
                tar.extract(member, os.path.join(work, 'cgal'))
                meshes.append((os.path.join(work, 'cgal', m), None, None, 0))
    for mesh, pairs, side, resize in meshes:
        name = os.path.splitext(os.path.basename(mesh))[0]
        out = os.path.join(work, 'cases', name)
        cmd = [make_gt, mesh, '-o', out, '--force']
        if pairs:
            cmd += ['--landmarks', pairs, '--landmark-side', side]
        if resize:
            cmd += ['--resize', str(resize)]
        r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if r.returncode != 0:
            raise CaseError('make_ground_truth %s failed: %s' % (mesh, r.stderr.strip()))
        notes += ['note: ' + l for l in r.stderr.strip().splitlines()]  # cases a shape cannot make
        folders.append(out)
    return folders


# ---------------------------------------------------------------- table

def fmt(row, key):
    return '%.3f' % row[key] if key in row else '—'


HEADER = ('| case | S → T vertices | dense median | dense max | landmark median | landmark max '
          '| orientation | triangles kept | time s (stage) | unsure | verdict |\n|---|---|---|---|---|---|---|---|---|---|---|')


def fmt_time(row):
    """CLI wall time, and the stage's own seconds.correspondence in brackets when reported."""
    if 'seconds' not in row:
        return '—'
    stage = ' (%.2f)' % row['stage_seconds'] if 'stage_seconds' in row else ''
    return '%.2f%s' % (row['seconds'], stage)


def honesty(row):
    """'confidently wrong' (parts misplaced: dense median > WRONG, no warning), 'needlessly unsure'
    (dense median <= DENSE_MEDIAN with the warning), else ''."""
    if 'unsure' not in row or 'dense_median' not in row:
        return ''
    if row['dense_median'] > WRONG and not row['unsure']:
        return 'confidently wrong'
    if row['dense_median'] <= DENSE_MEDIAN and row['unsure']:
        return 'needlessly unsure'
    return ''


def fmt_unsure(row):
    if 'unsure' not in row:
        return '—'
    return ('yes' if row['unsure'] else 'no') + (' (%s)' % honesty(row) if honesty(row) else '')


def print_row(row):
    if 'error' in row:
        print('| %s | — | — | — | — | — | — | — | — | — | FAILED: %s |' % (row['name'], row['error']), flush=True)
        return
    misses = verdict(row)
    print('| %s | %d → %d | %s | %s | %s | %s | %.3f | %.3f | %s | %s | %s |' % (
        row['name'], row['source_vertices'], row['target_vertices'], fmt(row, 'dense_median'),
        fmt(row, 'dense_max'), fmt(row, 'landmark_median'), fmt(row, 'landmark_max'),
        row['orientation'], row['triangles_preserved'], fmt_time(row), fmt_unsure(row),
        'ok' if not misses else 'FAIL: ' + '; '.join(misses)), flush=True)


def print_summary(rows):
    """Per case kind (the part after '/' of a generated case's name): passing rows and the median
    of the dense medians."""
    kinds = {}
    for row in rows:
        kind = row['name'].split('/')[-1] if '/' in row['name'] else 'shared pairs'
        kinds.setdefault(kind, []).append(row)
    for kind, group in sorted(kinds.items()):
        ok = sum(1 for r in group if 'error' not in r and not verdict(r))
        med = [r['dense_median'] for r in group if 'dense_median' in r]
        lm = [r['landmark_median'] for r in group if 'landmark_median' in r]
        print('  %-17s %2d of %2d pass; median of dense medians %s, of landmark medians %s' % (
            kind, ok, len(group), '%.3f' % np.median(med) if med else '—',
            '%.3f' % np.median(lm) if lm else '—'))


def evaluate(case, args, runner, work):
    if args.use_map:
        if case['folder'] is None:
            raise CaseError('%s: --use-map needs generated cases' % case['name'])
        path = os.path.join(case['folder'], args.use_map)
        if not os.path.isfile(path):
            return None  # no such map in this case (reflected_map.txt: only the mirror cases)
        M, seconds, stage, unsure = read_points(path, len(case['S'])), None, None, None
    else:
        M, seconds, stage, unsure = run_cli(args.metamorph, runner, case['source'], case['target'],
                                    len(case['S']), work)
    row = measure(case['S'], case['SF'], case['T'], case['TF'], M, case['truth'], case['pairs'])
    row['name'] = case['name']
    row['landmark_limits'] = case['limits']
    if seconds is not None:
        row['seconds'] = seconds
    if stage is not None:
        row['stage_seconds'] = stage
    if unsure is not None:
        row['unsure'] = unsure
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--metamorph', help='the metamorph binary')
    ap.add_argument('--runner', choices=['auto', 'match', 'morph'], default='auto')
    ap.add_argument('--case', action='append', default=[], metavar='DIR')
    ap.add_argument('--pair', action='append', nargs=3, default=[], metavar=('S', 'T', 'PAIRS'))
    ap.add_argument('--shared', metavar='MODELS')
    ap.add_argument('--suite', metavar='MODELS')
    ap.add_argument('--make-ground-truth', metavar='BIN')
    ap.add_argument('--use-map', metavar='NAME')
    ap.add_argument('--work', metavar='DIR', help='scratch folder (default: a temporary one)')
    ap.add_argument('--json', metavar='FILE', help='also write the rows as JSON')
    ap.add_argument('--assert', dest='check', action='store_true', help='exit 1 when a row fails')
    args = ap.parse_args()
    if not args.use_map and not args.metamorph:
        ap.error('--metamorph is required unless --use-map')
    if args.suite and not args.make_ground_truth:
        ap.error('--suite needs --make-ground-truth')
    work = args.work or tempfile.mkdtemp(prefix='correspondence-eval-')
    os.makedirs(work, exist_ok=True)
    try:
        return run(args, work)
    except CaseError as e:
        print('correspondence_eval: error: %s' % e, file=sys.stderr)
        return 1
    finally:
        if not args.work:
            shutil.rmtree(work, ignore_errors=True)


def run(args, work):
    # Every input is loaded and checked before the first row is printed.
    cases, notes = [], []
    folders = list(args.case)
    if args.suite:
        folders += make_suite(args.suite, args.make_ground_truth, work, notes)
    for folder in folders:
        cases += [load_generated(d) for d in generated_cases(folder)]
    for s, t, p in args.pair:
        cases.append(load_pair(s, t, p))
    if args.shared:
        for s, t, p, med, mx in SHARED:
            cases.append(load_pair(os.path.join(args.shared, s), os.path.join(args.shared, t),
                                   os.path.join(EXAMPLES, p), (med, mx)))
    if not cases:
        raise CaseError('no cases (give --case, --pair, --shared or --suite)')
    if not args.use_map and not (os.path.isfile(args.metamorph) and os.access(args.metamorph, os.X_OK)):
        raise CaseError('%s: not an executable metamorph binary' % args.metamorph)
    runner = 'map file ' + args.use_map if args.use_map else args.runner
    if runner == 'auto':
        runner = 'match' if has_match(args.metamorph) else 'morph'
    print('correspondence from: %s' % (runner if args.use_map else 'metamorph ' + runner))
    for note in notes:
        print(note)
    print(HEADER)
    rows, failed = [], 0
    for case in cases:
        try:
            row = evaluate(case, args, runner, work)
        except CaseError as e:
            row = {'name': case['name'], 'error': str(e)}
        if row is None:
            continue
        print_row(row)
        failed += 'error' in row or bool(verdict(row))
        rows.append(row)
    print('%d of %d cases pass the thresholds' % (len(rows) - failed, len(rows)))
    judged = [r for r in rows if 'unsure' in r and 'dense_median' in r]
    if judged:
        print('honesty: %d confidently wrong (dense median > %g, no warning), %d needlessly unsure '
              '(<= %g with the warning), of %d' % (
                  sum(honesty(r) == 'confidently wrong' for r in judged), WRONG,
                  sum(honesty(r) == 'needlessly unsure' for r in judged), DENSE_MEDIAN, len(judged)))
    print_summary(rows)
    if args.json:
        json.dump({'runner': runner, 'rows': rows}, open(args.json, 'w'), indent=1)
    return 1 if args.check and failed else 0


if __name__ == '__main__':
    sys.exit(main())
