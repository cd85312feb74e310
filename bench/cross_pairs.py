#!/usr/bin/python3
"""Cross pairs: the automatic correspondence between DIFFERENT quadrupeds (issue 14's hidden measure).

The meshes come from Debian's libcgal-dev (data.tar.gz, extracted at run time into --work) and
../shared/models (the horse, when there); the hand-picked landmarks are bench/cross_pairs/*.lm
(`name vertex` per line, picked by coordinates and checked on Blender renders with the landmarks
marked, docs/correspondence-eval.md "Cross pairs"). Per pair: `metamorph match` (or `morph`), then
where the dense map (`source_to_target.txt`) sends each source landmark, distance to the target's
landmark of the same name relative to the target's bounding-box diagonal; median and max.

  bench/cross_pairs.py --metamorph build/app/metamorph [--runner match|morph] [--work DIR]
      [--shared ../shared/models] [--pairs camel:bull,cow:horse] [--json rows.json]
"""
import argparse, json, os, subprocess, sys, tarfile, time
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
CGAL_DATA = '/usr/share/doc/libcgal-dev/data.tar.gz'
CGAL_MESHES = ['camel', 'bull', 'cow', 'diplodocus', 'homer', 'armadillo', 'man']
SHARED_MESHES = ['horse']
# Every ordered pair is not needed: each mesh appears as source and as target, the two shared
# quadrupeds (cow, horse) against the CGAL ones, and the lead's camel -> bull first.
PAIRS = ['camel:bull', 'bull:camel', 'camel:cow', 'cow:camel', 'bull:cow', 'cow:bull',
         'camel:horse', 'horse:camel', 'bull:horse', 'horse:bull', 'diplodocus:camel',
         'cow:diplodocus',
         # humanoids (landmarks nose, hands, feet): a cartoon, a monster and a man
         'homer:armadillo', 'armadillo:homer', 'man:homer', 'armadillo:man']


def read_off(path):
    tok = open(path).read().split()
    colored = tok[0] == 'COFF'
    i = 1 if tok[0].endswith('OFF') else 0
    nv = int(tok[i]); i += 3
    step = 7 if colored else 3
    V = np.array([tok[i + k * step:i + k * step + 3] for k in range(nv)], float)
    return V


def read_landmarks(name):
    out = {}
    for line in open(os.path.join(HERE, 'cross_pairs', name + '.lm')):
        line = line.split('#')[0].split()
        if line:
            out[line[0]] = int(line[1])
    return out


def read_map(path, n):
    rows = [l.split() for l in open(path) if l.strip() and not l.startswith('#')]
    M = np.array(rows, float)
    if M.shape != (n, 3):
        raise ValueError('%s: %s points for %d source vertices' % (path, M.shape, n))
    return M


def mesh_paths(work, shared):
    os.makedirs(work, exist_ok=True)
    paths = {}
    with tarfile.open(CGAL_DATA) as tar:
        for m in CGAL_MESHES:
            p = os.path.join(work, m + '.off')
            if not os.path.exists(p):
                data = tar.extractfile('data/meshes/%s.off' % m).read()
                open(p, 'wb').write(data)
            paths[m] = p
    for m in SHARED_MESHES:
        p = os.path.join(shared, m + '.off')
        if os.path.exists(p):
            paths[m] = p
    return paths


def run_pair(args, paths, s, t):
    out = os.path.join(args.work, '%s-%s' % (s, t))
    cmd = [args.metamorph, args.runner, paths[s], paths[t], '-o', out, '--force']
    if args.runner == 'morph':
        cmd += ['--frames', '2']
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.time() - t0
    if p.returncode != 0:
        return {'pair': '%s -> %s' % (s, t), 'failed': p.stderr.strip()}
    VS, VT = read_off(paths[s]), read_off(paths[t])
    M = read_map(os.path.join(out, 'source_to_target.txt'), len(VS))
    ls, lt = read_landmarks(s), read_landmarks(t)
    names = [n for n in ls if n in lt]
    diag = np.linalg.norm(VT.max(0) - VT.min(0))
    err = {n: float(np.linalg.norm(M[ls[n]] - VT[lt[n]]) / diag) for n in names}
    with open(os.path.join(out, 'landmarks.pairs'), 'w') as f:
        for n in names:
            f.write('%d %d  # %s\n' % (ls[n], lt[n], n))
    stats = {}
    sp = os.path.join(out, 'stats.json')
    if os.path.exists(sp):
        stats = json.load(open(sp)).get('correspondence', {})
    unsure = 'unsure' in (p.stdout + p.stderr)
    pp = os.path.join(out, 'pairs.txt')
    if not stats and os.path.exists(pp):  # match writes no stats.json: its pairs.txt header
        for line in open(pp):
            if line.startswith('# overall confidence'):
                stats['confidence'] = float(line.split()[3])
            elif line.startswith('# metamorph match:'):
                stats['method'] = line.split(':', 1)[1].strip()
    return {'pair': '%s -> %s' % (s, t), 'median': float(np.median(list(err.values()))),
            'max': max(err.values()), 'errors': err, 'wall': wall, 'unsure': unsure,
            'confidence': stats.get('confidence'), 'method': stats.get('method')}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--metamorph', required=True)
    ap.add_argument('--runner', default='match', choices=['match', 'morph'])
    ap.add_argument('--work', default='/tmp/metamorph-cross-pairs')
    ap.add_argument('--shared', default=os.path.join(HERE, '..', '..', 'shared', 'models'))
    ap.add_argument('--pairs', default=','.join(PAIRS))
    ap.add_argument('--json')
    args = ap.parse_args()
    paths = mesh_paths(args.work, args.shared)
    rows = []
    print('| pair | landmark median | landmark max | per landmark | unsure | confidence |')
    print('|---|---|---|---|---|---|')
    for pr in args.pairs.split(','):
        s, t = pr.split(':')
        if s not in paths or t not in paths:
            print('note: %s left out (mesh missing)' % pr)
            continue
        r = run_pair(args, paths, s, t)
        rows.append(r)
        if 'failed' in r:
            print('| %s | FAILED: %s |' % (r['pair'], r['failed']))
            continue
        e = r['errors']
        cells = ' '.join('%s %.3f' % (n, e[n]) for n in e)
        conf = r['confidence']
        print('| %s | %.3f | %.3f | %s | %s | %s |' % (
            r['pair'], r['median'], r['max'], cells, 'yes' if r['unsure'] else '',
            '%.2f' % conf if isinstance(conf, (int, float)) else '—'), flush=True)
    ok = [r for r in rows if 'failed' not in r]
    if ok:
        print('%d pairs: median of medians %.3f, of maxima %.3f; %d with median <= 0.05, %d unsure'
              % (len(ok), np.median([r['median'] for r in ok]), np.median([r['max'] for r in ok]),
                 sum(r['median'] <= 0.05 for r in ok), sum(r['unsure'] for r in ok)))
    if args.json:
        json.dump(rows, open(args.json, 'w'), indent=1)
    return 1 if len(ok) < len(rows) else 0


if __name__ == '__main__':
    sys.exit(main())
