"""The weak box's re-cut (dem.recut): the same material, another representative of its period."""
import json
import math
import os

import numpy as np
import pytest
from yade import O, utils

from dem import packing, recut, shear_box
from test_shear_box import read_csv, run_box


def test_shifts_only_past_the_overhang_and_then_to_the_straight_seam():
    P, xc = 1.0, 0.5
    x = np.array([0.2, 0.5, 1.05, 1.2, -0.1])  # 1.05 and -0.1 beyond the lines 0 and 1, by less than 0.25
    assert not recut.shifts(x, xc, P, 0.25).any()
    x2 = np.append(x, 1.3)  # 0.3 beyond: a re-cut, every disk beyond the lines moves
    assert list(recut.shifts(x2, xc, P, 0.25)) == [0, 0, -1, -1, 1, -1]
    with pytest.raises(ValueError):
        recut.shifts([0.0, float('nan')], xc, P, 0.25)
    with pytest.raises(ValueError):
        recut.shifts(x, xc, 0.0, 0.25)


def test_offsets_of_pairs_across_a_recut():
    assert recut.new_offset(0, 0, 0) == 0        # a direct contact left alone
    assert recut.new_offset(0, -1, 0) == -1      # its first disk moved left: a seam pair, first disk on the left
    assert recut.new_offset(0, 0, -1) == 1       # its second disk moved left: a seam pair, second disk on the left
    assert recut.new_offset(-1, 0, -1) == 0      # a seam pair whose right disk moved to the left: direct
    assert recut.new_offset(-1, 1, 0) == 0       # ... or whose left disk moved to the right
    assert recut.new_offset(-1, -1, -1) == -1    # both moved: still a seam pair
    with pytest.raises(ValueError):
        recut.new_offset(-1, -1, 1)


def _sheared_box(strain=0.4, n=150, seed=4):
    """A weak box with contacts, never re-cut by itself, sheared to `strain` at I = 1e-2."""
    comp = packing.compact_periodic(n, seed=seed, verbose=False)
    O.dt = 0.5 * utils.PWaveTimeStep()
    rate = 1e-2 / (2e-3 * math.sqrt(2600 / 1e5))
    d = shear_box.build('weakPeriodic', comp['ids'], comp, rate, normal_stress=1e5, coupling='contact', recut_overhang=None)
    packing.run_to_stop(int(strain / (rate * O.dt)))
    return d


def _state(d):
    ids = list(d.free) + list(d.top) + list(d.bottom)
    f = {i: tuple(O.forces.f(i)) for i in ids}
    t = {i: O.forces.t(i)[2] for i in ids}
    v = {i: tuple(O.bodies[i].state.vel) for i in d.free}
    contacts = sum(1 for i in O.interactions if i.isReal) + shear_box.engine('weak').nSeamContacts
    return f, t, v, contacts


def test_a_recut_hands_every_contact_over_with_its_history():
    """One step after a re-cut gives every disk the force and torque of the same step without it: direct
    contacts that became seam pairs, seam pairs that became direct and contacts with the driven layers keep
    their tangential forces; the forces sum to zero and the momentum is unchanged."""
    d = _sheared_box()
    O.step()
    fa, ta, va, na = _state(d)
    d = _sheared_box()  # the same run again (one thread: the same to the last digit)
    wp, bi = shear_box.engine('weak'), shear_box.engine('boundary')
    x = np.array([O.bodies[i].state.pos[0] for i in d.free])
    s = recut.shifts(x, d.xc, wp.period, 0.0)
    momentum = sum((O.bodies[i].state.mass * O.bodies[i].state.vel for i in d.free), utils.Vector3.Zero)
    done = recut.apply(d, wp, bi, s, collider=shear_box.engine('collider'))
    assert len(done['moved']) >= 5 and done['seamToDirect'] >= 2 and done['directToSeam'] >= 2 and done['layerContacts'] >= 1, done
    assert done['layerLost'] == 0
    assert sum((O.bodies[i].state.mass * O.bodies[i].state.vel for i in d.free), utils.Vector3.Zero) == momentum
    O.step()
    fb, tb, vb, nb = _state(d)
    scale = max(math.hypot(*f[:2]) for f in fa.values())
    worst = max(math.hypot(fa[i][0] - fb[i][0], fa[i][1] - fb[i][1]) for i in d.free)
    assert worst < 1e-6 * scale, (worst, scale)
    assert max(abs(ta[i] - tb[i]) for i in d.free) < 1e-6 * scale * 2e-3
    assert max(math.hypot(va[i][0] - vb[i][0], va[i][1] - vb[i][1]) for i in d.free) < 1e-6 * d.velocity
    assert nb == na
    total = sum((utils.Vector3(*fb[i]) for i in fb), utils.Vector3.Zero)
    assert total.norm() < 1e-9 * scale * len(fb)
    # the moved disks are where their images were, and the recorded offsets say by how much
    for i, k in zip(d.free, s):
        assert d.shifted.get(i, 0.0) == pytest.approx(k * wp.period)


def test_small_box_to_strain_ten_keeps_its_material_and_sides(tmp_path):
    """N = 200, I = 1e-2, strain 10 (the pure box loses its material past strain 5 at N = 400)."""
    out = run_box(str(tmp_path), 'strain=10', 'records=100')
    series = read_csv(os.path.join(out, 'series.csv'))
    assert float(series[-1]['strain']) == pytest.approx(10, abs=0.02)
    assert all(int(r['nLost']) == 0 for r in series)
    assert all(r['boundaryStatus'] == 'ok' for r in series)
    assert int(series[-1]['nRecuts']) >= 8
    widths = [float(r['height']) for r in series]
    assert min(widths) > 0.9 * widths[0]  # the box does not thin
    params = json.load(open(os.path.join(out, 'params.json')))
    assert params['status'] == 'ok' and params['nRecuts'] == int(series[-1]['nRecuts'])
    assert abs(params['consolidation']['normalStress'] / 1e5 - 1) < 0.02
    events = read_csv(os.path.join(out, 'events.csv'))
    recuts = [e for e in events if e['event'] == 'recut']
    assert len(recuts) == params['nRecuts'] and all(int(e['nMoved']) == len(e['movedIds'].split()) > 0 for e in recuts)
    # the seam's contacts carry the layer's stress: tilted or not, about one per seam disk, none lost
    assert int(series[-1]['nLostContacts']) == 0
