"""Interop checks between colony-gsd and the reference Python `gsd` package.

Usage:
  check_gsd.py check FILE EXPECTED.json   read FILE with gsd.hoomd / gsd.fl, compare to EXPECTED
  check_gsd.py write FILE EXPECTED.json   write FILE with gsd.hoomd, and the values written to EXPECTED

EXPECTED layout: {"application": str, "schema_version": [1, 4], "chunk_names": [...],
  "frames": [{"step", "box", "dimensions", "types", "typeid", "position", "orientation",
  "diameter", "logs": {NAME: {"dtype": str, "shape": [...], "data": flat list | str}}}]}
Exit status 0 on success; on a mismatch an AssertionError names the frame and field.
"""
import json
import sys

import gsd.fl
import gsd.hoomd
import numpy as np


def same(got, want, what, dtype=None):
    got = np.asarray(got)
    want = np.asarray(want, dtype=dtype if dtype is not None else got.dtype)
    assert got.shape == want.shape, f'{what}: shape {got.shape} != expected {want.shape}'
    assert np.array_equal(got, want), f'{what}: {got!r} != expected {want!r}'


def check(path, expected_path):
    with open(expected_path) as fh:
        exp = json.load(fh)
    frames = exp['frames']
    with gsd.fl.open(path, 'r') as f:
        assert f.nframes == len(frames), f'file layer: {f.nframes} frames, expected {len(frames)}'
        assert tuple(f.gsd_version) == (2, 1), f'gsd_version {f.gsd_version}'
        assert f.schema == 'hoomd', f.schema
        assert tuple(f.schema_version) == tuple(exp['schema_version']), f.schema_version
        assert f.application == exp['application'], f.application
        names = sorted(f.find_matching_chunk_names(''))
        assert names == sorted(exp['chunk_names']), f'chunk names {names}'
    with gsd.hoomd.open(path, 'r') as traj:
        assert len(traj) == len(frames), f'{len(traj)} frames, expected {len(frames)}'
        for i, (fr, e) in enumerate(zip(traj, frames)):
            w = f'frame {i}'
            assert fr.configuration.step == e['step'], f'{w} step {fr.configuration.step}'
            assert fr.configuration.dimensions == e['dimensions'], f'{w} dimensions'
            same(fr.configuration.box, e['box'], f'{w} box', np.float32)
            n = len(e['typeid'])
            assert fr.particles.N == n, f'{w} N = {fr.particles.N}, expected {n}'
            assert list(fr.particles.types) == e['types'], f'{w} types {fr.particles.types}'
            same(fr.particles.typeid, e['typeid'], f'{w} typeid', np.uint32)
            same(fr.particles.position, np.reshape(e['position'], (n, 3)), f'{w} position', np.float32)
            same(fr.particles.orientation, np.reshape(e['orientation'], (n, 4)), f'{w} orientation', np.float32)
            same(fr.particles.diameter, e['diameter'], f'{w} diameter', np.float32)
            assert sorted(fr.log) == sorted(e['logs']), f'{w} log names {sorted(fr.log)}'
            for name, le in e['logs'].items():
                got = fr.log[name]
                if le['dtype'] == 'str':
                    assert got == le['data'], f'{w} log {name}: {got!r}'
                    continue
                assert got.dtype == np.dtype(le['dtype']), f'{w} log {name} dtype {got.dtype}'
                want = np.asarray(le['data'], dtype=le['dtype']).reshape(le['shape'])
                same(got.reshape(le['shape']), want, f'{w} log {name}')
    print(f'check_gsd.py: {path}: {len(frames)} frames match')


def write(path, expected_path):
    """A hoomd file as gsd.hoomd writes it: N changes, chunks equal to frame 0 are omitted."""
    rng = np.random.default_rng(7)
    exp_frames = []
    ns = [3, 3, 5, 0, 4, 4]
    with gsd.hoomd.open(path, 'w') as traj:
        for i, n in enumerate(ns):
            fr = gsd.hoomd.Frame()
            fr.configuration.step = 100 * i + 1
            fr.configuration.box = [20.0 + i, 10.0, 0.0, 0.0, 0.0, 0.0]
            fr.configuration.dimensions = 2
            fr.particles.N = n
            fr.particles.types = ['rod', 'B']
            fr.particles.typeid = (np.arange(n) % 2).astype(np.uint32)
            pos = np.zeros((n, 3), dtype=np.float32)
            pos[:, :2] = rng.uniform(-5, 5, size=(n, 2))
            if i == 1:
                pos = exp_frames[0]['_pos']  # equal to frame 0: gsd.hoomd omits the chunk
            fr.particles.position = pos
            th = rng.uniform(0, np.pi, size=n)
            q = np.zeros((n, 4), dtype=np.float32)
            q[:, 0] = np.cos(th / 2)
            q[:, 3] = np.sin(th / 2)
            fr.particles.orientation = q
            fr.particles.diameter = np.full(n, 0.1, dtype=np.float32)
            logs = {
                'particles/age': rng.uniform(0, 1, size=n).astype(np.float64),
                'particles/cell_id': (np.arange(n) + 10 * i).astype(np.uint64),
                'particles/lineage': -(np.arange(n * 2, dtype=np.int64) + i).reshape(n, 2),
                'colony/area': np.array([1.5 * i], dtype=np.float64),
                'colony/counts': np.array([i, n, 7], dtype=np.int32),
                'label': f'frame-{i}',
            }
            fr.log = logs
            traj.append(fr)
            exp_frames.append({
                '_pos': pos,
                'step': fr.configuration.step,
                'box': [float(x) for x in np.asarray(fr.configuration.box, dtype=np.float32)],
                'dimensions': 2,
                'types': ['rod', 'B'],
                'typeid': fr.particles.typeid.tolist(),
                'position': [float(x) for x in pos.ravel()],
                'orientation': [float(x) for x in q.ravel()],
                'diameter': [float(x) for x in fr.particles.diameter],
                'logs': {
                    k: ({'dtype': 'str', 'shape': [], 'data': v} if isinstance(v, str) else
                        {'dtype': str(v.dtype), 'shape': list(v.shape), 'data': v.ravel().tolist()})
                    for k, v in logs.items()
                },
            })
    for e in exp_frames:
        del e['_pos']
    with open(expected_path, 'w') as fh:
        json.dump({'frames': exp_frames}, fh)
    print(f'check_gsd.py: wrote {path} ({len(ns)} frames)')


if __name__ == '__main__':
    cmd, path, expected = sys.argv[1:4]
    {'check': check, 'write': write}[cmd](path, expected)
