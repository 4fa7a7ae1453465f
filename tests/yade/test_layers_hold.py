"""Packings of one's own at the box's edges: a driven layer that would let a free disk through is closed (free disks
next to the gap join it) or refused (dem.packing.hold_layer, shear_box.hold_layers); a top or bottom that is not
flat is cut flat (read_packing's level) or refused (level=False); a large hole is reported; and the consolidation
estimates its time left and stops when its progress says it will not reach its target
(shear_box.consolidation_outlook)."""
import math
import os

import numpy as np
import pytest
from yade import O, utils

from conftest import ROOT
from dem import packing, shear_box

PACKINGS = os.path.join(ROOT, 'studies', 'results', 'packings')


def write(path, x, y, r):
    np.savetxt(path, np.column_stack([x, y, r]), delimiter=',', header='x,y,r', comments='')
    return str(path)


@pytest.fixture(scope='module')
def good():
    """x, y, r [m] of 200 disks compacted in the periodic cell (radii 1 mm +- 30 %), wrapped into the cell; the
    cell's width and height [m]."""
    comp = packing.compact_periodic(200, seed=3, verbose=False)
    pos = np.array([tuple(O.cell.wrap(b.state.pos)) for b in O.bodies])
    r = np.array([b.shape.radius for b in O.bodies])
    O.reset()
    return pos[:, 0], pos[:, 1], r, comp['width'], comp['height']


def layers(x, y, r, depth_in_radii=3.0):
    """The top and bottom layers' masks as check_packing cuts them."""
    rm, depth = r.mean(), depth_in_radii * r.mean()
    return y >= y.max() + packing.EDGE * rm - depth, y <= y.min() - packing.EDGE * rm + depth


def leaky(good):
    """The good packing with one top-layer disk taken out where that leaves a passage that free disks next to it
    close (the first such disk, largest first): x, y, r and the index taken out."""
    x, y, r = good[:3]
    top, _ = layers(x, y, r)
    for k in sorted(np.flatnonzero(top), key=lambda k: -r[k]):
        keep = np.arange(len(r)) != k
        try:
            info = packing.check_packing(x[keep], y[keep], r[keep])
        except ValueError:
            continue
        if info['layers']['top']['joined']:
            return x[keep], y[keep], r[keep], k
    pytest.fail('no top-layer disk leaves a passage when taken out')


def comb():
    """A packing whose top layer cannot be closed: a dense two-row floor 39 mm wide, and ten columns of 8 touching
    disks (radius 1 mm) on it, 3.9 mm apart: the layers' gaps between the columns are 1.9 mm wide, more than 0.9 of
    the disks' diameter (and less than the shape check's 2 mean radii), and the column disks below cannot bridge
    them."""
    R, P = 1e-3, 39e-3
    a = P / 19  # the floor's pitch, a little more than a diameter
    h = math.sqrt(4 * R * R - 0.25 * a * a)  # its second row's height, resting on the first
    x = list(np.arange(19) * a) + list(np.arange(19) * a + 0.5 * a)
    y = [0.0] * 19 + [h] * 19
    for k in range(10):
        xc = k * 3.9e-3
        dx = np.abs((np.array(x[19:]) - xc + 0.5 * P) % P - 0.5 * P)
        base = max(h + math.sqrt(4 * R * R - d * d) for d in dx if d < 2 * R)  # resting on the floor
        for j in range(8):
            x.append(xc)
            y.append(base + 2 * R * j)
    return np.array(x), np.array(y), np.full(len(x), R)


def test_a_row_of_disks_lets_through_what_fits_its_widest_gap():
    R, n, gap = 1e-3, 20, 0.5e-3
    x = np.arange(n) * 2 * R
    x[10:] += gap  # one gap of 0.5 mm, the rest touching; the period closes the row with touching disks
    opening, pair = packing.layer_opening(x, np.zeros(n), np.full(n, R), period=n * 2 * R + gap)
    assert opening == pytest.approx(gap) and sorted(pair) == [9, 10]
    # a second row behind it, staggered, closes nothing wider than its own gaps
    x2 = np.arange(n) * 2 * R + R
    both = packing.layer_opening(np.r_[x, x2], np.r_[np.zeros(n), np.full(n, -math.sqrt(3) * R)], np.full(2 * n, R),
                                 period=n * 2 * R + gap)
    assert both[0] < gap
    # too few disks to go around the period: inf
    assert packing.layer_opening(x[:3], np.zeros(3), np.full(3, R), period=1.0)[0] == np.inf


def test_the_studies_packings_layers_hold(good):
    """The studies' inputs pass: a compacted packing's layers and the gravity-settled packing's hold as they are; the
    bidisperse packing's top layer lets its small disks (1.4 mm) through a gap of 1.73 mm, which one of its large
    disks closes (the shear comparison's run of it lost a disk through it at strain 5.5)."""
    x, y, r, width, height = good
    for name, joined in (('gravity-settled', (0, 0)), ('bidisperse', (1, 0))):
        xs, ys, rs = packing.read_packing(os.path.join(PACKINGS, name + '.csv'), verbose=False)
        info = packing.check_packing(xs, ys, rs)
        assert (len(info['layers']['top']['joined']), len(info['layers']['bottom']['joined'])) == joined
    depth = 3 * r.mean()
    top, bottom = y >= height - depth, y < depth  # the cell's layers, as cut_layers cuts them
    free = np.flatnonzero(~top & ~bottom)
    for side, layer in (('top', top), ('bottom', bottom)):
        h = packing.hold_layer(x, y, r, np.flatnonzero(layer), free, width, side)
        assert h['holds'] and not h['joined'] and h['opening'] < 0.7 * h['limit'] / packing.LAYER_HOLD_FRACTION


def test_a_passage_in_a_layer_is_closed_by_the_free_disks_next_to_it(good, tmp_path, capsys):
    x, y, r, k = leaky(good)
    top, bottom = layers(x, y, r)
    free = np.flatnonzero(~top & ~bottom)
    h = packing.hold_layer(x, y, r, np.flatnonzero(top), free, packing.touching_period(x, y, r), 'top')
    assert h['opening0'] >= h['limit'] and h['holds'] and h['opening'] < h['limit']
    period = packing.touching_period(x, y, r)
    assert set(h['joined']) <= set(free) and abs((h['x0'] - good[0][k] + 0.5 * period) % period - 0.5 * period) < 4 * r.max()
    # the box: the same disks join its top layer, one line says so, and with close_layers=False it is refused
    path = write(tmp_path / 'leaky.csv', x, y, r)
    for close in (True, False):
        comp = packing.load_packing(path)
        O.dt = 0.5 * utils.PWaveTimeStep()
        capsys.readouterr()
        if not close:
            with pytest.raises(ValueError, match='close_layers'):
                shear_box.build('weakPeriodic', comp['ids'], comp, 30.0, normal_stress=1e5, coupling='contact', close_layers=False)
            continue
        d = shear_box.build('weakPeriodic', comp['ids'], comp, 30.0, normal_stress=1e5, coupling='contact')
        lines = [l for l in capsys.readouterr().out.splitlines() if l.startswith('shear box: the top driven layer')]
        assert len(lines) == 1 and ('%d free disk' % len(h['joined'])) in lines[0], lines
        joined = set(comp['ids'][i] for i in h['joined'])
        assert joined <= set(d.top) and not joined & set(d.free) and len(d.free) == len(r) - len(d.top + d.bottom) // 2


def test_a_passage_no_free_disk_closes_is_refused_naming_where(tmp_path):
    x, y, r = comb()
    with pytest.raises(ValueError) as e:
        packing.check_packing(x, y, r)
    message = str(e.value)
    assert 'top driven layer' in message and 'rows ' in message and 'layerDepthInRadii' not in message, message
    path = write(tmp_path / 'comb.csv', x, y, r)
    with pytest.raises(ValueError):
        packing.read_packing(path)


def sloped(good, rise_in_radii=8.0):
    """The good packing stacked on itself (twice as high), its top cut along a slope rising by rise_in_radii mean
    radii across the width: x, y, r."""
    x, y, r, width, h = good  # stacked one cell height up: the periodic packing goes on seamlessly
    x, y, r = np.r_[x, x], np.r_[y, y + h], np.r_[r, r]
    top = y.max() - rise_in_radii * r.mean() * (x - x.min()) / width
    keep = y <= top
    return x[keep], y[keep], r[keep]


def test_a_sloping_top_is_cut_flat_by_default_and_refused_with_level_off(good, tmp_path, capsys):
    x, y, r = sloped(good)
    path = write(tmp_path / 'sloped.csv', x, y, r)
    with pytest.raises(packing.ShapeError) as e:
        packing.read_packing(path, level=False)
    assert e.value.side == 'top'
    capsys.readouterr()
    xs, ys, rs = packing.read_packing(path)
    out = [l for l in capsys.readouterr().out.splitlines() if 'level=0' in l]
    removed = len(r) - len(rs)
    assert len(out) == 1 and ' %d disks ' % removed in out[0], out
    assert 0 < removed < 0.5 * len(r) and ys.max() < y.max()
    packing.check_packing(xs, ys, rs)  # what is left passes as it is
    capsys.readouterr()
    packing.read_packing(path)  # read again in this process (the run script reads twice): no second line
    assert 'level=0' not in capsys.readouterr().out
    # the cut is the highest level at which the layer spans the width: one disk more, and it does not
    keep, level = packing.flat_cut(x, y, r, 'top', 3 * r.mean())
    assert keep.sum() == len(rs) and level == pytest.approx(ys.max())


def test_a_large_hole_is_reported_before_the_consolidation_closes_it(good, tmp_path, capsys):
    x, y, r, width, _ = good
    xm, ym = x.min() + 0.5 * width, 0.5 * (y.min() + y.max())
    far = np.hypot(x - xm, y - ym) > 3.5 * r.mean()  # a round hole of about 7 mean radii across, in the middle
    hole = packing.largest_hole(x[far], y[far], r[far], width, y.min() + 3e-3, y.max() - 3e-3)
    assert hole['count'] == 1 and abs(hole['x'] - xm) < 2 * r.mean() and abs(hole['y'] - ym) < 2 * r.mean()
    assert 4 * r.mean() < hole['diameter'] < 7 * r.mean()
    assert packing.largest_hole(x, y, r, width, y.min() + 3e-3, y.max() - 3e-3)['count'] == 0  # a compacted packing: none
    path = write(tmp_path / 'holed.csv', x[far], y[far], r[far])
    capsys.readouterr()
    packing.read_packing(path)
    assert len(capsys.readouterr().out.splitlines()) == 1  # one line
    packing.read_packing(write(tmp_path / 'whole.csv', x, y, r))
    assert not capsys.readouterr().out  # and none for the packing without the hole


def test_the_consolidation_outlook_from_its_progress():
    out = shear_box.consolidation_outlook
    assert np.isnan(out([(0, 0.0, 0.0, 0.7)], 0.02))
    # the stress 50 % -> 60 % of the target over 1000 steps: 0.38 more to go at 1e-4 per step
    assert out([(0, 0.5, 0.0, 0.8), (1000, 0.6, -0.001, 0.8)], 0.02) == pytest.approx(3800)
    assert out([(0, 0.5, 0.0, 0.8), (1000, 0.99, -0.001, 0.8)], 0.02, settle_steps=600) == 600
    # no stress yet: the height's decrease (1e-3 per 1000 steps) to the strain left to PHI_JAMMED
    steps = out([(0, 0.0, 0.0, 0.7), (1000, 0.0, -0.001, 0.7)], 0.02)
    assert steps == pytest.approx(1e6 * math.log(shear_box.PHI_JAMMED / 0.7))
    assert out([(0, 0.0, 0.0, 0.7), (1000, 0.0, 0.0, 0.7)], 0.02) == np.inf  # no progress at all
    assert out([(0, 0.9, 0.0, 0.7), (1000, 0.8, -0.001, shear_box.PHI_JAMMED)], 0.02) == np.inf  # jammed and short


def test_a_consolidation_that_makes_no_progress_stops_early_saying_so(good, tmp_path, capsys):
    """A top layer held fast (its velocity zeroed after the servo each step): the stress never rises, the height does
    not move; past OUTLOOK_AFTER of the step budget the consolidation stops, long before the budget's end."""
    from yade.wrapper import PyRunner
    from dem import runners
    x, y, r = good[:3]
    path = write(tmp_path / 'loose.csv', x, y * 1.04, r)
    comp = packing.load_packing(path)
    O.dt = 0.5 * utils.PWaveTimeStep()
    rate = 1e-2 / (2e-3 * math.sqrt(2600 / 1e5))
    d = shear_box.build('weakPeriodic', comp['ids'], comp, rate, normal_stress=1e5, coupling='contact')

    def hold():
        shear_box.engine('topLayer').velocity = 0.0
    k = [e.label for e in O.engines].index('servo') + 1  # after the servo, before the layers' TranslationEngines
    O.engines = O.engines[:k] + [PyRunner(command=runners.command(hold), iterPeriod=1)] + O.engines[k:]
    start = O.iter
    with pytest.raises(shear_box.NotSettled, match='within its step budget'):
        shear_box.consolidate(d, 1e5, rate, max_strain=0.05, chunk=20)
    steps = O.iter - start
    young, dens = 1e8, 2600.0
    yb, yt = d.layer_lines()
    budget = 0.05 / (min(rate, 0.25 * 1e5 * math.sqrt(young / dens) / (2 * young * (yt - yb))) * O.dt)
    assert shear_box.OUTLOOK_AFTER * budget <= steps < 0.5 * budget
    lines = [l for l in capsys.readouterr().out.splitlines() if l.startswith('consolidation: ')]
    assert lines and all('left' in l for l in lines)  # each progress line has the time left
