"""Figure of the speed-accuracy study (studies/speed_accuracy.py) from its CSV file only.

  speed-accuracy.png   error against the reference against CPU time per unit strain, one point per setting
                       (speed-accuracy.csv), the Pareto front drawn and its points filled
"""
import os

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402


IDENTIFICATION = {'default': 'iterPeriod 100 (default)', 'iterPeriod': 'iterPeriod 10 / 1000', 'moveTrigger': 'moved (absolute)',
                  'neighbourMove': 'moved against contour neighbour', 'neighbourFraction': 'moved against neighbour, 10 % of the contour'}


def chart(out, res):
    fig, ax = plt.subplots(figsize=(8, 5.5))
    marker = {'default': 'o', 'iterPeriod': 's', 'stiffness': '^', 'N': 'D', 'setup': 'P', 'moveTrigger': 'v', 'neighbourMove': '<',
              'neighbourFraction': '>'}
    shown = set()
    for _, r in res[res.outcome == 'completed'].iterrows():
        colour = 'C3' if r.setting.startswith('weakVelocity') else 'C0' if r.setting.startswith('weak') else 'C1' if r.setting.startswith('cell') else 'C2'
        grouped = r.knob in IDENTIFICATION and colour == 'C0'  # the identification settings: one label, markers in the legend
        label = None
        if grouped and r.knob not in shown:
            label = 'weak box N = 400, identified: ' + IDENTIFICATION[r.knob]
            shown.add(r.knob)
        ax.errorbar(r.cpuSecondsPerStrain, r.errorPercent, xerr=r.cpuSpread, fmt=marker[r.knob], color=colour, ms=7,
                    mfc=colour if r.pareto else 'white', label=label)
        if not grouped:
            ax.annotate(r.setting, (r.cpuSecondsPerStrain, r.errorPercent), textcoords='offset points', xytext=(5, 4), fontsize=7)
    front = res[res.pareto].sort_values('cpuSecondsPerStrain')
    ax.step(front.cpuSecondsPerStrain, front.errorPercent, where='post', color='k', lw=1, alpha=0.6, label='Pareto front (filled)')
    ax.set_xscale('log')
    ax.set_xlabel('CPU seconds per unit shear strain (one thread)')
    ax.set_ylabel('error against %s [%%] (RMS of stress ratio and dilatancy)' % res.reference.iloc[0])
    ax.grid(alpha=0.3, which='both')
    ax.legend(fontsize=8)
    bad = res[res.outcome != 'completed']
    ax.set_title('Speed against accuracy (blue: weak box, contacts; red: weak box, velocity; orange: periodic cell; green: walls)%s'
                 % ('\nunstable, not shown: ' + ', '.join(bad.setting) if len(bad) else ''), fontsize=9)
    fig.tight_layout()
    path = os.path.join(out, 'speed-accuracy.png')
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


def figures(out):
    """speed-accuracy.png of the study folder `out` (speed-accuracy.csv), written there; [its path]."""
    return [chart(out, pd.read_csv(os.path.join(out, 'speed-accuracy.csv')))]
