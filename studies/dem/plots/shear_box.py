"""Figures of one shear-box run (studies/run_shear_box.py) from its CSV files only.

  fig6a.png   the model with its boundary layer: driven top (+V) and bottom (-V) layers and the weakly
              periodic left and right sides coloured (paper Fig. 6a)
  fig6b.png   fluctuating velocity of the final snapshot's free disks (velocity minus the mean of its height band,
              vortices.remove_profile) as arrows over its coarse-grained vorticity, the vortices of the census
              (vortices.frame_census, the one of the run's vortices.csv) outlined (paper Fig. 6b)
  vortices.png number and mean size of the vortices per frame (series.csv's nVortices, vortexDiameter)
  series.png  stress ratio, normal stress, width and left/right mismatch against shear strain
  profile.png horizontal velocity profile averaged over the second half of the run
"""
import json
import os

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from dem import vortices  # noqa: E402
from dem.plots import boundary  # noqa: E402

ROLE_AS_SEGMENT = {'weakLeft': 'left', 'drivenBottom': 'bottom', 'weakRight': 'right', 'drivenTop': 'top'}


def fluctuation_field(p, dmean):
    """Vortex census of the snapshot's free disks p (columns x, y [m], vx, vy [m/s]) with mean diameter dmean [m]:
    vortices.frame_census, as the run counts every frame. Returns (vortices, census grid or None, fluctuating vx,
    vy [m/s])."""
    found, field = vortices.frame_census(p.x.values, p.y.values, p.vx.values, p.vy.values, dmean)
    fx, fy = vortices.remove_profile(p.y.values, p.vx.values, p.vy.values, 2 * dmean)
    return found, field, fx, fy


def figures(out):
    """The five figures of the run folder `out` (particles.csv, boundary.csv, params.json, series.csv, profile.csv),
    written there; their paths."""
    p = pd.read_csv(os.path.join(out, 'particles.csv'))
    b = pd.read_csv(os.path.join(out, 'boundary.csv'))
    params = json.load(open(os.path.join(out, 'params.json')))
    series = pd.read_csv(os.path.join(out, 'series.csv'), comment='#')
    profile = pd.read_csv(os.path.join(out, 'profile.csv'), comment='#')
    written = []

    rows = b[b.role.isin(list(ROLE_AS_SEGMENT) + ['contour'])].copy()
    rows['role'] = rows.role.map(lambda r: ROLE_AS_SEGMENT.get(r, r))
    fig, ax = plt.subplots(figsize=(8, 6))
    boundary.draw(ax, p, rows, 'Shear box at strain %.2f: driven layers (top +V, bottom -V), weak periodic sides'
                  % series.strain.iloc[-1])
    fig.tight_layout()
    written.append(os.path.join(out, 'fig6a.png'))
    fig.savefig(written[-1], dpi=150)
    plt.close(fig)

    driven = set(b[b.role.isin(['drivenTop', 'drivenBottom'])].id)
    free = p[~p.id.isin(driven)]
    dmean = 2 * free.r.mean()
    found, field, fx, fy = fluctuation_field(free, dmean)
    fig, ax = plt.subplots(figsize=(8, 6))
    if field is not None:
        vort = field['omega']
        lim = np.nanmax(np.abs(vort)) if np.isfinite(vort).any() else 1.0
        im = ax.pcolormesh(field['x'], field['y'], np.ma.masked_invalid(vort).T, cmap='RdBu_r', vmin=-lim, vmax=lim,
                           shading='nearest')
        fig.colorbar(im, ax=ax, label='vorticity of the fluctuating velocity [1/s]')
        if (field['labels'] > 0).any():
            ax.contour(field['x'], field['y'], (field['labels'] > 0).T.astype(float), levels=[0.5], colors='k', linewidths=1)
    speed = np.hypot(fx, fy).max()
    ax.quiver(free.x, free.y, fx, fy, angles='xy', scale_units='xy', scale=speed / dmean if speed else 1, width=0.002)
    for v in found:  # the circle of the vortex diameter: red counter-clockwise, blue clockwise
        ax.add_patch(Circle((v['x'], v['y']), v['diameter'] / 2, fill=False, lw=1.8,
                            color='tab:red' if v['sign'] > 0 else 'tab:blue'))
    ax.set_aspect('equal')
    ax.set_xlabel('x [m]')
    ax.set_ylabel('y [m]')
    ax.set_title('Fluctuating velocity at strain %.2f; vortices (swirling strength, outlined): %d'
                 % (series.strain.iloc[-1], len(found)))
    fig.tight_layout()
    written.append(os.path.join(out, 'fig6b.png'))
    fig.savefig(written[-1], dpi=150)
    plt.close(fig)

    fig, axs = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
    for ax, col, label in ((axs[0, 0], 'stressRatio', 'stress ratio tau/sigma [-]'),
                           (axs[0, 1], 'normalStress', 'normal stress [Pa]'),
                           (axs[1, 0], 'dilatancy', 'dilatancy h/h0 - 1 [-]'),
                           (axs[1, 1], 'mismatchOverV', 'left/right mismatch / V [-]')):
        if series[col].notna().any():
            ax.plot(series.strain, series[col], '-')
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    if series.mismatchOverV.notna().any():
        axs[1, 1].set_yscale('log')
    for ax in axs[1]:
        ax.set_xlabel('shear strain [-]')
    fig.suptitle('Shear, %s, N=%d, I=%g, positionStiffness=%g' % (params.get('setup', 'weakPeriodic'), params['nParticles'], params['inertial'], params['positionStiffness']))
    fig.tight_layout()
    written.append(os.path.join(out, 'series.png'))
    fig.savefig(written[-1], dpi=150)
    plt.close(fig)

    fig, axs = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    axs[0].plot(series.strain, series.nVortices, '.-', lw=0.5)
    axs[0].set_ylabel('vortices per frame [-]')
    axs[1].plot(series.strain, series.vortexDiameter, '.', ms=3)
    axs[1].set_ylabel('mean vortex diameter / d [-]')
    axs[1].set_xlabel('shear strain [-]')
    for ax in axs:
        ax.grid(alpha=0.3)
    axs[0].set_title('Vortices of the fluctuating velocity (swirling-strength census)')
    fig.tight_layout()
    written.append(os.path.join(out, 'vortices.png'))
    fig.savefig(written[-1], dpi=130)
    plt.close(fig)

    late = profile[profile.strain >= 0.5 * profile.strain.max()]
    mean = late.groupby('yOverH').vxOverV.agg(['mean', 'sem']).reset_index()
    fig, ax = plt.subplots(figsize=(5, 5))
    ax.errorbar(mean['mean'], mean.yOverH, xerr=mean['sem'], fmt='o-', label=params.get('setup', 'weakPeriodic'))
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
