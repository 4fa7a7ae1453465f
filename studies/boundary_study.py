"""Method-robustness study: tolerance x disorder x method sweep of the boundary walks, scored by the referee.

Run:  python3.11 studies/boundary_study.py [--quick] [--out DIR] [--jobs 2] [--backend local|dask]
1. sheared states: studies/run_shear_box.py boxes (N = 400, inertial number 1e-2) stopped at strains
   0.2, 0.5 and 1.0 (quick: 0.5), one per seed;
2. the sweep table DIR/runs.table (a yade-batch table; studies/sweep.py runs it, resumable) of
   studies/boundary_sweep.py: scene kinds dense (polydispersity 0, 0.15, 0.3, 0.5), loose (solid fraction
   0.3, 0.4, 0.5), eroded (0.1, 0.3, 0.5), dangling (2, 5, 10 chains), sheared (the states above), seeds 1-5
   (quick: N = 150, seeds 1-2, fewer levels), each scored at 8 tolerances for 4 method settings;
3. aggregation into DIR/boundary-sweep.csv (one row per scene, tolerance and setting) and
   DIR/boundary-summary.csv (per setting and tolerance: runs, failure rate, exact rate, mean missed and
   wrong disks per run, mean order score, failure kinds), printed;
4. figures: failure-rate.png and accuracy.png against tolerance (one line per setting, one panel per scene
   kind), fig3-large-tolerance.png and fig4-dangling.png (the paper's Fig. 3 and 4, drawn from real runs).
Full size: about 3.5 min on 2 cores; quick: about 40 s.
"""
import os
import sys

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402

import sweep  # noqa: E402

SETTING_ORDER = ['mostRight', 'smallestDeviation', 'mostRight+smallestDeviation', 'smallestDeviation+mostRight']
STYLE = dict(zip(SETTING_ORDER, ['o-', 'x-', 's--', '^:']))  # the pairs often coincide with mostRight


def levels(quick):
    if quick:
        return dict(dense=[0.0, 0.3], loose=[0.4], eroded=[0.3], dangling=[5]), [0.5], [1, 2], 150
    return (dict(dense=[0.0, 0.15, 0.3, 0.5], loose=[0.3, 0.4, 0.5], eroded=[0.1, 0.3, 0.5], dangling=[2, 5, 10]),
            [0.2, 0.5, 1.0], [1, 2, 3, 4, 5], 400)


def make_sheared(out, strains, seeds, jobs, backend):
    """Shear-box snapshots at the given strains (a sweep of run_shear_box.py); returns {(strain, seed): folder}."""
    table = os.path.join(out, 'sheared.table')
    with open(table, 'w') as f:
        f.write('description nParticles seed strain inertial records\n')
        for s in strains:
            for seed in seeds:
                f.write('sheared-g%g-s%d 400 %d %g 1e-2 20\n' % (s, seed, seed, s))
    folder = os.path.join(out, 'sheared')
    res = sweep.sweep(table, os.path.join(sweep.ROOT, 'studies', 'run_shear_box.py'), folder, jobs=jobs, backend=backend)
    bad = sorted(name for name, (rc, _) in res.items() if rc != 0)
    if bad:
        raise RuntimeError('shear runs failed (%s); see %s/runs.csv\n%s'
                           % (', '.join(bad), folder, '\n'.join(sweep.log_tail(folder, name) for name in bad)))
    return {(s, seed): os.path.join(folder, 'sheared-g%g-s%d' % (s, seed)) for s in strains for seed in seeds}


def write_table(path, scene_levels, sheared, seeds, n):
    with open(path, 'w') as f:
        f.write("description scene disorder source nParticles seed\n")
        for scene, lv in scene_levels.items():
            for d in lv:
                for seed in seeds:
                    f.write("%s-%g-s%d '%s' %g '' %d %d\n" % (scene, d, seed, scene, d, n, seed))
        for (strain, seed), folder in sheared.items():
            f.write("sheared-%g-s%d 'sheared' %g '%s' %d %d\n" % (strain, seed, strain, folder, n, seed))
    return path


def aggregate(out, rows):
    frames = []
    for name, params in rows:
        if sweep.is_done(out, name, params):
            df = pd.read_csv(os.path.join(out, name, 'results.csv'))
            df.insert(0, 'run', name)
            frames.append(df)
    if not frames:
        raise SystemExit('boundary-study: no run finished; see the log.txt files under %s' % out)
    table = pd.concat(frames, ignore_index=True)
    table.to_csv(os.path.join(out, 'boundary-sweep.csv'), index=False)
    g = table.groupby(['setting', 'tolInRadii'])
    summary = pd.DataFrame(dict(
        runs=g.size(), failureRate=1 - g.ok.mean(), exactRate=g.exact.mean(),
        missedPerRun=g.missed.mean(), wrongPerRun=g.wrong.mean(), order=g.order.mean(),
        meanSeconds=g.seconds.mean(),
        failureKinds=g.status.agg(lambda s: ';'.join('%s:%d' % kv for kv in s[s != 'ok'].value_counts().items())))).reset_index()
    summary.to_csv(os.path.join(out, 'boundary-summary.csv'), index=False)
    by_scene = table.groupby(['setting', 'scene']).agg(runs=('ok', 'size'), failureRate=('ok', lambda s: 1 - s.mean()),
                                                       exactRate=('exact', 'mean')).reset_index()
    by_scene.to_csv(os.path.join(out, 'boundary-by-scene.csv'), index=False)
    return table, summary, by_scene


def charts(out, table):
    scenes = sorted(table.scene.unique())
    paths = []
    for name, col, label in (('failure-rate.png', 'ok', 'failure rate [-]'), ('accuracy.png', 'exact', 'exact boundaries (ok, none missed or wrong) [-]')):
        fig, axs = plt.subplots(1, len(scenes), figsize=(3.2 * len(scenes), 3.4), sharey=True, squeeze=False)
        for ax, sc in zip(axs[0], scenes):
            sub = table[table.scene == sc]
            for k, setting in enumerate(SETTING_ORDER):
                s = sub[sub.setting == setting].groupby('tolInRadii')[col].mean()
                y = 1 - s if col == 'ok' else s
                ax.plot(s.index, y, STYLE[setting], ms=5, color='C%d' % k, label=setting, lw=(4, 1, 1.5, 1.5)[k],
                        alpha=(0.45, 0.9, 0.9, 0.9)[k], mfc='none')
            ax.set_xscale('log')
            ax.set_title(sc)
            ax.set_xlabel('tolerance / mean radius')
            ax.grid(alpha=0.3)
        axs[0, 0].set_ylabel(label)
        axs[0, -1].legend(fontsize=7, loc='best')
        fig.suptitle('%s against the neighbour tolerance (%d scenes; where lines overlap, the pairs equal mostRight)'
                     % (label.split(' [')[0], table.run.nunique()))
        fig.tight_layout()
        paths.append(os.path.join(out, name))
        fig.savefig(paths[-1], dpi=130)
        plt.close(fig)
    return paths


def draw_case(ax, folder, tol, setting, title, focus=None):
    p = pd.read_csv(os.path.join(folder, 'particles.csv')).set_index('id')
    c = pd.read_csv(os.path.join(folder, 'contours.csv'))
    c = c[np.isclose(c.tolInRadii, tol)]
    ref = c[c.setting == 'referee'].sort_values('position').id.tolist()
    got = c[c.setting == setting].sort_values('position')
    role = got.role.iloc[0] if len(got) else 'contour'
    got = got.id.tolist()
    rmean = p.r.mean()
    ax.add_collection(PatchCollection([Circle((x, y), r) for x, y, r in zip(p.x, p.y, p.r)], facecolor='0.88',
                                      edgecolor='0.6', linewidth=0.3))
    ax.add_collection(PatchCollection([Circle((x, y), r + 0.5 * tol * rmean) for x, y, r in zip(p.x, p.y, p.r)],
                                      facecolor='none', edgecolor='0.75', linewidth=0.3, linestyle=':'))
    missed, wrong = set(ref) - set(got), set(got) - set(ref)
    for ids, colour, label in ((missed, 'tab:blue', 'missed (%d)'), (wrong, 'tab:red', 'wrong (%d)')):
        if ids:
            q = p.loc[sorted(ids)]
            ax.add_collection(PatchCollection([Circle((x, y), r) for x, y, r in zip(q.x, q.y, q.r)], facecolor=colour, alpha=0.6))
            ax.plot([], [], 's', color=colour, alpha=0.6, label=label % len(ids))
    q = p.loc[ref + ref[:1]]
    ax.plot(q.x, q.y, '-', color='tab:green', lw=2.2, alpha=0.7, label='referee (%d disks)' % len(set(ref)))
    if got:
        q = p.loc[got + (got[:1] if role == 'contour' else [])]
        ax.plot(q.x, q.y, '-', color='k', lw=0.9, label='%s: %s' % (setting, 'contour' if role == 'contour' else 'failed walk'))
    if focus is not None:
        fx, fy = p.loc[list(focus)].x.mean(), p.loc[list(focus)].y.mean()
        ax.set_xlim(fx - 8 * rmean, fx + 8 * rmean)
        ax.set_ylim(fy - 8 * rmean, fy + 8 * rmean)
    else:
        ax.autoscale_view()
    ax.set_aspect('equal')
    ax.set_title(title, fontsize=9)
    ax.set_xlabel('x [m]')
    ax.set_ylabel('y [m]')
    ax.legend(fontsize=7, loc='upper left', bbox_to_anchor=(1.01, 1))


def paper_figures(out, table):
    paths = []
    # Fig. 3: too large a tolerance: the walk reports ok but takes a wrong disk or skips true ones
    bad = table[(table.ok == 1) & (table.wrong + table.missed > 0) & table.setting.isin(['mostRight', 'smallestDeviation'])]
    if (bad.wrong > 0).any():
        bad = bad[bad.wrong > 0]
    bad = bad.sort_values(['tolInRadii', 'wrong', 'missed', 'run'], ascending=[True, False, False, True])
    if len(bad):
        r = bad.iloc[0]  # the smallest tolerance at which a walk goes wrong without noticing
        folder = os.path.join(out, r.run)
        c = pd.read_csv(os.path.join(folder, 'contours.csv'))
        c = c[np.isclose(c.tolInRadii, r.tolInRadii)]
        ref, got = c[c.setting == 'referee'].sort_values('position').id.tolist(), set(c[c.setting == r.setting].id)
        diff = [next(i for i in ref if i not in got)] if set(ref) - got else sorted(got - set(ref))[:1]
        fig, ax = plt.subplots(figsize=(8, 6))
        draw_case(ax, folder, r.tolInRadii, r.setting, 'Fig. 3 reproduced: %s, %s, tolerance %g r: status ok, %d wrong, %d missed'
                  % (r.run, r.setting, r.tolInRadii, r.wrong, r.missed), focus=diff)
        fig.tight_layout()
        paths.append(os.path.join(out, 'fig3-large-tolerance.png'))
        fig.savefig(paths[-1], dpi=130)
        plt.close(fig)
    # Fig. 4: dangling groups: a walk that fails on them, or the pair that recovers
    dang = table[(table.scene == 'dangling') & (table.ok == 0)]
    if len(dang):
        r = dang.sort_values('tolInRadii').iloc[0]
        folder = os.path.join(out, r.run)
        fig, axs = plt.subplots(1, 2, figsize=(14, 6))
        draw_case(axs[0], folder, r.tolInRadii, r.setting, 'Fig. 4 reproduced: %s, %s, tolerance %g r: %s'
                  % (r.run, r.setting, r.tolInRadii, r.status))
        pair = 'mostRight+smallestDeviation' if r.setting.startswith('smallest') else 'smallestDeviation+mostRight'
        pr = table[(table.run == r.run) & (table.tolInRadii == r.tolInRadii) & (table.setting == pair)].iloc[0]
        draw_case(axs[1], folder, r.tolInRadii, pair, 'same scene, %s: %s (used %s)' % (pair, pr.status, pr.usedMethod))
        fig.tight_layout()
        paths.append(os.path.join(out, 'fig4-dangling.png'))
        fig.savefig(paths[-1], dpi=120)
        plt.close(fig)
    return paths


def main(argv=None):
    a = sweep.study_arguments(__doc__, os.path.join('out', 'boundary-study'), argv)
    scene_levels, strains, seeds, n = levels(a.quick)
    sheared = make_sheared(a.out, strains, seeds[:3], a.jobs, a.backend)
    table_path = write_table(os.path.join(a.out, 'runs.table'), scene_levels, sheared, seeds, n)
    res = sweep.sweep(table_path, os.path.join(sweep.ROOT, 'studies', 'boundary_sweep.py'), a.out, jobs=a.jobs, backend=a.backend)
    if any(rc != 0 for rc, _ in res.values()):
        print('boundary-study: some runs failed, see %s/runs.csv; aggregating the others' % a.out, flush=True)
    table, summary, by_scene = aggregate(a.out, sweep.read_table(table_path))
    with pd.option_context('display.width', 200, 'display.max_columns', 20):
        print(summary.drop(columns=['failureKinds']).to_string(index=False, float_format=lambda v: '%.3g' % v))
        print(by_scene.to_string(index=False, float_format=lambda v: '%.3g' % v))
    for p in charts(a.out, table) + paper_figures(a.out, table):
        print('wrote', p)
    print('boundary-study: done; tables in %s (boundary-sweep.csv, boundary-summary.csv, boundary-by-scene.csv)' % a.out)
    return 0 if not any(rc != 0 for rc, _ in res.values()) else 1


if __name__ == '__main__':
    sys.exit(main())
