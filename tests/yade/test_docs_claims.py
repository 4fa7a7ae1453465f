"""What docs/weak-periodic.md, docs/identifier.md and docs/benchmarks.md conclude from their numbers, checked on
the committed results and timing tables (the numbers themselves are spans the pipeline writes, dem.docnumbers:
test_docs_numbers.py regenerates them). Each test is named for the claim and holds the threshold the prose relies on."""
import glob
import os

import pandas as pd

from conftest import ROOT
from dem.docnumbers import benchmarks as bench
from dem.docnumbers import weak_periodic as wp

P0 = 1e5  # the width-drift runs' confining pressure [Pa], an input
STEPS_PER_FIXED_PERIOD = 100  # the identifier's default period in the benchmarks, an input


def pc(x):
    return float(x)


# docs/weak-periodic.md

def test_claim_no_seam_contact_is_lost_in_any_run_of_the_comparison():
    series = glob.glob(os.path.join(ROOT, 'studies', 'results', 'shear-comparison', '**', 'series.csv'), recursive=True)
    lost = [pd.read_csv(f, comment='#') for f in series]
    lost = [t.nLostContacts.max() for t in lost if 'nLostContacts' in t]
    assert len(lost) >= 40 and max(lost) == 0


def test_claim_max_stiffness_is_below_every_measured_stability_limit():
    t = pd.read_csv(os.path.join(ROOT, wp.STABILITY), comment='#')
    assert sorted(set(zip(t.nPerSide, t.seed))) == [(n, s) for n in (5, 20, 60) for s in (1, 2)]
    assert (t.groupby(['nPerSide', 'seed']).size() == 9).all()
    largest = wp.largest_stable()
    assert largest.min() > 0.25 > 0.05  # maxStiffness and the default
    # stable up to the largest stable stiffness, unstable above it: one threshold per column pair
    for (n, seed), s in largest.items():
        rows = t[(t.nPerSide == n) & (t.seed == seed)]
        assert (rows.stable == (rows.stiffness <= s)).all()


def test_claim_the_gershgorin_warning_bound_is_conservative():
    t = pd.read_csv(os.path.join(ROOT, wp.STABILITY), comment='#')
    assert t[t.gershgorinBound <= 2].stable.all()  # no unstable run below the warning
    assert (t[t.stable == 1].gershgorinBound > 2).any()  # and stable runs above it


def test_claim_the_velocity_only_box_cannot_be_consolidated():
    none = wp.drift(0.0)
    assert list(none.outcome) == ['not consolidated']
    log = wp.unsettled()
    assert float(log['stress']) == none.normalStress.iloc[0]
    assert abs(float(log['stress']) / P0 - 1) > 0.02  # not within the 2 % the consolidation needs
    assert float(log['kinetic']) > float(log['needed'])


def test_claim_a_soft_position_spring_holds_the_width_within_1pc_to_strain_0_3_then_the_layer_unjams():
    soft = wp.drift(0.001)
    assert len(soft) == 4 and (soft.outcome == 'completed').all()
    w = dict(zip(soft.strain.round(2), soft.widthChangePercent.abs()))
    assert w[0.15] < 1 and w[0.3] < 1 and w[0.45] > 1
    assert (soft[soft.strain < 0.5].normalStress > P0).all()  # dilatancy stress above p0 at constant volume
    assert soft.normalStress.iloc[-1] < 0.01 * P0  # by the end it has fallen to almost nothing


def test_claim_a_stiffer_position_spring_lets_the_width_grow_faster_and_the_box_lose_its_disks():
    soft, stiff = (wp.drift(ps).widthChangePercent.tolist() for ps in (0.001, 0.01))
    assert stiff[2] - stiff[0] > soft[2] - soft[0] and stiff[1] > soft[1] and stiff[2] > soft[2]
    strain, lost, free = wp.stopped()
    assert strain < 0.6 and lost / free > 0.01  # the health check's 1 % of the free disks, before the end


def test_claim_the_engine_cost_is_linear_in_the_boundary_size_and_far_below_a_pyrunner():
    rows = wp.cost_rows()
    assert [int(r[0]) for r in rows] == [10, 30, 100, 300, 1000]
    per_disk = [float(r[2]) for r in rows]
    assert max(per_disk) / min(per_disk) < 1.6
    for n, engine, _, runner, ratio in rows:
        assert round(float(runner) / float(engine)) == int(ratio.rstrip('x')) and int(ratio.rstrip('x')) >= 40


# docs/benchmarks.md: the core, one identifier in a plain step

def test_claim_mostright_is_linear_in_n_and_finds_every_alpha_shape_vertex():
    rows = bench.boundary()
    assert sorted(rows) == [1000, 3000, 10000, 30000, 100000]
    assert 0.9 < float(bench.boundary_slope()) < 1.1
    assert all(r['st_mR'] == 'ok' and float(r['a_in_mR']) == 1.0 for r in rows.values())
    assert float(rows[100000]['alph/mR']) >= 10  # the benchmark's target


def test_claim_smallest_deviation_fails_on_every_dense_packing():
    assert {r['st_sD'] for r in bench.boundary().values()} == {'cycleMissesStart'}


def test_claim_the_identifier_takes_under_1pc_of_a_1000_disk_step_and_more_in_the_loop_than_alone():
    share = bench.engine_share()['BoundaryIdentifier']
    assert pc(share['share'].rstrip('%')) < 1 and int(share['calls']) == 5000 // STEPS_PER_FIXED_PERIOD
    assert float(bench.NUMBERS['bench.engineShareCallUs']()) > float(bench.NUMBERS['bench.coreUs1000']())


# the shear set-ups against the cell

def test_the_shear_cost_tables_hold_the_set_ups_the_docs_name():
    assert sorted(bench.shear_cost('fraction')) == sorted((n, s) for n in (400, 2000) for s in bench.SETUPS.values())
    assert sorted(bench.shear_cost('threads')) == [(400, s) for s in sorted(bench.SETUPS.values())]
    assert '2 threads' in open(os.path.join(ROOT, bench.BENCH, bench.SHEAR_COST['threads'])).readline()
    assert len(bench.slower()) == 8


def test_claim_the_slowdown_against_the_alone_table_is_least_for_the_cell_at_400_and_the_contacts_at_2000():
    slower = bench.slower()
    low = sorted(k for k, v in slower.items() if '%.1f' % v == '%.1f' % min(slower.values()))
    assert low == [(400, 'cell'), (2000, 'contact')] and max(slower, key=slower.get) == (2000, 'velocity')


def test_claim_identified_on_deformation_the_weak_engine_costs_less():
    fr = bench.shear_cost('fraction')
    for n in (400, 2000):
        assert pc(fr[(n, 'moved')]['engine']) < pc(fr[(n, 'contact')]['engine'])
        assert pc(fr[(n, 'moved')]['identifier']) < pc(fr[(n, 'contact')]['identifier'])


def test_claim_layers_holding_the_whole_ring_cost_several_times_the_band():
    fr = bench.shear_cost('fraction')
    assert pc(bench.shear_cost('ring')[(400, 'contact')]['engine']) > 3 * pc(fr[(400, 'contact')]['engine'])
    assert pc(bench.scale('scaleRing')[1][2000]['engine']) > 3 * pc(fr[(2000, 'contact')]['engine'])


def test_claim_the_two_contact_boxes_at_2000_differ_by_more_than_their_identifications_cost():
    fr = bench.shear_cost('fraction')
    box, moved = fr[(2000, 'contact')], fr[(2000, 'moved')]
    identifications = pc(box['identifier']) / 100 * pc(box['vs'])  # the fixed period's identifier, in cell units
    assert abs(pc(moved['vs']) - pc(box['vs'])) > identifications


def test_claim_with_two_threads_the_engine_exceeds_the_5pc_budget_and_the_second_thread_does_not_pay_at_400():
    one, two = bench.shear_cost('fraction'), bench.shear_cost('threads')
    for s in ('contact', 'moved'):
        assert pc(two[(400, s)]['engine']) > 5 and pc(two[(400, s)]['engine']) > pc(one[(400, s)]['engine'])
    assert pc(two[(400, 'cell')]['us']) > pc(one[(400, 'cell')]['us'])


def test_claim_new_positions_cost_more_with_n_and_the_steps_more_than_a_cache_flush():
    us = {k: v['us'] for k, v in bench.cold().items()}
    assert sorted(us) == sorted((n, k) for n in (400, 2000) for k in ('after steps', 'repeated', 'after a sweep', 'perturbed'))
    new = {n: us[(n, 'perturbed')] - us[(n, 'repeated')] for n in (400, 2000)}
    assert 0 < new[400] < new[2000]
    for n in (400, 2000):
        assert us[(n, 'after steps')] > us[(n, 'perturbed')] and us[(n, 'after steps')] > us[(n, 'after a sweep')]
    # the steps' part is most of a call at N = 400
    assert us[(400, 'after steps')] - us[(400, 'perturbed')] > 0.5 * us[(400, 'after steps')]
    assert all(v['faults'] == 0 for (n, _), v in bench.cold().items() if n == 400)


def test_claim_fewer_identifications_cut_the_identifier_share_less_than_in_proportion():
    calls = bench.identifications(bench.FIXED) / bench.identifications(bench.ON_DEFORMATION)
    fr = bench.shear_cost('fraction')
    share = pc(fr[(400, 'contact')]['identifier']) / pc(fr[(400, 'moved')]['identifier'])
    assert calls > share > 1


# the engines at scale

def test_the_scale_tables_hold_the_sizes_and_threads_the_docs_name():
    assert {t: sorted(rows) for t, rows in bench.scale('scale').items()} == {1: [2000, 8000, 18000, 50000], 2: [2000, 8000, 18000, 50000]}
    assert {t: sorted(rows) for t, rows in bench.scale('scaleRing').items()} == {1: [2000, 8000, 18000, 50000], 2: [2000, 8000, 18000, 50000]}
    for tag in ('scaleMoved', 'scaleFraction'):
        assert {t: sorted(rows) for t, rows in bench.scale(tag).items()} == {1: [2000, 8000, 18000], 2: [2000, 8000, 18000]}
    assert {t: sorted(rows) for t, rows in bench.scale('scaleThreads').items()} == {2: [2000, 8000, 18000, 50000]}
    for tag, threads in (('scaleMoved', 2), ('scaleFraction', 1), ('scaleFraction', 2), ('scaleThreads', 2)):
        assert {r['steps'] for r in bench.scale(tag)[threads].values()} == {'3000'}


def test_claim_identifier_and_pressure_stay_under_1pc_at_scale_but_the_identifier_at_2000_with_two_threads():
    t = bench.scale('scale')
    assert all(pc(r[c]) < 1 for r in t[1].values() for c in ('identifier', 'pressure'))
    assert [(n, c) for n, r in sorted(t[2].items()) for c in ('identifier', 'pressure') if pc(r[c]) >= 1] == [(2000, 'identifier')]


def test_claim_identifier_and_pressure_shares_fall_as_n_grows():
    for rows in bench.scale('scale').values():
        for c in ('identifier', 'pressure'):
            shares = [pc(r[c]) for _, r in sorted(rows.items())]
            assert shares == sorted(shares, reverse=True) and len(set(shares)) == len(shares)


def test_claim_the_identifier_takes_the_same_time_per_step_at_2000_with_one_thread_and_two():
    one, two = (bench.us_of_share(t, 'identifier') for t in (1, 2))
    assert abs(one - two) < 0.05 * one


def test_claim_the_weak_engine_meets_its_goals_at_scale_but_at_18000_with_two_threads_by_a_hundredth():
    t = bench.scale('scale')
    goal = {2000: 2.5, 18000: 1.0, 50000: 1.0}
    assert all(pc(t[1][n]['engine']) <= g for n, g in goal.items())
    assert [n for n, g in goal.items() if pc(t[2][n]['engine']) > g] == [18000]
    assert pc(t[2][18000]['engine']) - 1 <= 0.01 + 1e-9


def test_claim_the_seam_layers_are_a_band_several_times_smaller_than_the_ring():
    band, ring = bench.scale('scale'), bench.scale('scaleRing')
    for threads in (1, 2):
        for n, r in band[threads].items():
            assert int(r['layer']) < int(ring[threads][n]['layer']) / 3 and int(r['layer']) < 0.1 * n


def test_claim_two_threads_shorten_the_step_and_raise_the_serial_engine_share_at_2000():
    one, two = (bench.scale('scale')[t][2000] for t in (1, 2))
    assert pc(two['weak']) < pc(one['weak']) and pc(two['engine']) > pc(one['engine'])


def test_claim_a_trigger_on_one_pair_fires_more_often_as_the_contour_grows_past_a_fixed_period_from_8000():
    rows = bench.scale('scaleMoved')[2]
    counts = [int(r['identified']) for _, r in sorted(rows.items())]
    assert counts == sorted(counts) and len(set(counts)) == 3
    fixed = {n: int(r['steps']) / STEPS_PER_FIXED_PERIOD for n, r in rows.items()}
    assert [n for n, r in sorted(rows.items()) if int(r['identified']) > fixed[n]] == [8000, 18000]
    assert [pc(r['identifier']) for _, r in sorted(rows.items())] == sorted(pc(r['identifier']) for r in rows.values())


def test_claim_a_trigger_on_a_share_of_the_contour_fires_less_often_than_on_one_pair():
    one_pair, share = bench.scale('scaleMoved')[2], bench.scale('scaleFraction')[2]
    assert all(int(share[n]['identified']) < int(one_pair[n]['identified']) for n in one_pair)


def test_claim_on_a_share_of_the_contour_the_identifier_is_under_1pc_and_under_a_fixed_period():
    share, fixed = bench.scale('scaleFraction'), bench.scale('scale')
    for threads, rows in share.items():
        for n, r in rows.items():
            assert pc(r['identifier']) < 1 and pc(r['identifier']) < pc(fixed[threads][n]['identifier'])


def test_claim_the_weak_engine_meets_1pc_at_18000_with_two_threads_once_its_layers_are_read_on_the_threads():
    serial, threaded = bench.scale('scaleFraction')[2], bench.scale('scaleThreads')[2]
    assert pc(serial[18000]['engine']) > 1 >= pc(threaded[18000]['engine'])
    assert int(threaded[2000]['layer']) < 256 <= int(threaded[18000]['layer'])  # read serially at 2000
    assert pc(threaded[50000]['engine']) < 1 and pc(threaded[50000]['identifier']) < 1


def test_claim_the_weak_box_costs_less_than_the_cell_at_every_n():
    for tag in ('scale', 'scaleMoved', 'scaleFraction', 'scaleThreads'):
        assert all(pc(r['ratio']) < 1 for rows in bench.scale(tag).values() for r in rows.values()), tag


# docs/identifier.md

def test_claim_identifying_on_deformation_leaves_the_trajectories_unchanged():
    t = pd.read_csv(os.path.join(ROOT, bench.SPEED_ACCURACY)).set_index('setting')
    schedules = [s for s in t.index if s.startswith('weak-') and t.loc[s, 'knob'] != 'N']
    assert bench.FIXED in schedules and bench.ON_DEFORMATION in schedules
    assert len({'%.4f' % e for e in t.loc[schedules, 'errorPercent']}) == 1
