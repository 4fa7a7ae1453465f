"""What docs/boundary-pressure.md concludes from the biaxial study (studies/results/biaxial/) and from the platen
designs (studies/benchmarks/biaxial-platens-2026-12-21.txt), asserted on the committed data. The numbers the page
prints are spans written by dem.docnumbers.boundary_pressure; these tests check what the sentences around them claim."""
import numpy as np
import pytest

from dem.docnumbers import boundary_pressure as bp

SETUPS = ['membrane', 'walls']


# ---------------------------------------------------------------- the biaxial study: membrane against rigid walls
def test_biaxial_summary_is_the_mean_of_its_runs():
    head, s, runs = bp.biaxial_header(), bp.summary(), bp.runs()
    seeds = [int(x) for x in head['seeds'].split(',')]
    assert list(s.index) == SETUPS and (s.nRuns == len(seeds)).all()
    for setup in SETUPS:
        r = runs[runs.setup == setup]
        assert sorted(r.seed) == seeds and (r.nParticles == int(head['N'])).all(), setup
        for col in ('peakFriction', 'strainAtPeak', 'residualFriction', 'finalVolumetricStrain', 'localisation',
                    'sideStraightness', 'escapedDisks'):
            assert s.loc[setup, col] == pytest.approx(r[col].mean(), rel=1e-9), (setup, col)
            assert s.loc[setup, col + 'Err'] == pytest.approx(r[col].std(ddof=1) / np.sqrt(len(r)), rel=1e-9, abs=1e-15)


def _paired(column):
    """The membrane's and the walls' values of `column`, seed by seed (the same packing)."""
    r = bp.runs()
    m, w = (r[r.setup == setup].set_index('seed')[column].sort_index() for setup in SETUPS)
    assert list(m.index) == list(w.index)
    return m, w


def test_claim_membrane_side_roughness_is_more_than_three_times_the_walls():
    s = bp.summary()
    assert s.loc['membrane', 'sideStraightness'] > 3 * s.loc['walls', 'sideStraightness']


def test_claim_membrane_localisation_index_is_higher_than_the_walls():
    s = bp.summary()
    m, w = s.loc['membrane'], s.loc['walls']
    assert m.localisation - m.localisationErr > w.localisation + w.localisationErr  # apart by more than the errors


def test_claim_membrane_peaks_earlier_in_axial_strain():
    s = bp.summary()
    assert s.loc['membrane', 'strainAtPeak'] < s.loc['walls', 'strainAtPeak']
    m, w = _paired('strainAtPeak')
    assert (m < w).all()  # on every packing


def test_claim_membrane_peak_and_residual_are_slightly_above_the_walls_within_5pc():
    for column in ('peakFriction', 'residualFriction'):
        assert 0 < bp.above_walls(column) < 5, column


def test_claim_membrane_sample_dilates_less_than_between_walls():
    s = bp.summary()
    assert (s.finalVolumetricStrain < 0).all()  # both dilate
    assert s.loc['membrane', 'finalVolumetricStrain'] > s.loc['walls', 'finalVolumetricStrain']
    m, w = _paired('finalVolumetricStrain')
    assert (m > w).all()


def test_claim_a_few_disks_leave_the_membrane_in_every_run_and_none_the_walls():
    m, w = _paired('escapedDisks')
    n = int(bp.biaxial_header()['N'])
    assert (m >= 1).all() and (m < 0.02 * n).all()  # a few, out of N
    assert (w == 0).all()


# ---------------------------------------------------------------- the platen designs
def _designs():
    t = bp.platens()
    return {d: t[t.design == d] for d in ('corners', 'drivenLayers', 'gluedDisks')}


def test_platen_table_has_every_design_on_the_seeds_of_its_header():
    head = bp.platens_header()
    assert 'work tree modified' not in head['line']
    lo, hi = (int(x) for x in head['seeds'].split('-'))
    t = bp.platens()
    assert set(t.design) == set(_designs())
    for design, rows in _designs().items():
        assert sorted(rows.seed) == list(range(lo, hi + 1)), design


def test_claim_corner_split_keeps_axial_and_lateral_stress_within_5pc_of_sigma3():
    corners = _designs()['corners']
    for column in ('axialLW', 'lateralLWLoaded'):
        assert (abs(corners[column] - 1) < 0.05).all(), column


def test_claim_driven_layer_split_touches_fewer_end_disks_and_adds_over_15pc_to_the_axial_stress():
    """Splitting by contact with flat platens: fewer end disks touch than the corner split's, and the membrane that
    then presses on the ends adds more than 15 % of sigma3 to the axial stress in every seed, far beyond the corner
    split's spread (studies/dem/biaxial.py's docstring quotes the same table)."""
    d = _designs()
    driven, corners = d['drivenLayers'], d['corners']
    assert driven.endTouching.max() < corners.endTouching.min() and driven.endTouching.max() < 0.5
    assert driven.axialLW.min() > 1.15 and driven.axialLW.min() > corners.axialLW.max() + 0.1


def test_claim_glued_disk_platens_raise_the_lateral_stress_over_15pc_above_sigma3():
    """Platens of glued end disks restrain the ends laterally: once loaded (from a third of the final axial strain
    on) the contacts' lateral stress is more than 15 % above sigma3 in every seed, far beyond the flat platens'
    (studies/dem/biaxial.py's docstring quotes the same table)."""
    d = _designs()
    glued, corners = d['gluedDisks'], d['corners']
    assert glued.lateralLWLoaded.min() > 1.15 and glued.lateralLWLoaded.min() > corners.lateralLWLoaded.max() + 0.1
