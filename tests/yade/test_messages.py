"""Messages that say what is wrong: a parameter given without a value (dem.cli.apply_overrides), a degraded run's
largest count of disks lost (dem.health), and scripts/vortices' --diameter and --cell out of the field's scale."""
import os
import subprocess
import types

import numpy as np
import pandas as pd
import pytest

from conftest import ROOT
from dem import cli, health


def table():
    return types.SimpleNamespace(strain=1.0, records=100, setup='weakPeriodic', packing='', vertical=1)


@pytest.mark.parametrize('arg', ['strain', 'strain=', 'strain= ', 'records=', 'vertical', 'setup', 'packing'])
def test_a_known_parameter_without_a_value_says_it_needs_one(arg):
    key = arg.split('=')[0]
    with pytest.raises(ValueError) as e:
        cli.apply_overrides(table(), [arg])
    assert e.value.args[0].startswith(key) and '%s=VALUE' % key in str(e.value) and 'unknown' not in str(e.value)


def test_an_empty_string_is_a_string_parameters_value_and_unknown_keys_stay_unknown():
    t = table()
    cli.apply_overrides(t, ['packing=', 'setup=walls', 'strain=2'])
    assert (t.packing, t.setup, t.strain) == ('', 'walls', 2.0)
    for arg in ('colour', 'colour=red', '=1'):
        with pytest.raises(ValueError, match='unknown parameter'):
            cli.apply_overrides(table(), [arg])


def test_a_degraded_run_reports_the_largest_count_lost():
    said = []
    h = health.RunHealth(400, warn=said.append)
    for strain, lost in ((0.5, 0), (1.0, 1), (1.1, 2), (1.2, 1), (1.3, 0)):  # rises 1 then 2, then comes back
        h.check(dict(strain=strain, normalStress=1e5, nLost=lost))
    reason = h.summary()['statusReason']
    assert h.status == 'degraded' and len(said) == 1  # warned once, when first seen
    assert 'strain 1:' in reason and '2 of 400' in reason and '1 of 400' not in reason and '1.1' in reason, reason
    one = health.RunHealth(400, warn=said.append)
    one.check(dict(strain=1.0, normalStress=1e5, nLost=1))
    assert '1 of 400' in one.summary()['statusReason']


def test_a_run_health_pickled_before_the_largest_count_was_kept_still_reports_it():
    import pickle
    h = health.RunHealth(400)  # warn=print, as a Recorder's checkpoint pickles it
    h.check(dict(strain=1.0, normalStress=1e5, nLost=1))
    del h._lost_most  # as older code pickled it
    h = pickle.loads(pickle.dumps(h))
    h.check(dict(strain=1.5, normalStress=1e5, nLost=3))
    assert '3 of 400' in h.summary()['statusReason']


def _field(path, extent=0.04, n=400, line=False):
    rng = np.random.default_rng(3)
    x, y = rng.uniform(0, extent, n), (np.full(n, 0.01) if line else rng.uniform(0, 0.75 * extent, n))
    pd.DataFrame(dict(x=x, y=y, ux=rng.normal(size=n), uy=rng.normal(size=n))).to_csv(path, index=False)
    return str(path), float(min(np.ptp(x), np.ptp(y)))


def _vortices(*args):
    return subprocess.Popen([os.path.join(ROOT, 'scripts', 'vortices')] + [str(a) for a in args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, stdin=subprocess.DEVNULL)


def test_vortices_refuses_a_diameter_or_cell_out_of_the_fields_scale(tmp_path):
    path, extent = _field(tmp_path / 'field.csv')
    cases = [('--diameter', v) for v in ('1', '0', '-0.001', 'nan', 'inf', repr(extent), repr(2 * extent))] + \
            [('--cell', v) for v in ('1', '0', '-1', repr(2 * extent))]
    procs = [_vortices(path, option, value) for option, value in cases]
    for (option, value), p in zip(cases, procs):
        out, err = p.communicate(timeout=120)
        errors = [line for line in err.splitlines() if line.startswith('vortices: error:')]
        assert p.returncode == 2 and out == '' and len(errors) == 1 and option in errors[0], (option, value, err)
        assert 'Traceback' not in err and 'too small' not in err and err.splitlines()[-1] == errors[0]
    ok = _vortices(path, '--diameter', repr(0.05 * extent), '--cell', repr(1.9 * extent))
    out, err = ok.communicate(timeout=120)
    assert ok.returncode == 0 and out.startswith('x,y,diameter'), err


def test_vortices_refuses_a_field_with_no_extent(tmp_path):
    path, _ = _field(tmp_path / 'line.csv', line=True)
    for args in ([], ['--diameter', '0.001']):
        p = _vortices(path, *args)
        out, err = p.communicate(timeout=120)
        assert p.returncode == 2 and out == '' and 'Traceback' not in err
        assert len([line for line in err.splitlines() if line.startswith('vortices: error:')]) == 1, err


def test_the_census_names_a_cell_too_large_for_the_field():
    from dem import vortices
    rng = np.random.default_rng(1)
    x, y = rng.uniform(0, 0.04, 200), rng.uniform(0, 0.04, 200)
    with pytest.raises(ValueError, match='cell'):
        vortices.census(x, y, rng.normal(size=200), rng.normal(size=200), diameter=1e-3, cell=1.0)
