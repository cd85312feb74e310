"""Readers for bench/correspondence_eval.py: meshes (OFF, COFF, OBJ), text maps (one `x y z` line
per source vertex, the format of `metamorph match`'s source_to_target.txt), --pairs files and the
end positions of the source vertices in a version-1 morph file (docs/morph-file.md). Every
problem is a CaseError naming the file. numpy only."""
import os
import struct
import subprocess

import numpy as np


class CaseError(Exception):
    """A case whose inputs do not check out: reported, never measured."""


def read_off(path):
    words = []
    with open(path) as f:
        for line in f:
            words.extend(line.split('#')[0].split())
    if not words or not words[0].endswith('OFF'):
        raise CaseError('%s: not an OFF file' % path)
    skip = 3 if words[0] == 'COFF' else 0
    nv, nf = int(words[1]), int(words[2])
    pos, k = [], 4
    for _ in range(nv):
        pos.append([float(w) for w in words[k:k + 3]])
        k += 3 + skip
    faces = []
    for _ in range(nf):
        n = int(words[k])
        idx = [int(w) for w in words[k + 1:k + 1 + n]]
        faces.extend([idx[0], idx[i], idx[i + 1]] for i in range(1, n - 1))
        k += 1 + n
        while k < len(words) and not words[k].isdigit():  # per-face colours
            k += 1
    return np.array(pos, float), np.array(faces, int)


def read_obj(path):
    pos, faces = [], []
    with open(path) as f:
        for line in f:
            w = line.split('#')[0].split()
            if not w:
                continue
            if w[0] == 'v':
                pos.append([float(x) for x in w[1:4]])
            elif w[0] == 'f':
                idx = [int(x.split('/')[0]) for x in w[1:]]
                idx = [i - 1 if i > 0 else len(pos) + i for i in idx]
                faces.extend([idx[0], idx[i], idx[i + 1]] for i in range(1, len(idx) - 1))
    return np.array(pos, float), np.array(faces, int)


def read_mesh(path):
    if not os.path.isfile(path):
        raise CaseError('%s: missing' % path)
    try:
        V, F = read_obj(path) if path.lower().endswith('.obj') else read_off(path)
    except (ValueError, IndexError) as e:
        raise CaseError('%s: cannot parse (%s)' % (path, e))
    if len(V) == 0 or len(F) == 0 or F.min() < 0 or F.max() >= len(V):
        raise CaseError('%s: empty mesh or face index out of range' % path)
    return V, F


def read_points(path, count):
    if not os.path.isfile(path):
        raise CaseError('%s: missing' % path)
    rows = [l.split('#')[0].split() for l in open(path)]
    rows = [r for r in rows if r]
    if any(len(r) != 3 for r in rows):
        raise CaseError('%s: a line without exactly 3 numbers' % path)
    try:
        P = np.array(rows, float).reshape(-1, 3)
    except ValueError:
        raise CaseError('%s: a coordinate is not a number' % path)
    if len(P) != count:
        raise CaseError('%s: %d points for %d source vertices' % (path, len(P), count))
    if not np.isfinite(P).all():
        raise CaseError('%s: a coordinate is not finite' % path)
    return P


def read_pairs(path, ns, nt):
    if not os.path.isfile(path):
        raise CaseError('%s: missing' % path)
    pairs = []
    for n, line in enumerate(open(path), 1):
        w = line.split('#')[0].split()
        if not w:
            continue
        if len(w) != 2 or not all(x.isdigit() for x in w) or not (int(w[0]) < ns and int(w[1]) < nt):
            raise CaseError('%s: line %d: not a pair of vertex indices of these meshes' % (path, n))
        pairs.append((int(w[0]), int(w[1])))
    return np.array(pairs, int).reshape(-1, 2)


def morph_file_images(path, count):
    """Where morph.morph (docs/morph-file.md) sends each source vertex."""
    if not os.path.isfile(path):
        raise CaseError('%s: missing' % path)
    b = open(path, 'rb').read()
    if b[:8] == b'METAMORF' and len(b) > 20 and struct.unpack_from('<I', b, 8)[0] in (2, 3, 4, 5, 6):
        # Versions 2 to 6: the image (of version 1, 3, 4, 5 or 6, the same layout up to the patches) as one zstd frame
        # after a 20-byte header (Python's own zstd module is newer than Debian's Python; the
        # zstd command is Debian's).
        b = subprocess.run(['zstd', '-dc'], input=b[20:], stdout=subprocess.PIPE, check=True).stdout
    if b[:8] != b'METAMORF' or struct.unpack_from('<I', b, 8)[0] not in (1, 3, 4, 5, 6):
        raise CaseError('%s: not a morph file of version 1 to 6' % path)
    off = 8 + 4 + 4 + 8 + 4 + 32 + 32 + 32 + 12
    (n,) = struct.unpack_from('<I', b, off)
    rec = np.frombuffer(b, dtype=np.dtype([('s', '<f8', 3), ('t', '<f8', 3), ('si', '<i4'),
                                           ('ti', '<i4'), ('ins', '<f8'), ('rem', '<f8')]),
                        count=n, offset=off + 4)
    src = rec[(rec['si'] >= 0) & (rec['si'] < count)]
    if len(np.unique(src['si'])) != count:
        raise CaseError('%s: holds %d of the %d source vertices' % (path, len(np.unique(src['si'])), count))
    images = np.empty((count, 3))
    images[src['si']] = src['t']
    return images
