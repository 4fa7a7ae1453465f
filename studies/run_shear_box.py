"""Shear box study driver: compaction in YADE's periodic cell, then simple shear of the weak-periodic box.

Run alone:         scripts/yade-ext -n -x studies/run_shear_box.py [OUT_DIR [KEY=VALUE ...]]
                   (default OUT_DIR out/shear-box; KEY=VALUE overrides a parameter, e.g. strain=5)
Under yade-batch:  scripts/yade-ext-batch TABLE studies/run_shear_box.py (columns = the parameters below;
                   outputs then go to out/shear-box/<O.tags['d.id']>).
Parameters: nParticles, seed, strain (total shear strain), inertial (inertial number I = gdot d sqrt(rho/p)),
pressure [Pa], friction, iterPeriod (re-identification), toleranceInRadii (neighbourTolerance / mean radius),
stiffness and positionStiffness (WeakPeriodicEngine; positionStiffness 0 = the paper's velocity-only
coupling), records (number of output frames).

Writes tidy CSV (pandas reads them; comment lines start with '#'):
  series.csv    one row per frame: strain, stresses [Pa] (thickness t = nominal mean diameter), stressRatio,
                height (between the driven layers), width (WeakPeriodicEngine.width: distance between
                the left and right boundary lines at equal height) [m], solidFraction, weak-periodic work [W] and mismatch [m/s] (also / V),
                kinetic energy [J], disks counted, boundary status/method/fallback and failure counts
  profile.csv   one row per frame and height bin: mean horizontal velocity [m/s]
  events.csv    one row per boundary identification that did not end 'ok' with the primary method
  particles.csv, boundary.csv   final snapshot (positions, radii, velocities, spins; contour and segments)
  params.json   parameters, compaction result, YADE version, git commit
"""
import json
import math
import os
import subprocess
import sys
import time

from yade import O, utils
from yade.utils import readParamsFromTable
from yade.wrapper import PyRunner
import yade.config

import shear_box
import snapshots

readParamsFromTable(nParticles=400, seed=1, strain=1.0, inertial=1e-2, pressure=1e5, friction=0.5,
                    iterPeriod=100, toleranceInRadii=0.3, stiffness=0.05, positionStiffness=0.0, records=100,
                    noTableOk=True)
import yade.params.table as _table  # noqa: E402
for _arg in sys.argv[2:]:  # command-line overrides: KEY=VALUE after OUT_DIR
    _key, _, _value = _arg.partition('=')
    if not hasattr(_table, _key):
        raise ValueError('unknown parameter %r (known: %s)' % (_key, ', '.join(sorted(k for k in vars(_table) if not k.startswith('_')))))
    setattr(_table, _key, type(getattr(_table, _key))(eval(_value)))
from yade.params.table import (nParticles, seed, strain, inertial, pressure, friction, iterPeriod,  # noqa: E402
                               toleranceInRadii, stiffness, positionStiffness, records)

if len(sys.argv) > 1:
    out = sys.argv[1]
elif os.environ.get('PARAM_TABLE') and 'd.id' in O.tags.keys():
    out = os.path.join('out', 'shear-box', O.tags['d.id'])
else:
    out = os.path.join('out', 'shear-box')
os.makedirs(out, exist_ok=True)
t_start = time.time()
radius = 1e-3
print('shear-box: compacting %d disks to %.3g Pa ...' % (nParticles, pressure), flush=True)
comp = shear_box.compact_periodic(nParticles, radius=radius, seed=seed, pressure=pressure, friction=friction)
ids = comp['ids']
print('shear-box: compacted in %.1f s: p = %.4g Pa, solid fraction %.4f, %d steps'
      % (time.time() - t_start, comp['pressure'], comp['solidFraction'], comp['iters']), flush=True)
shear_box.to_box(ids)
rmean = sum(O.bodies[i].shape.radius for i in ids) / len(ids)
thickness = comp['thickness']
height0 = comp['height']
density = O.materials[0].density
gamma_dot = inertial / (2 * rmean * math.sqrt(density / pressure))
velocity = 0.5 * gamma_dot * height0
bi, wp, driver = shear_box.build_weak_periodic_box(ids, velocity, toleranceInRadii * rmean, iter_period=iterPeriod,
                                                   stiffness=stiffness, position_stiffness=positionStiffness, damping=0.0)
O.dt = 0.5 * utils.PWaveTimeStep()
total_steps = int(math.ceil(strain / gamma_dot / O.dt))
record_every = max(1, total_steps // records)
series, profile, events = [], [], []
NBINS = 10
state = dict(lastEvent=0)


def top_bottom_forces():
    top, bottom = shear_box._drive_state['top'], shear_box._drive_state['bottom']
    fx_top = sum(O.forces.f(i)[0] for i in top)
    fy_top = sum(O.forces.f(i)[1] for i in top)
    fx_bot = sum(O.forces.f(i)[0] for i in bottom)
    fy_bot = sum(O.forces.f(i)[1] for i in bottom)
    return fx_top, fy_top, fx_bot, fy_bot


def record():
    top, bottom = shear_box._drive_state['top'], shear_box._drive_state['bottom']
    y_top = sum(O.bodies[i].state.pos[1] for i in top) / len(top)
    y_bot = sum(O.bodies[i].state.pos[1] for i in bottom) / len(bottom)
    width, height = wp.width, y_top - y_bot
    fx_top, fy_top, fx_bot, fy_bot = top_bottom_forces()
    area = width * thickness
    tau = 0.5 * (-fx_top + fx_bot) / area       # grains resist the top's +V and the bottom's -V
    sigma = 0.5 * (fy_top - fy_bot) / area      # compression positive
    contour = [O.bodies[i].state.pos for i in bi.boundary]
    poly = 0.5 * sum(contour[k][0] * contour[(k + 1) % len(contour)][1] - contour[(k + 1) % len(contour)][0] * contour[k][1]
                     for k in range(len(contour)))
    on = set(bi.boundary)
    solid = sum(math.pi * O.bodies[i].shape.radius ** 2 * (0.5 if i in on else 1.0) for i in ids) / poly
    n_alive = sum(1 for i in ids if O.bodies[i] is not None)
    gamma = 2 * velocity * (O.time - time0) / height0
    counts = bi.failureCounts
    series.append(dict(iter=O.iter, time=O.time, strain=gamma, shearStress=tau, normalStress=sigma,
                       stressRatio=tau / sigma if sigma else float('nan'), height=height, width=width,
                       solidFraction=solid, work=wp.work, mismatch=wp.mismatch, mismatchOverV=wp.mismatch / velocity,
                       kineticEnergy=utils.kineticEnergy(), nDisks=n_alive, nLeft=wp.nLeft, nRight=wp.nRight,
                       boundaryStatus=bi.status, usedMethod=bi.usedMethod, nIdentify=bi.nIdentify,
                       nFallback=bi.nFallback, primaryFailures=bi.nIdentify - counts['ok']))
    # velocity profile in NBINS height bins between the driven lines
    sums, cnt = [0.0] * NBINS, [0] * NBINS
    for i in ids:
        s = O.bodies[i].state
        k = int((s.pos[1] - y_bot) / height * NBINS)
        if 0 <= k < NBINS:
            sums[k] += s.vel[0]
            cnt[k] += 1
    for k in range(NBINS):
        profile.append(dict(iter=O.iter, strain=gamma, bin=k, yOverH=(k + 0.5) / NBINS,
                            vx=sums[k] / cnt[k] if cnt[k] else float('nan'), vxOverV=(sums[k] / cnt[k] / velocity) if cnt[k] else float('nan'),
                            count=cnt[k]))
    n_fail = bi.nIdentify - counts['ok']
    if n_fail > state['lastEvent']:
        events.append(dict(iter=O.iter, strain=gamma, primaryStatus=bi.primaryStatus, status=bi.status,
                           usedMethod=bi.usedMethod, keptPrevious=int(bi.keptPrevious), failuresSoFar=n_fail))
        state['lastEvent'] = n_fail
    if len(series) % max(1, records // 10) == 0:
        el = time.time() - t_shear
        frac = (O.iter - iter0) / total_steps
        print('shear-box: strain %.3f of %.3f, stress ratio %.3f, mismatch/V %.2e, %.0f s elapsed, about %.0f s left'
              % (gamma, strain, series[-1]['stressRatio'], wp.mismatch / velocity, el, el * (1 - frac) / max(frac, 1e-9)),
              flush=True)


globals()['record'] = record
O.engines = O.engines + [PyRunner(command='record()', iterPeriod=record_every, label='recorder')]
print('shear-box: V = %.4g m/s, shear rate %.4g 1/s, dt %.3g s, %d steps, record every %d'
      % (velocity, gamma_dot, O.dt, total_steps, record_every), flush=True)
t_shear, time0, iter0 = time.time(), O.time, O.iter
O.run(total_steps, True)
wall = time.time() - t_shear


def write_csv(path, rows, header):
    with open(path, 'w') as f:
        f.write(header)
        if rows:
            keys = list(rows[0].keys())
            f.write(','.join(keys) + '\n')
            for r in rows:
                f.write(','.join(('%.9g' % r[k]) if isinstance(r[k], float) else str(r[k]) for k in keys) + '\n')


head = ('# shear box (weak periodic sides), N=%d, V=%.6g m/s, thickness t=%.6g m, YADE %s\n'
        % (nParticles, velocity, thickness, yade.config.version))
write_csv(os.path.join(out, 'series.csv'), series, head)
write_csv(os.path.join(out, 'profile.csv'), profile, head)
if not events:
    events = [dict(iter=-1, strain=float('nan'), primaryStatus='none', status='none', usedMethod='', keptPrevious=0,
                   failuresSoFar=0)]
write_csv(os.path.join(out, 'events.csv'), events, head)
st = shear_box._drive_state
snapshots.write(out, ids, {'final': bi}, extra_roles={'final': {'drivenTop': sorted(st['top']), 'drivenBottom': sorted(st['bottom']),
                                                               'weakLeft': list(wp.leftIds), 'weakRight': list(wp.rightIds)}})


def git_commit():
    try:
        return subprocess.run(['git', 'rev-parse', 'HEAD'], capture_output=True, text=True,
                              cwd=os.path.dirname(os.path.abspath(shear_box.__file__))).stdout.strip()
    except OSError:
        return ''


with open(os.path.join(out, 'params.json'), 'w') as f:
    json.dump(dict(nParticles=nParticles, seed=seed, strain=strain, inertial=inertial, pressure=pressure,
                   friction=friction, iterPeriod=iterPeriod, toleranceInRadii=toleranceInRadii, stiffness=stiffness,
                   positionStiffness=positionStiffness,
                   records=records, velocity=velocity, shearRate=gamma_dot, dt=O.dt, steps=total_steps,
                   thickness=thickness, compaction={k: v for k, v in comp.items() if k != 'ids'},
                   wallSeconds=wall, yadeVersion=yade.config.version, commit=git_commit(),
                   params=O.tags['params'] if 'params' in O.tags.keys() else ''), f, indent=1)
print('shear-box: done in %.0f s (shear %.0f s); results in %s' % (time.time() - t_start, wall, out), flush=True)
