"""Figure of the boundary-stability study (studies/boundary_stability.py) from its CSV files only.

  stability.png   kinetic energy, mismatch / V and disks lost against strain for every run that completed
                  (stability.csv and each run's series.csv), the primary failures of each run as ticks (events.csv)
"""
import os

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402


def chart(out, table):
    done = table[table.outcome == 'completed']
    fig, axs = plt.subplots(4, 1, figsize=(9, 10), sharex=True, gridspec_kw=dict(height_ratios=[2, 2, 1.4, 2]))
    colours = {}
    for k, (_, r) in enumerate(done.iterrows()):
        folder = os.path.join(out, r.run)
        s = pd.read_csv(os.path.join(folder, 'series.csv'), comment='#')
        e = pd.read_csv(os.path.join(folder, 'events.csv'), comment='#')
        c = colours.setdefault(r.run, 'C%d' % (k % 10))
        ls = '-' if r.toleranceInRadii < 1 else '--'
        axs[0].plot(s.strain, s.kineticEnergy, ls, color=c, lw=1, label=r.run)
        axs[1].plot(s.strain, s.mismatchOverV, ls, color=c, lw=1)
        axs[2].plot(s.strain, s.nLost, ls, color=c, lw=1)
        for act, marker in (('fallback', '|'), ('keptPrevious', 'x'), ('keptSides', 'x')):
            sel = e[e.action == act]
            axs[3].plot(sel.strain, [k] * len(sel), marker, color=c, ms=7 if marker == '|' else 5)
    axs[3].set_yticks(range(len(done)))
    axs[3].set_yticklabels(list(done.run), fontsize=7)
    axs[0].set_ylabel('kinetic energy [J]')
    axs[0].set_yscale('log')
    axs[1].set_ylabel('mismatch / V [-]')
    axs[2].set_ylabel('disks lost [-]')
    axs[3].set_ylabel('primary failures\n(| fallback, x kept)')
    axs[3].set_xlabel('shear strain [-]')
    for ax in axs:
        ax.grid(alpha=0.3)
    axs[0].legend(fontsize=7, ncol=2)
    aborted = table[table.outcome.str.startswith('aborted at start')]
    failed = table[table.outcome.str.startswith('failed')]
    fig.suptitle('Shear box with each boundary setting (dashed: tolerance >= 1 r)%s%s'
                 % ('\naborted at start: ' + ', '.join(aborted.run) if len(aborted) else '',
                    '\nfailed during the run: ' + ', '.join(failed.run) if len(failed) else ''), fontsize=9)
    fig.tight_layout()
    path = os.path.join(out, 'stability.png')
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


def figures(out):
    """stability.png of the study folder `out` (stability.csv and the runs' folders), written there; [its path]."""
    return [chart(out, pd.read_csv(os.path.join(out, 'stability.csv')))]
