"""Figure of the localisation analysis (studies/localisation.py) from its localisation.csv only.

  localisation.png   per strain window, the shear band's width (left) and centroid (right) in units of the
                     layer's height, one marker per run (seed), per set-up and (N, I); the uniform shear's values
                     drawn as lines
"""
import os

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from dem.plots import save  # noqa: E402

COLOURS = dict(weakContact='tab:blue', periodicCell='tab:gray', walls='tab:orange', weakContactNoRecut='tab:purple',
               weakVelocity='tab:green')
UNIFORM = dict(width=float(np.std(np.arange(0.1, 0.95, 0.1))), centroid=0.5)


def figure(out):
    t = pd.read_csv(os.path.join(out, 'localisation.csv'))
    windows = list(dict.fromkeys(t.window))
    combos = sorted({(n, i) for n, i in zip(t.nParticles, t.inertial)})
    fig, axs = plt.subplots(len(windows), 2, figsize=(11, 3.2 * len(windows)), squeeze=False)
    for r, w in enumerate(windows):
        for c, q in enumerate(('width', 'centroid')):
            ax = axs[r][c]
            for k, (n, i) in enumerate(combos):
                for j, setup in enumerate(s for s in COLOURS if s in set(t.setup)):
                    g = t[(t.window == w) & (t.nParticles == n) & (t.inertial == i) & (t.setup == setup)]
                    x = k + 0.12 * (j - 2) + np.zeros(len(g))
                    ax.plot(x, g[q], 'o', color=COLOURS[setup], ms=5, label=setup if k == 0 else None)
            ax.axhline(UNIFORM[q], color='k', ls=':', lw=1, label='uniform shear')
            ax.set_xticks(range(len(combos)), ['N = %d\nI = %g' % ci for ci in combos], fontsize=8)
            ax.set(ylabel='band %s / H' % q, title='shear band %s, strain %s' % (q, w))
            ax.grid(alpha=0.3)
            if r == 0 and c == 0:
                ax.legend(fontsize=7)
    return save(fig, out, 'localisation.png')
