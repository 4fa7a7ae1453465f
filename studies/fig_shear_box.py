"""Figure script for a shear-box run (reads only the CSV that run_shear_box.py wrote).

Run:  python3.11 studies/fig_shear_box.py OUT_DIR
Writes into OUT_DIR:
  fig6a.png   the model with its boundary layer: driven top (+V) and bottom (-V) layers and the weakly
              periodic left and right sides coloured (paper Fig. 6a)
  fig6b.png   fluctuating velocity (velocity minus the linear mean profile) as arrows over its
              coarse-grained vorticity (paper Fig. 6b)
  series.png  stress ratio, normal stress, width and left/right mismatch against shear strain
  profile.png horizontal velocity profile averaged over the second half of the run
"""
import json
import os
import sys

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

import fig_boundary  # noqa: E402

ROLE_AS_SEGMENT = {'weakLeft': 'left', 'drivenBottom': 'bottom', 'weakRight': 'right', 'drivenTop': 'top'}


def fluctuation_field(p, bins=12):
    """Velocity minus the mean profile (linear fit of vx against y), binned on a grid; vorticity [1/s]."""
    slope, icpt = np.polyfit(p.y, p.vx, 1)
    fx, fy = p.vx - (slope * p.y + icpt), p.vy
    nx = bins
    ny = max(2, int(round(bins * (p.y.max() - p.y.min()) / (p.x.max() - p.x.min()))))
    ex = np.linspace(p.x.min(), p.x.max(), nx + 1)
    ey = np.linspace(p.y.min(), p.y.max(), ny + 1)
    cnt, _, _ = np.histogram2d(p.x, p.y, [ex, ey])
    ux = np.histogram2d(p.x, p.y, [ex, ey], weights=fx)[0] / np.maximum(cnt, 1)
    uy = np.histogram2d(p.x, p.y, [ex, ey], weights=fy)[0] / np.maximum(cnt, 1)
    dx, dy = ex[1] - ex[0], ey[1] - ey[0]
    vort = np.gradient(uy, dx, axis=0) - np.gradient(ux, dy, axis=1)
    return fx, fy, ex, ey, vort


def main(out):
    p = pd.read_csv(os.path.join(out, 'particles.csv'))
    b = pd.read_csv(os.path.join(out, 'boundary.csv'))
    params = json.load(open(os.path.join(out, 'params.json')))
    series = pd.read_csv(os.path.join(out, 'series.csv'), comment='#')
    profile = pd.read_csv(os.path.join(out, 'profile.csv'), comment='#')
    written = []

    rows = b[b.role.isin(list(ROLE_AS_SEGMENT) + ['contour'])].copy()
    rows['role'] = rows.role.map(lambda r: ROLE_AS_SEGMENT.get(r, r))
    fig, ax = plt.subplots(figsize=(8, 6))
    fig_boundary.draw(ax, p, rows, 'Shear box at strain %.2f: driven layers (top +V, bottom -V), weak periodic sides'
                      % series.strain.iloc[-1])
    fig.tight_layout()
    written.append(os.path.join(out, 'fig6a.png'))
    fig.savefig(written[-1], dpi=150)
    plt.close(fig)

    fx, fy, ex, ey, vort = fluctuation_field(p)
    fig, ax = plt.subplots(figsize=(8, 6))
    lim = np.abs(vort).max() or 1.0
    im = ax.pcolormesh(ex, ey, vort.T, cmap='RdBu_r', vmin=-lim, vmax=lim, shading='flat')
    fig.colorbar(im, ax=ax, label='vorticity of the fluctuating velocity [1/s]')
    ax.quiver(p.x, p.y, fx, fy, angles='xy', scale_units='xy', scale=np.hypot(fx, fy).max() / (2 * p.r.mean()) or 1,
              width=0.002)
    ax.set_aspect('equal')
    ax.set_xlabel('x [m]')
    ax.set_ylabel('y [m]')
    ax.set_title('Fluctuating velocity (v minus mean profile) at strain %.2f' % series.strain.iloc[-1])
    fig.tight_layout()
    written.append(os.path.join(out, 'fig6b.png'))
    fig.savefig(written[-1], dpi=150)
    plt.close(fig)

    fig, axs = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
    for ax, col, label in ((axs[0, 0], 'stressRatio', 'stress ratio tau/sigma [-]'),
                           (axs[0, 1], 'normalStress', 'normal stress [Pa]'),
                           (axs[1, 0], 'width', 'width between the sides [m]'),
                           (axs[1, 1], 'mismatchOverV', 'left/right mismatch / V [-]')):
        ax.plot(series.strain, series[col], '-')
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axs[1, 1].set_yscale('log')
    for ax in axs[1]:
        ax.set_xlabel('shear strain [-]')
    fig.suptitle('Shear box, N=%d, I=%g, positionStiffness=%g' % (params['nParticles'], params['inertial'], params['positionStiffness']))
    fig.tight_layout()
    written.append(os.path.join(out, 'series.png'))
    fig.savefig(written[-1], dpi=150)
    plt.close(fig)

    late = profile[profile.strain >= 0.5 * profile.strain.max()]
    mean = late.groupby('yOverH').vxOverV.agg(['mean', 'sem']).reset_index()
    fig, ax = plt.subplots(figsize=(5, 5))
    ax.errorbar(mean['mean'], mean.yOverH, xerr=mean['sem'], fmt='o-', label='weak periodic box')
    ax.plot([-1, 1], [0, 1], 'k--', lw=0.8, label='linear (homogeneous shear)')
    ax.set_xlabel('vx / V [-]')
    ax.set_ylabel('y / H [-]')
    ax.legend()
    ax.set_title('Velocity profile, strain %.2f-%.2f' % (late.strain.min(), late.strain.max()))
    fig.tight_layout()
    written.append(os.path.join(out, 'profile.png'))
    fig.savefig(written[-1], dpi=150)
    plt.close(fig)
    return written


if __name__ == '__main__':
    for path in main(sys.argv[1] if len(sys.argv) > 1 else os.path.join('out', 'shear-box')):
        print('wrote', path)
