"""What docs/studies.md says the boundary, stability and speed-accuracy studies found, checked on their committed
results (its numbers are spans that dem.docnumbers.studies writes; test_docs_numbers.py checks they are current)."""
import os

import numpy as np

from dem.docnumbers import csv
from dem.docnumbers import studies as S

SMALL = 0.5  # the page's "small tolerances": t <= 0.5 mean radii


# ---------------------------------------------------------------- tolerance x disorder x method

def test_claim_the_methods_are_not_complementary_smallest_deviation_never_succeeds_where_most_right_fails():
    ok = S.ok_by_case()
    assert ((ok.smallestDeviation == 1) & (ok.mostRight == 0)).sum() == 0  # "no case of the reverse"
    assert ((ok.smallestDeviation == 0) & (ok.mostRight == 1)).sum() > 10 * ((ok.smallestDeviation == 0) & (ok.mostRight == 0)).sum()
    per = S.cases().groupby('setting').size()
    assert set(per) == {8 * S.cases().run.nunique()} and list(S.SETTINGS) == sorted(per.index, key=S.SETTINGS.index)


def test_claim_smallest_deviation_fails_mostly_by_cycle_misses_start_and_works_only_in_loose_clouds_at_small_tolerances():
    sd = S.cases()[S.cases().setting == 'smallestDeviation']
    failed = sd[sd.ok == 0]
    assert (failed.status == 'cycleMissesStart').sum() > len(failed) / 2
    worked = sd[sd.ok == 1]
    assert len(worked) > 0 and (worked.scene == 'loose').all() and (worked.tolInRadii <= SMALL).all()


def test_claim_most_right_fails_only_by_self_crossing_at_1_5_r_and_clockwise_in_loose_clouds():
    mr = S.cases()[S.cases().setting == 'mostRight']
    failed = mr[mr.ok == 0]
    crossing = failed[failed.status == 'selfCrossing']
    clockwise = failed[failed.status == 'clockwise']
    assert len(crossing) + len(clockwise) == len(failed) and len(crossing) > 0 and len(clockwise) > 0
    assert (crossing.tolInRadii == 1.5).all() and (clockwise.scene == 'loose').all()


def test_claim_most_right_silent_errors_grow_with_the_tolerance_from_0_75_r_on():
    """ok but not exact: none up to 0.5 r, disks skipped from 0.75 r on, more at each larger tolerance."""
    mr = S.cases()[S.cases().setting == 'mostRight']
    silent = mr[(mr.ok == 1) & (mr.exact == 0)].groupby('tolInRadii').size().reindex(sorted(mr.tolInRadii.unique()),
                                                                                     fill_value=0)
    assert (silent[silent.index <= SMALL] == 0).all() and silent[0.75] > 0
    assert (np.diff(silent.values) >= 0).all(), silent
    skipped = mr[(mr.ok == 1) & (mr.missed > 0)]
    assert skipped.tolInRadii.min() == 0.75 and (mr[(mr.ok == 1)].wrong == 0).all()


def test_claim_on_dangling_chains_most_right_walks_out_and_back_smallest_deviation_fails_and_the_pair_recovers():
    d = S.cases()[S.cases().scene == 'dangling']
    mr = d[d.setting == 'mostRight']
    assert (mr[mr.tolInRadii <= 1.0].exact == 1).all()
    assert (d[d.setting == 'smallestDeviation'].ok == 0).all()
    pair = d[d.setting == 'smallestDeviation+mostRight']
    assert (pair.set_index(['run', 'tolInRadii']).ok == mr.set_index(['run', 'tolInRadii']).ok).all()
    assert (pair.usedMethod == 'mostRight').all()


def test_claim_the_fallback_never_helped_and_is_not_run_when_the_primary_succeeds():
    ok = S.ok_by_case()
    assert (ok['mostRight+smallestDeviation'] == ok.mostRight).all()  # never helped
    assert (ok['smallestDeviation+mostRight'] == ok.mostRight).all()  # the reverse pair recovers through mostRight
    pair = S.cases()[S.cases().setting == 'mostRight+smallestDeviation']
    assert (pair[pair.primaryStatus == 'ok'].usedMethod == 'mostRight').all()


# ---------------------------------------------------------------- stability where the methods fail

def test_claim_pure_smallest_deviation_cannot_start_a_box():
    t = S.stability()
    sd = t[t.setting == 'smallestDeviation']
    assert len(sd) == 3 and sd.outcome.str.startswith('aborted at start: the first boundary identification failed').all()
    assert sd.outcome.str.contains(r'\((?:cycleMissesStart|particlesOutside),').all()
    assert t.outcome.str.startswith('aborted at start').sum() == 3 and (t.drop(sd.index).outcome == 'completed').all()


def test_claim_failures_are_handled_by_keeping_the_previous_boundary_or_by_the_fallback():
    t = S.stability()
    mr = t.loc['mostRight-t1.5']
    assert mr.primaryFailures > 0 and mr.fail_selfCrossing == mr.primaryFailures == mr.action_keptPrevious
    assert (t.loc[['mostRight-t0.3', 'mostRight-t1'], 'primaryFailures'] == 0).all()
    pair = t.loc[['smallestDeviation+mostRight-t0.3', 'smallestDeviation+mostRight-t1', 'smallestDeviation+mostRight-t1.5']]
    assert (pair.primaryFailures == pair.identifications).all()  # every primary fails
    assert (pair.action_fallback.iloc[:2] == pair.identifications.iloc[:2]).all()  # all rescued at 0.3 r and 1 r
    last = pair.iloc[2]  # at 1.5 r all but those mostRight fails too
    assert last.action_keptPrevious == mr.primaryFailures and last.action_fallback == last.identifications - mr.primaryFailures


def test_claim_with_contacts_the_mechanics_do_not_depend_on_the_boundary():
    t = S.stability()
    contact = t[(t.outcome == 'completed') & (t.coupling == 'contact')]
    assert len(contact) == 12 and np.isnan(t.loc['mostRight-t0.3', 'identicalTo'])  # the first of its kind
    assert (contact.drop('mostRight-t0.3').identicalTo == 'mostRight-t0.3').all()
    stalest = t.loc['mostRight-t0.3-p6400']
    assert stalest.identifications < t.loc['mostRight-t0.3', 'identifications'] / 30


def test_claim_with_the_velocity_coupling_every_period_gives_a_different_run_and_a_stale_boundary_lowers_the_stress_ratio():
    t = S.stability()
    v = t[t.coupling == 'velocity']
    assert len(v) == 4 and (v.outcome == 'completed').all() and v.identicalTo.isna().all()
    assert v.meanStressRatio.nunique() == len(v)
    assert S.velocity_stale_drop() > 0.05


def test_claim_no_run_lost_a_disk():
    t = S.stability()
    assert t.maxLost.fillna(0).max() == 0


def test_claim_each_contact_run_recut_once_at_the_same_strain_and_the_velocity_runs_never():
    t = S.stability()
    contact = t[(t.outcome == 'completed') & (t.coupling == 'contact')]
    assert (contact.recuts == 1).all() and (t[t.coupling == 'velocity'].recuts == 0).all()
    recuts = []
    for run in contact.index:
        e = csv(os.path.join(S.STABILITY, run, 'events.csv'))
        recuts.append(tuple(e[e.event == 'recut'][['iter', 'strain', 'action']].itertuples(index=False)))
    assert len(set(recuts)) == 1 and len(recuts[0]) == 1


# ---------------------------------------------------------------- speed against accuracy

def _n400_identification_settings(r):
    return r[r.index.str.startswith('weak-') & (r.knob != 'N')]


def test_claim_the_identification_settings_give_the_same_trajectories():
    r = S.speed()
    same = _n400_identification_settings(r)
    assert len(same) == 8
    for col in ('errorPercent', 'stressRatioErrorPercent', 'dilatancyErrorPercent'):
        assert same[col].nunique() == 1, col


def test_claim_contact_box_within_two_standard_errors_of_the_cell_at_n400_and_800_not_at_200():
    r = S.speed()
    done = r[r.outcome == 'completed']
    assert (done.runs == 4).all()
    within = lambda s, part: r.loc[s, part + 'ErrorPercent'] <= 2 * r.loc[s, part + 'ErrorStderr']
    for s in ('weak-default', 'weak-N800'):
        assert within(s, 'stressRatio') and within(s, 'dilatancy'), s
    assert within('weak-N200', 'stressRatio') and not within('weak-N200', 'dilatancy')


def test_claim_the_velocity_coupling_is_off_by_more_than_two_standard_errors_and_unstable_at_stiffness_0_2():
    r = S.speed()
    off = lambda s, part: r.loc[s, part + 'ErrorPercent'] > 2 * r.loc[s, part + 'ErrorStderr']
    assert off('weakVelocity-stiffness0.05', 'dilatancy') and off('weakVelocity-stiffness0.01', 'stressRatio')
    assert r.loc['weakVelocity-stiffness0.2', 'outcome'].startswith('unstable')
    runs = S.speed_runs()
    stiff = runs[runs.name.str.startswith('weakVelocity-stiffness0.2-')]
    assert len(stiff) == 4 and (stiff.status == 'failed').sum() >= 1


def test_claim_the_absolute_trigger_fires_more_often_than_the_neighbour_trigger():
    n = S.speed().identificationsPerStrain
    assert n['weak-moveTrigger0.3'] > n['weak-neighbourMove0.3'] > n['weak-neighbourMove1']
    assert n['weak-moveTrigger0.1'] > n['weak-default'] > n['weak-neighbourFraction0.1']


def test_claim_the_identifier_costs_less_than_the_spread_of_the_costs_and_the_box_about_what_the_cell_costs():
    r = S.speed()
    same = _n400_identification_settings(r)
    share = S.cost_benchmark()['weakPeriodic (contact)'][1]
    assert share < (100 * same.cpuSpread / same.cpuSecondsPerStrain).min()
    ratio = r.loc['weak-default', 'cpuSecondsPerStrain'] / r.loc['cell-N400', 'cpuSecondsPerStrain']
    assert abs(ratio - 1) < 0.15 and abs(S.cost_benchmark()['weakPeriodic (contact)'][0] - 1) < 0.15


def test_claim_the_walls_are_off_the_most():
    r = S.speed()
    done = r[r.outcome == 'completed']
    assert done.errorPercent.idxmax() == 'walls-N400'
    assert (r.loc['walls-N400', ['stressRatioErrorPercent', 'dilatancyErrorPercent']] > 20).all()
