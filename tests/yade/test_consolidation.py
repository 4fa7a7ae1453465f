"""Consolidation before shear (shear_box.consolidate): a packing at rest is brought to the target normal stress."""
import math

import numpy as np
import pytest
from yade import O, utils

from dem import packing, shear_box


def _loose_box(tmp_path, stretch=1.04):
    """The compacted 200-disk packing with its heights stretched (gaps open, no stress), as a packing of one's own."""
    comp = packing.compact_periodic(200, seed=3, verbose=False)
    p = np.array([tuple(O.cell.wrap(O.bodies[i].state.pos)) for i in comp['ids']])
    r = np.array([O.bodies[i].shape.radius for i in comp['ids']])
    path = tmp_path / 'loose.csv'
    np.savetxt(path, np.column_stack([p[:, 0], p[:, 1] * stretch, r]), delimiter=',', header='x,y,r', comments='')
    loose = packing.load_packing(str(path))
    O.dt = 0.5 * utils.PWaveTimeStep()
    rate = 1e-2 / (2e-3 * math.sqrt(2600 / 1e5))
    return shear_box.build('weakPeriodic', loose['ids'], loose, rate, normal_stress=1e5, coupling='contact'), rate


def test_a_packing_at_rest_is_brought_to_the_target_stress(tmp_path):
    d, rate = _loose_box(tmp_path)
    assert d.normal_stress() < 0.1e5  # at rest: the layers carry almost nothing
    phi0 = shear_box.solid_fraction(d)
    res = shear_box.consolidate(d, 1e5, rate, verbose=False)
    assert res['steps'] > 0 and abs(res['normalStress'] / 1e5 - 1) < 0.02 and res['kineticEnergyRatio'] < 1e-6
    assert res['solidFraction'] > phi0 + 0.01
    assert d.time0 == O.time and d.iter0 == O.iter and d.height0 == pytest.approx(res['height'])
    assert d.shearing and shear_box.engine('newton').damping == 0.0  # the shear's settings are back
    assert shear_box.engine('bottomLayer').velocity == pytest.approx(d.velocity)


def test_consolidation_that_cannot_settle_in_its_bound_stops_with_an_error(tmp_path):
    d, rate = _loose_box(tmp_path)
    with pytest.raises(RuntimeError, match='consolidation did not settle at 1e\\+05 Pa within'):
        shear_box.consolidate(d, 1e5, rate, max_strain=0.002, verbose=False)
    assert d.shearing and shear_box.engine('newton').damping == 0.0


def test_a_set_up_blowing_up_stops_the_consolidation_at_once(tmp_path):
    """Kinetic energy above p x area x thickness for 5 checks in a row (1000 steps): stopped, saying so, long before
    the step bound (an unstable coupling otherwise ran 1.65 million steps before its bound stopped it)."""
    from yade.wrapper import PyRunner
    from dem import runners
    d, rate = _loose_box(tmp_path)

    def kick():  # every free disk thrown at 30 m/s each step: about 5 p x area x thickness of kinetic energy
        for k, i in enumerate(d.free):
            O.bodies[i].state.vel = (30.0 if k % 2 else -30.0, 0, 0)
    O.engines = O.engines + [PyRunner(command=runners.command(kick), iterPeriod=1)]
    start = O.iter
    with pytest.raises(RuntimeError, match='consolidation is unstable: after \\d+ steps'):
        shear_box.consolidate(d, 1e5, rate, verbose=False)
    assert O.iter - start <= 1 + 5 * 200
    assert d.shearing and shear_box.engine('newton').damping == 0.0  # the shear's settings are back
