"""Figures of a shear comparison from the runs' CSV files only (series.csv, the velocity profile, params.json).

  compare-series.png    stress ratio (5-frame running mean) and dilatancy against strain, one line per run,
                        coloured by set-up, the averaging window shaded
  compare-profile.png   mean velocity profile over the window, per run (runs without a profile are not drawn)
"""
import os

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402

from dem import comparison  # noqa: E402


def figures(runs, out, lo, hi):
    """Draw compare-series.png and compare-profile.png of the run folders `runs` over the window [lo, hi]
    (shear strain) into `out`; returns their paths."""
    fig, axs = plt.subplots(1, 2, figsize=(11, 4))
    fig2, ax2 = plt.subplots(figsize=(5, 5))
    seen = []
    for run in runs:
        params, series, profile = comparison.load(run)
        setup = comparison.group_of(params)
        label = comparison.LABEL.get(setup, setup) if setup not in seen else None
        if setup not in seen:
            seen.append(setup)
        color = 'C%d' % seen.index(setup)
        axs[0].plot(series.strain, series.stressRatio.rolling(5, min_periods=1, center=True).mean(), color=color, label=label, lw=1)
        axs[1].plot(series.strain, series.dilatancy, color=color, label=label, lw=1)
        if profile is not None:
            m = comparison.window_means(profile, lo, hi, 'yOverH', ['vxOverV']).reset_index()
            ax2.plot(m.vxOverV, m.yOverH, 'o-', color=color, label=label, ms=3, lw=1, alpha=0.8)
    for ax in axs:
        ax.axvspan(lo, hi, color='0.9', zorder=0)
        ax.set_xlabel('shear strain [-]')
        ax.grid(alpha=0.3)
        ax.legend()
    axs[0].set_ylabel('stress ratio tau/sigma [-] (5-frame running mean)')
    axs[1].set_ylabel('dilatancy h/h0 - 1 [-]')
    fig.suptitle('Shear set-ups compared (grey: averaging window)')
    fig.tight_layout()
    paths = [os.path.join(out, 'compare-series.png'), os.path.join(out, 'compare-profile.png')]
    fig.savefig(paths[0], dpi=130)
    ax2.plot([-1, 1], [0, 1], 'k--', lw=0.8, label='homogeneous shear')
    ax2.set_xlabel('vx / V [-]')
    ax2.set_ylabel('y / H [-]')
    ax2.set_title('Mean velocity profile, strain %g-%g' % (lo, hi))
    ax2.legend(fontsize=8)
    fig2.tight_layout()
    fig2.savefig(paths[1], dpi=130)
    plt.close(fig)
    plt.close(fig2)
    return paths
