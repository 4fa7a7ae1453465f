"""A packing of one's own (packing=FILE.csv) that the shear box cannot use is refused before anything runs
(dem.packing.check_packing, called by read_packing): each refusal on a small CSV, its message naming the
cause and the rows; and a good packing, compacted in the periodic cell, passes."""
import os
import subprocess
import warnings

import numpy as np
import pytest
from yade import O

from conftest import ROOT
from dem import packing


def write_packing(path, x, y, r, comments=()):
    with open(path, 'w') as f:
        f.write(''.join('# %s\n' % c for c in comments) + 'x,y,r\n')
        f.write(''.join('%r,%r,%r\n' % (float(a), float(b), float(c)) for a, b, c in zip(x, y, r)))
    return str(path)


@pytest.fixture(scope='module')
def good():
    """x, y, r [m] of 200 disks compacted in the periodic cell (radii 1 mm +- 30 %), wrapped into the cell."""
    packing.compact_periodic(200, seed=3, verbose=False)
    pos = np.array([tuple(O.cell.wrap(b.state.pos)) for b in O.bodies])
    r = np.array([b.shape.radius for b in O.bodies])
    O.reset()
    return pos[:, 0], pos[:, 1], r


def refusal(tmp_path, x, y, r, name='pack.csv', **kw):
    path = write_packing(tmp_path / name, x, y, r)
    with pytest.raises(ValueError) as e:
        packing.read_packing(path, **kw)
    message = str(e.value)
    assert message.startswith('packing %s: ' % path), message
    return message


def test_a_good_packing_passes(good, tmp_path):
    x, y, r = good
    path = write_packing(tmp_path / 'good.csv', x, y, r, comments=['compacted', 'in the periodic cell'])
    with warnings.catch_warnings():
        warnings.simplefilter('error')  # no warning either
        xr, yr, rr = packing.read_packing(path)
    assert len(rr) == 200 and np.allclose(xr, x)
    info = packing.check_packing(x, y, r)
    assert info['pieces'] == [200] and 0.65 < info['solidFraction'] < 0.9  # over the bounding box
    comp = packing.load_packing(path)  # and the box's scene is built from it
    assert len(comp['ids']) == 200 and comp['width'] == pytest.approx(info['period'])


def test_a_disk_listed_twice_is_refused(good, tmp_path):
    x, y, r = good
    k = 17  # disk 17 is row 19; its copy, disk 200, row 202
    message = refusal(tmp_path, np.r_[x, x[k]], np.r_[y, y[k] + 1e-3 * r[k]], np.r_[r, r[k]])
    assert 'disks listed twice or at one place' in message and '1 pair: rows 19 and 202' in message, message


def test_rows_are_the_files_lines_with_comment_lines(good, tmp_path):
    x, y, r = good
    path = write_packing(tmp_path / 'commented.csv', np.r_[x, x[0]], np.r_[y, y[0]], np.r_[r, r[0]],
                         comments=['made', 'by hand', 'today'])
    with pytest.raises(ValueError, match='rows 5 and 205'):  # three comment lines, then the header: disk k is line k + 5
        packing.read_packing(path)


def test_radii_given_as_diameters_are_refused_with_the_hint(good, tmp_path):
    x, y, r = good
    message = refusal(tmp_path, x, y, 2 * r)
    assert 'overlap by more than 10 % of the smaller radius' in message, message
    assert 'are these diameters? the r column is the radius in metres' in message, message
    assert 'rows ' in message and ' and ' in message


def test_one_large_overlap_is_refused_without_the_hint(good, tmp_path):
    x, y, r = good
    i = int(np.argmin(np.hypot(x - x.mean(), y - y.mean())))  # a disk in the middle
    d = np.hypot(x - x[i], y - y[i])
    d[i] = np.inf
    j = int(np.argmin(d))
    x2, y2 = x.copy(), y.copy()
    s = (r[i] + r[j] - 0.3 * min(r[i], r[j])) / d[j]  # move j towards i: 30 % overlap
    x2[j], y2[j] = x[i] + s * (x[j] - x[i]), y[i] + s * (y[j] - y[i])
    message = refusal(tmp_path, x2, y2, r)
    a, b = sorted((i + 2, j + 2))
    assert 'overlap by more than 10 %' in message and 'rows %d and %d' % (a, b) in message, message
    assert 'diameters' not in message


def test_two_separate_pieces_are_refused(good, tmp_path):
    x, y, r = good
    far = x.max() - x.min() + 10 * r.max()  # a copy of the packing beside it, 10 radii away
    message = refusal(tmp_path, np.r_[x, x + far], np.r_[y, y], np.r_[r, r])
    assert 'not one connected piece' in message and '2 pieces of 200, 200 disks' in message, message
    assert 'piece 2 (200 disks): rows 202, 203, 204, 205, 206 and 195 more' in message, message


def test_lone_disks_more_than_one_percent_of_n_are_refused(good, tmp_path):
    x, y, r = good
    inner = np.flatnonzero((np.abs(y - y.mean()) < 0.25 * np.ptp(y)) & (np.abs(x - x.mean()) < 0.3 * np.ptp(x)))
    picks = []
    for k in inner:  # disks in the middle, not neighbours of each other
        if all(np.hypot(x[k] - x[p], y[k] - y[p]) > 6 * r.max() for p in picks):
            picks.append(k)
    r1 = r.copy()
    r1[picks[0]] *= 0.4  # one lone disk (a rattler in its own hole): allowed, 1 <= 1 % of 200
    assert packing.check_packing(x, y, r1)['lone'] == [picks[0] + 2]
    r3 = r.copy()
    r3[picks[:3]] *= 0.4  # three: refused
    message = refusal(tmp_path, x, y, r3)
    rows = ', '.join('%d' % (k + 2) for k in sorted(picks[:3]))
    assert 'not one connected piece' in message and '3 lone disks (at most 1 % of N allowed): rows ' + rows in message, message


def test_a_round_blob_is_refused_as_a_shape_the_box_cannot_use(good, tmp_path):
    x, y, r = good
    blob = np.hypot(x - x.mean(), y - y.mean()) < 0.45 * min(np.ptp(x), np.ptp(y))
    message = refusal(tmp_path, x[blob], y[blob], r[blob], level=False)  # by default cut flat (test_layers_hold.py)
    assert 'a shape the box cannot use: it needs a layer spanning its width, with a flat top and bottom' in message, message
    assert 'the top driven layer' in message and 'rows ' in message and "leaves a gap of" in message, message


def test_a_mean_radius_outside_a_micrometre_to_a_metre_warns_and_names_the_units(good, tmp_path):
    x, y, r = (1e6 * a for a in good)  # micrometres given as metres
    path = write_packing(tmp_path / 'um.csv', x, y, r)
    with pytest.warns(UserWarning, match='the columns x, y, r are in metres'):
        packing.read_packing(path)  # a warning, not an error
    with pytest.warns(UserWarning, match='mean radius is 1e-07 m'):
        n = 60
        packing.check_packing(2e-7 * (np.arange(n) % 10), 2e-7 * (np.arange(n) // 10), np.full(n, 1e-7))


def test_a_large_lattice_is_one_piece_of_its_own_period():
    nx, ny = 250, 200  # a hexagonal lattice of touching disks, radii 1 mm
    j, i = np.mgrid[0:ny, 0:nx]
    x, y = ((i + 0.5 * (j % 2)) * 2e-3).ravel(), (j * np.sqrt(3) * 1e-3).ravel()
    r = np.full(x.size, 1e-3)
    info = packing.check_packing(x, y, r)  # 50 000 disks: O(N log N) (about 0.1 s here; a timing is not asserted)
    assert info['pieces'] == [50000] and info['period'] == pytest.approx(0.5)


def test_the_run_script_refuses_before_anything_runs(good, tmp_path):
    x, y, r = good
    path = write_packing(tmp_path / 'diameters.csv', x, y, 2 * r)
    p = subprocess.run([os.path.join(ROOT, 'scripts', 'yade-ext'), '-n', '-x', os.path.join(ROOT, 'studies', 'run_shear_box.py'),
                        str(tmp_path / 'out'), 'packing=%s' % path], capture_output=True, text=True, timeout=300,
                       stdin=subprocess.DEVNULL)
    out = p.stdout + p.stderr
    assert p.returncode == 2 and 'are these diameters?' in out and 'Traceback' not in out, out[-2000:]
    assert 'compacting' not in p.stdout and 'disks from' not in p.stdout


PACKINGS = os.path.join(ROOT, 'studies', 'results', 'packings')


@pytest.mark.parametrize('name', ['gravity-settled', 'bidisperse'])
def test_the_studys_own_settled_packings_pass_the_checks(name):
    """studies/make_packings.py's packings (committed): 400 disks each, gravity-settled in a periodic-x cell."""
    path = os.path.join(PACKINGS, name + '.csv')
    with warnings.catch_warnings():
        warnings.simplefilter('error')
        x, y, r = packing.read_packing(path)
    header = [line for line in open(path) if line.startswith('#')]
    assert len(r) == 400 and any('make_packings.py' in line for line in header)
    assert any('settled under gravity 9.81' in line for line in header)
    if name == 'bidisperse':
        sizes, counts = np.unique(r, return_counts=True)
        assert np.allclose(sizes, [0.7e-3, 1.4e-3]) and abs(counts[0] - 200) < 25
    else:
        assert 0.7e-3 <= r.min() and r.max() <= 1.3e-3 and abs(r.mean() - 1e-3) < 0.05e-3
    assert y.min() > 0  # above the floor's top
    width = float(next(line for line in header if 'of width' in line).split('of width ')[1].split(' m')[0])
    assert packing.touching_period(x, y, r) == pytest.approx(width, rel=1e-3)  # the cell's period, no side walls
    assert 18 < width / (2 * r.mean()) < 22


def test_make_packings_quick_writes_packings_that_pass(tmp_path):
    out = tmp_path / 'packings'
    p = subprocess.run([os.path.join(ROOT, 'scripts', 'yade-ext'), '-n', '-x', os.path.join(ROOT, 'studies', 'make_packings.py'),
                        str(out), '--quick'], capture_output=True, text=True, timeout=600, stdin=subprocess.DEVNULL)
    assert p.returncode == 0 and 'Traceback' not in p.stdout + p.stderr, p.stdout[-2000:] + p.stderr[-2000:]
    for name in ('gravity-settled', 'bidisperse'):
        x, y, r = packing.read_packing(str(out / (name + '.csv')))
        assert len(r) == 60
        assert '%s: 60 disks, solid fraction ' % name in p.stdout


def test_make_packings_imports_without_running():
    from dem import make_packings
    assert callable(make_packings.make) and len(O.bodies) == 0
    # the command line without its folder: a usage error from the parser, before YADE is imported
    r = subprocess.run(['/usr/bin/python3.11', os.path.join(ROOT, 'studies', 'make_packings.py')], capture_output=True,
                       text=True, timeout=120, stdin=subprocess.DEVNULL)
    assert r.returncode == 2 and 'Traceback' not in r.stderr, r.stderr
