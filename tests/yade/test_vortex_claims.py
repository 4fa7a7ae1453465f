"""What docs/vortices.md concludes from the committed vortex study (studies/results/vortex-study/), size scan
(studies/results/vortex-scan/) and the shear comparison's localisation (studies/results/localisation/), asserted on
those files with the thresholds the page relies on. The numbers it quotes are spans (dem.docnumbers.vortices),
checked by test_docs_numbers.py."""
import io
import os
import subprocess

import numpy as np
import pandas as pd
import pytest

from conftest import ROOT
from dem.docnumbers import vortices as v


# the vortex study (N = 4000, one seed per setting, at the table's increment)

def test_claim_study_size_is_capped_near_a_third_of_the_box():
    size = v.study_table().correlationSizeOverD
    assert size.notna().all() and len(size) == 6
    assert (size < 0.4 * v.study_box_over_d()).all(), size / v.study_box_over_d()


def test_claim_study_size_does_not_grow_like_I_to_the_minus_half():
    """From I = 1e-2 to 1e-3 d I^(-1/2) grows 3.2-fold; the cell's size falls and the weak box's stays."""
    size = v.study_table().correlationSizeOverD
    cell, weak = size['periodicCell'], size['weakContact']
    assert cell[0.001] < cell[0.01]
    assert 0.8 < weak[0.001] / weak[0.01] < 1.25
    # d I^(-1/2) at the cell's prefactor of I = 1e-2 would be wider than the box at I = 1e-3
    assert v.study_prefactor() * 0.001 ** -0.5 > v.study_box_over_d()


def test_claim_an_earlier_build_gave_a_rising_cell_size_and_moved_the_weak_box_by_several_error_bars():
    old = subprocess.run(['git', 'show', 'f0d6614:studies/results/vortex-study/summary.csv'], capture_output=True,
                         text=True, cwd=ROOT)
    if old.returncode != 0:
        pytest.skip('the earlier build\'s summary.csv is not in this clone\'s history')
    o = pd.read_csv(io.StringIO(old.stdout), comment='#')
    o = o[np.isclose(o.dgamma, v.DGAMMA)].set_index(['setup', 'inertial']).correlationSizeOverD
    cell = o['periodicCell']
    assert cell[0.01] < cell[0.003] < cell[0.001]  # a rise as I falls, where this build's falls
    now = v.study_table()
    moved = (o - now.correlationSizeOverD).abs()
    assert moved.idxmax() == ('weakContact', 0.001)
    assert moved.max() > 3 * now.correlationSizeErr[('weakContact', 0.001)]
    # both builds: near or below L/3, and at I = 1e-3 far below the d I^(-1/2) line through the cell's size at 1e-2
    for size in (o, now.correlationSizeOverD):
        assert (size < 0.4 * v.study_box_over_d()).all()
        line = size[('periodicCell', 0.01)] * (0.001 / 0.01) ** -0.5
        assert (size.xs(0.001, level='inertial') < 0.5 * line).all()


def test_claim_study_strong_swirls_are_few_and_small():
    t = v.study_table()
    assert (1000 * t.perAreaTimesD2 < 2).all()
    weak = t.loc['weakContact'].meanDiameterOverD
    assert (weak < 6).all()
    # circulation cells at the small end of Williams & Rege's 20-600 particles
    assert (v.study_core_disks(weak) < 30).all()
    # the cell's cores are too few for a size
    assert (t.loc['periodicCell'].vortices <= 2).all()


def test_claim_study_weak_box_has_several_times_the_cells_vortices_per_area_at_every_I():
    ratio = v.study_weak_over_cell_per_area()
    assert len(ratio) == 3 and (ratio > 5).all(), ratio


def test_claim_study_fig6b_shows_the_lower_part_of_the_weak_box_nearly_still():
    f = pd.read_csv(os.path.join(ROOT, v.STUDY, 'fig6b-field.csv'))
    h = (f.y - f.y.min()) / (f.y.max() - f.y.min())
    rms = lambda m: np.sqrt(np.mean(f.ux[m] ** 2 + f.uy[m] ** 2))  # noqa: E731
    assert rms(h < 0.25) < 0.1 * rms(h > 0.75)
    assert rms(h < 0.5) < 0.5 * rms(h > 0.5)


def test_claim_weak_box_shears_in_a_narrower_band_than_the_cell_at_N1600_I1e_3():
    weak, cell = v.localisation('weakContact', '1-1.5'), v.localisation('periodicCell', '1-1.5')
    assert weak.runs == cell.runs == 3
    assert weak.width + weak.widthSd < cell.width - cell.widthSd
    late = v.localisation('weakContact', '2-10')
    assert late.width > weak.width + weak.widthSd  # it widens over strain 2-10
    assert late.width < v.localisation('periodicCell', '2-10').width


def test_claim_study_size_rises_with_dgamma_in_some_runs_and_falls_in_others():
    slopes = {}
    for key, g in v.study_summary().groupby(['setup', 'inertial']):
        g = g[g.correlationSizeOverD.notna()]
        assert len(g) >= 4
        slopes[key] = np.polyfit(np.log(g.dgamma), g.correlationSizeOverD, 1)[0]
    assert min(slopes.values()) < 0 < max(slopes.values()), slopes
    assert (v.study_dgamma_spread() < 0.4).all()


def test_the_study_runs_time_is_its_summarys():
    header = open(os.path.join(ROOT, v.STUDY, 'summary.csv')).readline()
    assert 'the runs took %.0f s in all' % v.study_seconds() in header and 'not run' not in header
    assert (v.csv(os.path.join(v.STUDY, 'runs.csv')).status == 'done').all()


# the size scan

def test_claim_scan_correlation_size_follows_the_box_at_about_a_third():
    weak, cell = v.scan_weak(), v.scan_cell()
    assert sorted(weak.index) == [1000, 4000, 16000] and (weak.seeds == 2).all()
    over = weak.correlationSizeOverD / weak.boxOverD
    assert over.between(0.28, 0.38).all(), over
    assert 0.28 < cell.correlationSizeOverD / cell.boxOverD < 0.38
    assert weak.correlationSizeOverD[16000] / weak.correlationSizeOverD[1000] > 3  # the box: fourfold
    # it passes d I^(-1/2) at the smallest box and is several times it at the largest
    scale = weak.inertialScaleOverD
    assert abs(weak.correlationSizeOverD[1000] / scale[1000] - 1) < 0.1
    assert weak.correlationSizeOverD[16000] > 3 * scale[16000]


def test_claim_scan_cell_shears_homogeneously_at_N16000():
    assert 0.9 < v.scan_cell().middleShearOverMean < 1.2


def test_claim_scan_census_diameter_does_not_follow_the_box():
    weak = v.scan_weak()
    d = weak.censusDiameterOverD
    assert d.max() / d.min() < 1.1
    assert (d / weak.inertialScaleOverD).between(0.4, 0.6).all()  # about half of d I^(-1/2)


def test_claim_scan_census_cores_belong_to_the_driven_layers():
    r = v.scan_runs()
    cell = r.vortices['periodicCell-N16000-I0.01-s1']
    for seed in (1, 2):
        assert r.vortices['weakContact-N16000-I0.01-s%d' % seed] > 10 * max(cell, 1)


def test_claim_scan_middle_half_barely_shears_at_N16000():
    r = v.scan_runs()
    big = r[(r.setup == 'weakContact') & (r.nParticles == 16000) & np.isclose(r.inertial, 1e-2)]
    assert len(big) == 2 and (big.middleShearOverMean < 0.1).all()
    small = v.scan_weak().middleShearOverMean[[1000, 4000]]
    assert (small > 0.5).all()


def test_claim_scan_size_does_not_grow_from_I_1e_2_to_3e_3():
    slow, seeds = v.scan_slow(), v.scan_slow_seeds()
    assert slow.seeds == 2 and list(seeds.index) == [1, 2]
    assert slow.correlationSizeOverD < v.scan_weak().correlationSizeOverD[16000]
    assert (seeds.correlationSizeOverD < v.scan_followed()).all()
    assert v.scan_followed() - slow.correlationSizeOverD > 2 * slow.correlationSizeSd
    assert slow.correlationSizeSd == pytest.approx(seeds.correlationSizeOverD.std(ddof=1))


def test_claim_scan_slow_runs_move_with_the_bottom_layer_and_shear_under_the_top():
    for seed in (1, 2):
        p = v.scan_profile(seed)
        low = p[p.yOverH < 0.8].vxOverV
        assert (low < -0.8).all() and low.max() - low.min() < 0.15, (seed, low)
        assert p.vxOverV.iloc[-1] - low.max() > 0.5  # the shear: in the top band
    assert (v.scan_slow_seeds().middleShearOverMean < 0.05).all()


def test_claim_scan_normal_stress_held_and_which_runs_are_degraded():
    r = v.scan_runs()
    assert r.normalStressOverTarget.between(0.9, 1.1).all()
    assert r.status.str.match(r'^(ok|degraded: .+)$').all()
    assert sorted(r.index[r.status.str.startswith('degraded')]) == sorted(v.DEGRADED)
    field_from = {name: v.json_file(os.path.join(v.SCAN, name, 'params.json'))['fieldFrom'] for name in v.DEGRADED}
    for name in v.DEGRADED[:-1]:  # the stress left the target before the fields' window
        assert 'normal stress' in r.status[name] and v.degraded_strain(name) < field_from[name]
    last = v.DEGRADED[-1]  # and one disk lost inside it
    assert 'lost' in r.status[last] and field_from[last] <= v.degraded_strain(last) <= 1.5
    assert v.lost()[0] == 1
    t = v.csv(os.path.join(v.SCAN, 'scan.csv')).set_index(['setup', 'nParticles', 'inertial'])
    assert t.degradedRuns.sum() == len(v.DEGRADED)


def test_claim_scan_compaction_depends_on_the_seed_only():
    states = {}
    for _, steps, phi, name in v.compactions():
        states.setdefault(name[-2:], set()).add((steps, phi))
    assert sorted(states) == ['s1', 's2'] and all(len(s) == 1 for s in states.values())
    assert states['s1'] != states['s2']
    cell = [name for *_, name in v.compactions() if name.startswith('periodicCell')]
    assert cell == ['periodicCell-N16000-I0.01-s1']  # the cell's seed 1 shares the weak box's state


def test_the_scan_runs_are_done_at_one_commit_and_analysed_by_reproduce():
    t = v.scan_runs_table()
    assert (t.status == 'done').all() and len(t) == 9 and len(v.scan_runs()) == 9
    assert len(v.scan_commit()) == 7
    header = open(os.path.join(ROOT, v.SCAN, 'scan.csv')).readline()
    assert 'the runs took %.0f s in all' % t.seconds.sum() in header
    provenance = v.json_file(os.path.join(v.SCAN, 'provenance.json'))
    assert provenance['invocation'].startswith('scripts/reproduce') and not provenance['uncommittedChanges']
