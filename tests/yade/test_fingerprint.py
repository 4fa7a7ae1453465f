"""Behavioural fingerprints (dem.fingerprint): what they keep of a table, what counts as a difference, and that a
quick run repeats its fingerprint while a change of what it computes moves it."""
import os
import subprocess

import numpy as np
import pandas as pd
import pytest

from dem import reproduction as reproduce
from dem import fingerprint


def _table(seed=1, n=50):
    rng = np.random.default_rng(seed)
    return pd.DataFrame(dict(strain=np.linspace(0, 1, n), stressRatio=0.3 + 0.01 * rng.standard_normal(n),
                             status=['ok'] * (n - 1) + ['degraded'], seconds=rng.uniform(1, 2, n),
                             cpuSeconds=rng.uniform(1, 2, n), nLost=np.zeros(n, int), done=[True] * n))


def test_a_fingerprint_keeps_the_physics_and_leaves_the_clock_out():
    p = fingerprint.table_print(_table())
    assert p['rows'] == 50 and set(p['columns']) == {'strain', 'stressRatio', 'status', 'nLost', 'done'}
    assert p['columns']['strain'] == dict(n=50, mean=0.5, std=pytest.approx(0.2945, abs=1e-4), min=0.0, max=1.0)
    assert p['columns']['status']['distinct'] == 2 and len(p['columns']['status']['hash']) == 16
    other = _table()
    other['seconds'] *= 3  # another machine's timings: the same fingerprint
    assert fingerprint.table_print(other) == p
    tidy = pd.DataFrame(dict(quantity=['stressRatio', 'cpuSecondsPerStrain'], mean=[0.3, 1.2]))
    faster = tidy.assign(mean=[0.3, 0.6])  # the same physics on a faster machine
    assert fingerprint.table_print(faster) == fingerprint.table_print(tidy)
    assert fingerprint.table_print(tidy)['rows'] == 1


def test_differences_name_the_first_table_and_quantity_that_moved():
    base = dict(tables={'series.csv': fingerprint.table_print(_table()), 'b.csv': fingerprint.table_print(_table(2))})
    assert fingerprint.differences(base, base) == []
    blown = dict(tables={'s.csv': fingerprint.table_print(pd.DataFrame(dict(ke=[1.0, float('inf')])))})
    assert fingerprint.differences(blown, blown) == []  # a run that blew up records inf, the same each time
    t = _table()
    t.loc[3, 'stressRatio'] *= 1 + 1e-9  # below the tolerance
    near = dict(base, tables=dict(base['tables'], **{'series.csv': fingerprint.table_print(t)}))
    assert fingerprint.differences(base, near) == []
    t.loc[3, 'stressRatio'] += 1e-3  # a behaviour change
    moved = dict(base, tables=dict(base['tables'], **{'series.csv': fingerprint.table_print(t)}))
    diff = fingerprint.differences(base, moved)
    assert len(diff) == 1 and diff[0].startswith('series.csv: column stressRatio: mean ')
    t = _table()
    t.loc[0, 'status'] = 'failed'
    assert 'its text values differ' in fingerprint.differences(base, dict(tables=dict(base['tables'], **{
        'series.csv': fingerprint.table_print(t)})))[0]
    short = dict(tables={'series.csv': fingerprint.table_print(_table(n=40))})
    diff = fingerprint.differences(base, short)
    assert diff[0] == 'b.csv: not written by the quick run' and diff[1] == 'series.csv: 40 rows, committed 50'
    extra = _table().assign(newColumn=1.0)
    assert fingerprint.differences(base, dict(tables=dict(base['tables'], **{'series.csv': fingerprint.table_print(extra)}))) \
        == ['series.csv: column newColumn is new']


def test_the_tables_of_a_folder_are_its_listed_csv_outputs(tmp_path):
    for rel in ('summary.csv', 'N400-I0.01/window-2/comparison.txt', 'N400-I0.01/a.csv', 'other.csv'):
        os.makedirs(os.path.dirname(str(tmp_path / rel)), exist_ok=True)
        (tmp_path / rel).write_text('x\n1\n')
    assert fingerprint.tables_of(str(tmp_path), ['summary.csv', 'N*-I*/*.csv', 'N*-I*/window-*/comparison.txt']) == \
        ['N400-I0.01/a.csv', 'summary.csv']


def test_a_quick_shear_run_repeats_its_fingerprint_and_a_changed_friction_moves_it(tmp_path):
    """The shear box's quick run, from two empty folders, gives the committed fingerprint; the same run with another
    friction (what a change of the box's code does to it) differs in its series."""
    committed = fingerprint.load(os.path.join(reproduce.RESULTS, 'shear-box', fingerprint.FILE))
    outputs = reproduce.STUDIES['shear-box'][3]
    cmd = reproduce.command('shear-box', 'OUT', True)
    prints = []
    for name, extra in (('a', []), ('b', []), ('friction', ['friction=0.3'])):
        out = str(tmp_path / name)
        r = subprocess.run([c.replace('OUT', out) for c in cmd] + extra, capture_output=True, text=True, timeout=600,
                           stdin=subprocess.DEVNULL, env=dict(os.environ, OMP_NUM_THREADS='1'))
        assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
        prints.append(fingerprint.study_print(out, outputs))
    assert fingerprint.differences(prints[0], prints[1]) == []
    assert fingerprint.differences(committed, prints[0]) == []
    moved = fingerprint.differences(committed, prints[2])
    assert moved and moved[0].startswith('series.csv: column ')
