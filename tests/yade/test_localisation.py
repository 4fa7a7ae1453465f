"""The shear band's measures (dem.localisation, whose command line is studies/localisation.py) on known profiles,
and on the committed shear comparison."""
import os
import subprocess

import numpy as np
import pandas as pd
import pytest

from conftest import ROOT
from dem import localisation

Y = np.arange(0.05, 1.0, 0.1)  # the runs' 10 height bins


def test_a_uniform_shear_is_centred_and_as_wide_as_the_layer():
    c, w, peak = localisation.band(pd.Series(2 * Y - 1, index=Y))
    assert c == pytest.approx(0.5) and w == pytest.approx(localisation.UNIFORM_WIDTH) and peak == pytest.approx(1)
    assert localisation.UNIFORM_WIDTH == pytest.approx(0.2582, abs=1e-4)


def test_a_band_against_the_top_is_high_and_narrow():
    v = np.where(Y < 0.6, -1.0, -1.0 + 2 * (Y - 0.6) / 0.35)  # the lower 60 % carried by the bottom layer
    c, w, peak = localisation.band(pd.Series(v, index=Y))
    assert 0.7 < c < 0.85 and w < 0.15 and peak > 2
    c2, w2, _ = localisation.band(pd.Series(-v[::-1], index=Y))  # its mirror image against the bottom
    assert c2 == pytest.approx(1 - c) and w2 == pytest.approx(w)


def test_bad_windows_are_refused(tmp_path):
    for bad in ('2-1', '1', 'a-b', ''):
        with pytest.raises(ValueError):
            localisation.parse_windows(bad)
    r = subprocess.run(['/usr/bin/python3.11', os.path.join(ROOT, 'studies', 'localisation.py'), '--out', str(tmp_path),
                        '--windows', '2-1'], capture_output=True, text=True, timeout=120, stdin=subprocess.DEVNULL)
    assert r.returncode == 2 and 'Traceback' not in r.stderr and not os.listdir(str(tmp_path)), r.stderr


def test_the_committed_localisation_is_what_the_committed_runs_give(tmp_path, drawn):
    committed = os.path.join(ROOT, 'studies', 'results', 'localisation')
    assert localisation.run(localisation.COMPARISON, str(tmp_path)) == 0
    got = pd.read_csv(os.path.join(tmp_path, 'localisation.csv'))
    ref = pd.read_csv(os.path.join(committed, 'localisation.csv'))
    pd.testing.assert_frame_equal(got, ref)
    s = pd.read_csv(os.path.join(committed, 'localisation-summary.csv'), comment='#')
    for _, r in s.iterrows():
        g = ref[(ref.nParticles == r.nParticles) & np.isclose(ref.inertial, r.inertial) & (ref.setup == r.setup)
                & (ref.window == r.window)]
        assert r.runs == len(g) and r.width == pytest.approx(g.width.mean(), rel=1e-5)
    # the figure's width panel of the first window holds each run's width
    ax = drawn['localisation.png'].axes[0]
    shown = np.sort(np.concatenate([ln.get_ydata() for ln in ax.get_lines() if ln.get_linestyle() == 'None']))
    first = ref[ref.window == ref.window.iloc[0]].width.dropna()
    assert np.allclose(shown, np.sort(first.values))


def test_claim_the_weak_boxs_early_band_is_narrow_and_not_always_at_one_height():
    """docs/shear-box.md's 'Where the shear concentrates', N = 1600, I = 1e-3, over strain 1-1.5: the weak box
    shears in one band narrower than the cell's nearly uniform shear, centred high in two seeds and low in the third;
    the walls shear at both driven layers (wider, with a high peak); over strain 2-10 the band widens."""
    res = os.path.join(ROOT, 'studies', 'results', 'localisation')
    summary = pd.read_csv(os.path.join(res, 'localisation-summary.csv'), comment='#').set_index(
        ['nParticles', 'inertial', 'setup', 'window'])
    per = pd.read_csv(os.path.join(res, 'localisation.csv'), comment='#')
    weak, cell, walls = (summary.loc[(1600, 0.001, setup, '1-1.5')] for setup in ('weakContact', 'periodicCell', 'walls'))
    assert weak.runs == 3 and cell.runs == 3 and walls.runs == 3
    assert weak.width < cell.width - 2 * weak.widthSd  # a band, narrower than the cell's shear
    assert abs(cell.width - localisation.UNIFORM_WIDTH) < 0.05  # the cell's is spread over the height
    seeds = per[(per.nParticles == 1600) & (per.inertial == 0.001) & (per.setup == 'weakContact')
                & (per.window == '1-1.5')].sort_values('seed')
    assert (seeds.centroid.iloc[:2] > 0.6).all() and seeds.centroid.iloc[2] < 0.45  # not always at the same height
    for seed in (1, 2):  # where the band is high, the lowest third of the layer moves with the bottom driven layer
        p = pd.read_csv(os.path.join(ROOT, 'studies', 'results', 'shear-comparison', 'N1600-I0.001', 'weakContact-s%d' % seed,
                                     'profile-means.csv'), comment='#')
        early = p[(p.strainBin >= 10) & (p.strainBin < 15)].groupby('yOverH').vxOverV.mean()  # strain 1-1.5
        assert (early[early.index < 1 / 3] < -0.95).all(), seed
    assert walls.width > cell.width and walls.peakOverMean > 3  # shears at both driven layers
    steady = summary.loc[(1600, 0.001, 'weakContact', '2-10')]
    assert steady.width > weak.width  # the band widens
