"""The comparison's run-folder readers: a folder that keeps only the averaged velocity profiles gives the
window values of the per-frame files (no YADE needed)."""
import json
import os
import shutil

import numpy as np
import pandas as pd
import pytest

from dem import comparison


def _run(folder, setup, rng, frames=400, strain=1.0):
    """A weak-box-like run folder with per-frame profile.csv and sides.csv at strains off the averaging grid."""
    os.makedirs(folder)
    g = np.sort(rng.uniform(0, strain, frames))
    g[-1] = strain  # a frame at the run's end
    series = pd.DataFrame(dict(strain=g, stressRatio=0.3 + 0.01 * rng.standard_normal(frames), normalStress=1e5,
                               dilatancy=0.01, solidFraction=0.8, nLost=0, mismatchOverV=0.1, sideDifferenceOverV=0.0))
    series.to_csv(os.path.join(folder, 'series.csv'), index=False)
    y = (np.arange(10) + 0.5) / 10
    prof = pd.DataFrame([dict(iter=k, strain=s, bin=b, yOverH=y[b], vxOverV=(2 * y[b] - 1) * (1 + 0.2 * rng.standard_normal()))
                         for k, s in enumerate(g) for b in range(10)])
    prof.loc[rng.uniform(size=len(prof)) < 0.05, 'vxOverV'] = np.nan  # empty bins in some frames
    prof.to_csv(os.path.join(folder, 'profile.csv'), index=False)
    sides = pd.DataFrame([dict(iter=k, strain=s, bin=b, yOverH=y[b], vLeftOverV=rng.standard_normal(),
                               vRightOverV=rng.standard_normal(), nLeft=3, nRight=3) for k, s in enumerate(g) for b in range(10)])
    sides.loc[rng.uniform(size=len(sides)) < 0.05, 'vLeftOverV'] = np.nan
    sides.to_csv(os.path.join(folder, 'sides.csv'), index=False)
    json.dump(dict(setup=setup, variant=setup, nParticles=400, cpuSecondsPerStrain=1.0), open(os.path.join(folder, 'params.json'), 'w'))
    return folder


def test_averaged_profiles_give_the_per_frame_window_values(tmp_path):
    rng = np.random.default_rng(3)
    full = [_run(str(tmp_path / 'full' / name), setup, rng) for name, setup in
            (('cell-1', 'periodicCell'), ('cell-2', 'periodicCell'), ('weak-1', 'weakContact'), ('weak-2', 'weakContact'))]
    bare = []
    for run in full:
        assert sorted(os.path.basename(p) for p in comparison.keep_means(run)) == ['profile-means.csv', 'sides-means.csv']
        assert comparison.keep_means(run) == []  # up to date: not rewritten
        copy = run.replace(os.sep + 'full' + os.sep, os.sep + 'bare' + os.sep)
        shutil.copytree(run, copy)
        os.remove(os.path.join(copy, 'profile.csv'))
        os.remove(os.path.join(copy, 'sides.csv'))
        bare.append(copy)
    for lo, hi in ((0.2, 0.6), (0.3, 0.9)):  # the last frame lies beyond these windows' ends
        a = comparison.compare(full, lo, hi)[0].set_index(['quantity', 'setup'])
        b = comparison.compare(bare, lo, hi)[0].set_index(['quantity', 'setup'])
        for q in ('shearRateRatio', 'sideMismatchOverV', 'stressRatio'):
            for s in (('periodicCell', 'weakContact') if q != 'sideMismatchOverV' else ('weakContact',)):
                assert b.loc[(q, s), 'mean'] == pytest.approx(a.loc[(q, s), 'mean'], rel=1e-6), (q, s, lo, hi)
                assert np.isfinite(a.loc[(q, s), 'mean'])
    with pytest.raises(ValueError, match='averaged over strain intervals'):
        comparison.compare(bare, 0.25, 0.6)  # off the averaging grid: refused, not approximated


def test_a_run_without_profile_is_named_and_its_shear_rate_not_counted(tmp_path):
    rng = np.random.default_rng(4)
    runs = [_run(str(tmp_path / name), setup, rng) for name, setup in (('cell-1', 'periodicCell'), ('weak-1', 'weakContact'))]
    os.remove(os.path.join(runs[1], 'profile.csv'))
    table, info, _ = comparison.compare(runs, 0.2, 0.6)
    t = table.set_index(['quantity', 'setup'])
    assert ('shearRateRatio', 'weakContact') not in t.index and np.isfinite(t.loc[('shearRateRatio', 'periodicCell'), 'mean'])
    text = comparison.text_table(table, info, 0.2, 0.6)
    assert 'no velocity profile' in text and 'weak-1' in text
