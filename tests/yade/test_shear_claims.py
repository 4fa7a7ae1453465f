"""What docs/shear-box.md's comparison says, checked on the committed results (studies/results/shear-comparison/,
studies/results/shear-box/): each test is one claim the page's prose makes, with the threshold it relies on. The
numbers themselves are spans written by dem.docnumbers.shear_box (test_docs_numbers checks them)."""
import pytest

from dem.docnumbers import shear_box as sb

COMBOS = [(n, i) for n in (400, 1600) for i in (0.01, 0.001)]


def test_claim_every_compacted_setup_has_three_runs():
    t = sb.summary()
    assert (t[t.packing.isna()].runs == 3).all()
    for n, i in COMBOS:
        for setup in ('periodicCell', 'walls', 'weakVelocity', 'weakContact'):
            assert len(sb.runs(n, i, setup)) == 3, (n, i, setup)


def test_claim_weak_box_within_3pc_of_the_cells_stress_ratio_and_1pc_of_its_solid_fraction():
    """'With the re-cut the weak box goes to any strain': over strain 2-10, at both N and both I."""
    for n, i in COMBOS:
        assert abs(sb.row(n, i, 'stressRatio').diffToCellPercent) < 3, (n, i)
        assert abs(sb.row(n, i, 'solidFraction').diffToCellPercent) < 1, (n, i)


def test_claim_weak_box_with_contacts_loses_no_disk_finds_its_sides_and_reaches_strain_10():
    for n, i in COMBOS:
        for quantity in ('nLost', 'maxLost', 'failedIdentifications'):
            assert sb.row(n, i, quantity)['mean'] == 0, (n, i, quantity)
        assert all(p['strainReached'] >= 10 for p in sb.runs(n, i, 'weakContact').values())
    # none degraded at I = 1e-2 (its 6 boxes) nor at N = 1600, I = 1e-3
    assert all(p['status'] == 'ok' for p in sb.contact_boxes())
    assert len(sb.contact_boxes()) == 6
    assert sb.row(1600, 0.001, 'degraded')['mean'] == 0
    assert all(p['nRecuts'] > 0 for p in sb.contact_boxes())


def test_claim_one_slow_weak_box_dipped_below_80_kPa_and_came_back():
    slow = {p['seed']: p for p in sb.runs(400, 0.001, 'weakContact').values()}
    assert sorted(s for s, p in slow.items() if p['status'] != 'ok') == [3] and slow[3]['status'] == 'degraded'
    seed, strain, stress = sb.degraded_dip()
    assert seed == 3 and stress < 0.8e5  # more than 20 % below the target 100 kPa
    series = sb.series('N400-I0.001/weakContact-s3')
    steady = series[(series.strain >= 2) & (series.strain <= 10)].normalStress.mean()
    assert abs(steady / 1e5 - 1) < 0.05  # near the target over the window
    after = series[(series.strain > strain) & (series.strain <= strain + 0.3)].normalStress.mean()
    assert after > 0.95e5  # 'came back': in the 0.3 of strain that follow


def test_claim_dilatancy_above_the_cells_at_N400_and_falling_with_N():
    for i in (0.01, 0.001):
        assert sb.row(400, i, 'dilatancy').diffToCellPercent > 0
        assert sb.row(1600, i, 'dilatancy').diffToCellPercent < sb.row(400, i, 'dilatancy').diffToCellPercent
    # 'as at I = 1e-2': the two N = 400 excesses agree within their errors
    a, b = sb.row(400, 0.01, 'dilatancy'), sb.row(400, 0.001, 'dilatancy')
    assert abs(a.diffToCellPercent - b.diffToCellPercent) < a.diffStderrPercent + b.diffStderrPercent


def test_claim_centre_shears_faster_than_in_the_cell_by_about_the_dilatancys_excess():
    assert all(sb.row(n, i, 'shearRateRatio').diffToCellPercent > 0 for n, i in ((400, 0.01), (400, 0.001), (1600, 0.01)))
    for i in (0.01, 0.001):  # 'by about as much' as the dilatancy: within twice the standard errors
        a, b = sb.row(400, i, 'shearRateRatio'), sb.row(400, i, 'dilatancy')
        assert abs(a.diffToCellPercent - b.diffToCellPercent) < 2 * (a.diffStderrPercent + b.diffStderrPercent)


def test_claim_the_never_recut_box_loses_its_disks_and_stops_before_strain_10():
    for i in (0.01, 0.001):
        never = sb.runs(400, i, 'weakContactNoRecut').values()
        assert len(never) == 3
        assert all(p['status'] == 'failed' and 'more than 1 %' in p['failure'] and p['strainReached'] < 10 for p in never)
    # over strain 0.2-0.6: below the cell at both I, where the re-cut box is above at 1e-2 and below at 1e-3
    never2, never3, recut2, recut3 = (sb.row(400, i, 'stressRatio', setup, 0.2).diffToCellPercent
                                      for setup in ('weakContactNoRecut', 'weakContact') for i in (0.01, 0.001))
    assert never2 < 0 and never3 < 0 and recut2 > 0 and recut3 < 0


def test_claim_the_papers_velocity_coupling_broke_down_in_every_box():
    every = [p for n, i in COMBOS for p in sb.runs(n, i, 'weakVelocity').values()]
    assert len(every) == 12
    assert all(p['status'] == 'failed' and 'more than 1 %' in p['failure'] and p['strainReached'] < 2 for p in every)
    # far below the cell's stress ratio in the transient
    assert all(sb.row(n, i, 'stressRatio', 'weakVelocity', 0.2).diffToCellPercent < -40 for n, i in COMBOS)


def test_claim_walls_are_far_above_the_cell_and_shear_little_at_the_centre():
    for n, i in COMBOS:
        for window in (0.2, 2):
            assert sb.row(n, i, 'stressRatio', 'walls', window).diffToCellPercent > 50, (n, i, window)
        assert sb.row(n, i, 'shearRateRatio', 'walls')['mean'] < 0.5, (n, i)


def test_claim_the_servo_holds_the_normal_stress_and_the_boxes_fluctuate_more_than_the_cell():
    assert sb.normal_stress_off('periodicCell') <= 0.1 and sb.normal_stress_off('weakContact') < 2
    assert sb.normal_stress_off('weakContact', 1600) < 0  # 'low'
    for n in (400, 1600):
        assert sb.normal_stress_sd(n, 'weakContact') > sb.normal_stress_sd(n, 'periodicCell')
        assert sb.normal_stress_sd(n, 'walls') > sb.normal_stress_sd(n, 'periodicCell')
    for setup in ('weakContact', 'walls'):  # 'it grows with N in the boxes'
        assert sb.normal_stress_sd(1600, setup) > sb.normal_stress_sd(400, setup)


def test_claim_the_slow_runs_take_ten_times_the_steps():
    for n in (400, 1600):
        steps = [sb.run('%s/weakContact-s1' % sb.combo(n, i))['steps'] for i in (0.01, 0.001)]
        assert round(steps[1] / steps[0]) == 10


def test_claim_run_times_and_the_crowded_runs_cost_more_cpu():
    velocity, others = sb.slow_runs()
    assert len(velocity) == 3 and len(others) == 9
    assert (others.groupby(others.name.str.split('-').str[0]).size() == 3).all()
    assert (velocity.status == 'failed').all() and (others.status == 'done').all()
    cpu = sb.cpu_seconds(1600, 0.001, others.name)
    assert max(cpu) <= others.seconds.max()  # CPU within the wall time
    small = sb.runs_csv(400, 0.001)
    assert sum(sb.cpu_seconds(400, 0.001, small.name)) <= small.seconds.sum()
    crowded = sb.cpu_seconds(1600, 0.001, ['walls-s2', 'walls-s3', 'weakContact-s3'])
    alone = sb.cpu_seconds(1600, 0.001, ['walls-s1', 'weakContact-s1', 'weakContact-s2'])
    assert min(crowded[:2]) > alone[0] and crowded[2] > max(alone[1:])


def test_claim_packings_at_rest_reach_strain_10_and_only_the_bidisperse_box_lost_a_disk():
    params = sb.packing_runs()
    walls = params['bidisperse-walls']
    assert walls['status'] == 'failed' and 'more than 1 %' in walls['failure']
    lossy = params['bidisperse-weakContact']
    assert lossy['status'] == 'degraded' and lossy['strainReached'] >= 10 and sb.lost_disk()[1] == 1
    assert all(p['status'] == 'ok' and p['strainReached'] >= 10 for name, p in params.items()
               if name not in ('bidisperse-walls', 'bidisperse-weakContact'))
    signs = {(p, q): sb.row(None, None, q, packing=p).diffToCellPercent
             for p in ('gravity-settled', 'bidisperse') for q in ('stressRatio', 'solidFraction')}
    assert [k for k, v in signs.items() if v > 0] == [('bidisperse', 'stressRatio')]  # above; the other three below


def test_claim_the_main_jobs_box_has_no_vortex_in_its_last_frame():
    series = sb.csv(sb.BOX + '/series.csv')
    assert series.nVortices.iloc[-1] == 0 and series.strain.iloc[-1] == pytest.approx(0.6, abs=1e-3)
