"""A shear run's parameters probably in other units are refused before anything runs (dem.units), unless the user
says they are meant (unitsChecked=0); the committed studies' parameters all pass."""
import glob
import os
import shlex
import time
import types

import numpy as np
import pytest

from conftest import ROOT, run_shear_box_scripts
from dem import catalogue, units

PACKINGS = os.path.join(ROOT, 'studies', 'results', 'packings')


def params(**given):
    """A stand-in for run_shear_box.py's parameters: its defaults for what dem.units reads, and `given`."""
    return types.SimpleNamespace(**dict(dict(packing='', young=1e8, density=2600.0, pressure=1e5, polydispersity=0.3), **given))


def write_packing(path, scale=1.0):
    """A hexagonal lattice of 80 touching disks of radius 1 mm (times `scale`), columns x, y, r."""
    j, i = np.mgrid[0:8, 0:10]
    x, y = (i + 0.5 * (j % 2)).ravel() * 2e-3, j.ravel() * np.sqrt(3) * 1e-3
    with open(path, 'w') as f:
        f.write('# a lattice\nx,y,r\n')
        for row in zip(x, y, np.full(x.size, 1e-3)):
            f.write('%r,%r,%r\n' % tuple(scale * v for v in row))
    return str(path)


def test_the_defaults_and_a_packing_in_metres_pass(tmp_path):
    units.check_shear_parameters(params())
    assert units.check_packing_radii(write_packing(tmp_path / 'm.csv')) == pytest.approx(1e-3)
    units.check_shear_parameters(params(packing=write_packing(tmp_path / 'm.csv')))


@pytest.mark.parametrize('scale', [1e3, 1e6, 1e-3])  # millimetres, micrometres as metres; a micrometre-sized disk
def test_a_packing_in_other_units_is_refused_and_the_override_accepts_it(tmp_path, scale):
    path = write_packing(tmp_path / 'p.csv', scale)
    with pytest.raises(units.UnitsError) as e:
        units.check_shear_parameters(params(packing=path))
    assert isinstance(e.value, ValueError) and (e.value.parameter, e.value.unit) == ('packing', 'm')
    assert e.value.value == pytest.approx(1e-3 * scale) and '\n' not in str(e.value)
    assert units.OVERRIDE in str(e.value) and path in str(e.value)
    units.check_shear_parameters(params(packing=path, unitsChecked=0))


@pytest.mark.parametrize('given, parameter', [
    (dict(pressure=100.0), 'pressure'),           # 100 kPa given as Pa
    (dict(pressure=0.1), 'pressure'),             # 0.1 MPa given as Pa
    (dict(young=100.0), 'pressure'),              # 100 MPa given as Pa: the ratio is 1e3
    (dict(pressure=1e7), 'pressure'),             # soft disks: overlaps of a tenth of a diameter
])
def test_a_pressure_out_of_the_disks_stiffness_band_is_refused_and_the_override_accepts_it(given, parameter):
    with pytest.raises(units.UnitsError) as e:
        units.check_shear_parameters(params(**given))
    assert (e.value.parameter, e.value.unit) == (parameter, 'Pa') and '\n' not in str(e.value)
    assert units.OVERRIDE in str(e.value) and ('pressure=%g' % given.get('pressure', 1e5)) in str(e.value)
    units.check_shear_parameters(params(unitsChecked=0, **given))


def test_the_band_edges_pass():
    lo, hi = units.PRESSURE_OVER_YOUNG_BAND
    for ratio in (lo, 1e-3, hi):
        units.check_pressure(ratio * 1e8, 1e8)
    for r in units.MEAN_RADIUS_BAND:
        units.check_mean_radius(r)


def test_a_file_that_is_no_packing_is_left_to_read_packing(tmp_path):
    """What read_packing refuses with its own message (no file, no column r, a bad radius) passes the units check."""
    (tmp_path / 'cols.csv').write_text('x,y,radius\n0,0,1\n')
    (tmp_path / 'neg.csv').write_text('x,y,r\n0,0,-1\n1,0,1000\n')
    (tmp_path / 'text.csv').write_text('x,y,r\n0,0,big\n')
    for name in ('missing.csv', 'cols.csv', 'neg.csv', 'text.csv'):
        assert units.check_packing_radii(str(tmp_path / name)) is None


def _shear_tables():
    """{runs.table path: [override list per row]} of the committed sweep tables of studies/run_shear_box.py (their
    columns are its parameters), packings mapped to the committed ones."""
    import run_shear_box
    known = set(vars(run_shear_box.read_parameters(['run_shear_box.py', os.devnull]))) - {'description'}
    tables = {}
    for path in sorted(glob.glob(os.path.join(ROOT, 'studies', 'results', '**', 'runs.table'), recursive=True)):
        lines = [shlex.split(line) for line in open(path) if line.strip() and not line.startswith('#')]
        names = lines[0][1:]
        if not set(names) <= known:
            continue  # another script's table (boundary_sweep.py, run_biaxial.py)
        rows = []
        for values in lines[1:]:
            given = dict(zip(names, values[1:]))
            if given.get('packing'):
                given['packing'] = os.path.join(PACKINGS, os.path.basename(given['packing']))
            rows.append(['%s=%s' % kv for kv in given.items()])
        tables[os.path.relpath(path, ROOT)] = rows
    return tables


def test_the_committed_studies_parameters_pass(tmp_path):
    import run_shear_box
    tables = _shear_tables()
    studies = {path.split(os.sep)[2] for path in tables}
    assert {'shear-comparison', 'vortex-study', 'vortex-scan', 'speed-accuracy', 'boundary-stability'} <= studies, tables
    command, quick = catalogue.STUDIES['shear-box'][:2]  # the shear box's full-size and quick runs
    argvs = [args for rows in tables.values() for args in rows] + [[a for a in run if '=' in a] for run in (command, command + quick)]
    assert len(argvs) > 100 and any(a.startswith('packing=') for args in argvs for a in args)
    for args in argvs:
        P = run_shear_box.read_parameters(['run_shear_box.py', str(tmp_path)] + args)
        units.check_shear_parameters(P)


def test_the_shear_command_refuses_units_within_seconds_with_exit_code_2(tmp_path):
    cases = [(['pressure=100'], 'pressure'), (['young=100'], 'young'),
             (['packing=%s' % write_packing(tmp_path / 'mm.csv', 1e3)], 'packing')]
    t0 = time.time()
    runs = run_shear_box_scripts([tmp_path / ('out-%d' % k)] + args for k, (args, _) in enumerate(cases))
    took = time.time() - t0
    for (args, name), r in zip(cases, runs):
        errors = [line for line in r.stderr.splitlines() if line.startswith('shear-box: error:')]
        assert r.returncode == 2 and len(errors) == 1 and name in errors[0], (args, r.returncode, r.stderr[-800:])
        assert 'Traceback' not in r.stdout + r.stderr and 'compacting' not in r.stdout and units.OVERRIDE in errors[0]
    print('three refusals in %.1f s' % took)  # reported, not asserted
