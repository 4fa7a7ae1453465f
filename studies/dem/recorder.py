"""The frames of a shear run (dem.shear_run): what studies/run_shear_box.py records while it shears, and its tables.

A Recorder is called by a PyRunner (through dem.runners) every `recordEvery` steps. Each call is one frame:
  series       one row: strain, stresses, height, dilatancy, width, solid fraction, spins, kinetic energy, the disks
               present and lost, the weak box's coupling and boundary columns (NaN/empty where a set-up has none),
               the vortex count and size;
  profile      one row per height bin (NBINS): the mean horizontal velocity;
  side_profile the weak box only: one row per height bin, the mean vx of the left and of the right side's disks;
  vortex_rows  one row per vortex (vortices.frame_census of the velocity less its mean profile);
  field_rows   from P.fieldFrom on: one row per free disk.
studies/run_shear_box.py's docstring gives every column with its unit. At every frame the run's health is checked
(dem.health.RunHealth): a run that no longer is the experiment asked for stops there (health.RunStopped), as one
whose scene blew up does (RuntimeError); either way `stopped` is then True, the run's failure is its result.
A Recorder is pickled with the shear's checkpoints (dem.shear_run), without the run's parameters and the scene's
engines, which attach() gives back once the scene is loaded. write() writes its tables as CSV (write_csv).
"""
import os
import time

import numpy as np
from yade import O

from dem import health, measure, shear_box, vortices

NBINS = 10  # height bins of the velocity profile and of the sides' profile
NAN = float('nan')


def write_csv(path, rows, header, keys=None):
    """Rows (dicts) as a CSV file: `header` (comment lines, each starting with '#') first, then the keys (default:
    the first row's) and one line per row; floats with 9 significant digits."""
    with open(path, 'w') as f:
        f.write(header)
        keys = keys or (list(rows[0].keys()) if rows else [])
        f.write(','.join(keys) + '\n')
        for r in rows:
            f.write(','.join(('%.9g' % r[k]) if isinstance(r[k], float) else str(r[k]) for k in keys) + '\n')


class Recorder:
    """The frames of a shear run (a PyRunner calls it through dem.runners): series, profile, sides, vortices and
    (from P.fieldFrom) the particle field, with the run's health (dem.health) checked at every frame and progress
    printed every tenth of the records. P: the run's parameters (yade.params.table); d: the set-up's
    shear_box.Drive; dmean: the mean diameter [m]; total_steps: the shear's steps (for the progress line).
    stopped: True once a frame has stopped the run (its health check, or the scene blown up)."""

    def __init__(self, P, d, dmean, total_steps):
        self.P, self.d, self.dmean, self.total_steps = P, d, dmean, total_steps
        self.weak = P.setup == 'weakPeriodic'
        self.bi = shear_box.engine('boundary') if self.weak else None
        self.wp = shear_box.engine('weak') if self.weak else None
        self.series, self.profile, self.vortex_rows, self.side_profile, self.field_rows = [], [], [], [], []
        self.side_sums = {'left': [0.0] * NBINS, 'right': [0.0] * NBINS}
        self.side_counts = {'left': [0] * NBINS, 'right': [0] * NBINS}
        self.monitor = health.RunHealth(len(d.free), pressure=P.pressure if P.normalControl == 'servo' else None)
        self.seen_failures = 0
        self.stopped = False
        self.t_shear, self.iter0 = time.time(), O.iter

    def start(self):
        """The shear starts now (for the progress line)."""
        self.t_shear, self.iter0 = time.time(), O.iter

    def __getstate__(self):  # for a checkpoint: the parameters and the engines are given back by attach()
        return {k: v for k, v in self.__dict__.items() if k not in ('P', 'bi', 'wp')}

    def attach(self, P):
        """After unpickling: the run's parameters and the loaded scene's engines."""
        self.P = P
        self.bi = shear_box.engine('boundary') if self.weak else None
        self.wp = shear_box.engine('weak') if self.weak else None

    def _weak_columns(self, row, yb, height, gamma):
        P, bi, wp, velocity = self.P, self.bi, self.wp, self.d.velocity
        log = bi.failureLog
        for e in log[self.seen_failures:]:  # identifications whose primary failed, in order
            self.monitor.identification(e['iter'], e['status'], P.iterPeriod)
        if log and log[-1]['iter'] < O.iter - P.iterPeriod:
            self.monitor.identification(O.iter, 'ok', P.iterPeriod)  # identifications since then were clean
        self.seen_failures = len(log)
        counts = bi.failureCounts
        v_left = float(np.mean([O.bodies[i].state.vel[0] for i in bi.left])) if len(bi.left) else NAN
        v_right = float(np.mean([O.bodies[i].state.vel[0] for i in bi.right])) if len(bi.right) else NAN
        sums, cnt = self.side_sums, self.side_counts
        for side, sid in (('left', bi.left), ('right', bi.right)):  # side velocity by height bin
            for i in sid:
                s_ = O.bodies[i].state
                b_ = int((s_.pos[1] - yb) / height * NBINS)
                if 0 <= b_ < NBINS:
                    sums[side][b_] += s_.vel[0]
                    cnt[side][b_] += 1
        for b_ in range(NBINS):
            nl, nr = cnt['left'][b_], cnt['right'][b_]
            self.side_profile.append(dict(iter=O.iter, strain=gamma, bin=b_, yOverH=(b_ + 0.5) / NBINS,
                                          vLeftOverV=sums['left'][b_] / nl / velocity if nl else NAN,
                                          vRightOverV=sums['right'][b_] / nr / velocity if nr else NAN, nLeft=nl, nRight=nr))
            sums['left'][b_] = sums['right'][b_] = 0.0
            cnt['left'][b_] = cnt['right'][b_] = 0
        wp.measure()  # with contacts alone the engine measures them every diagnosticPeriod steps: now, for this frame
        row.update(work=wp.work, mismatch=wp.mismatch, mismatchOverV=wp.mismatch / velocity,
                   sideDifferenceOverV=(v_left - v_right) / velocity, nLeft=wp.nLeft,
                   nRight=wp.nRight, boundaryStatus=bi.status, usedMethod=bi.usedMethod, nIdentify=bi.nIdentify,
                   nFallback=bi.nFallback, primaryFailures=bi.nIdentify - counts['ok'], keptPrevious=int(bi.keptPrevious),
                   nSeamContacts=wp.nSeamContacts, nLostContacts=wp.nLostContacts, seamForceX=wp.seamForce[0],
                   seamForceY=wp.seamForce[1])

    def __call__(self):
        P, d, dmean, weak = self.P, self.d, self.dmean, self.weak
        yb, yt = d.layer_lines()
        height = yt - yb
        width = d.current_width()
        tau, sigma = d.stresses()
        x, y, r, vx, vy, m = shear_box.free_state(d)
        spins = np.array([O.bodies[i].state.angVel[2] for i in d.free])
        xc = d.xc  # free_state's x: the material's frame in the weak box, deskewed in the cell
        phi = measure.band_solid_fraction(y, r, height / 4, 3 * height / 4, width)
        # lost: out of the layer's height, or horizontally beyond the band a disk can hold. In the weak box a
        # disk may sit across the seam in a void between the images, where a periodic cell would have wrapped
        # it; only beyond 1.5 periods from the material's centre line is it away from the material.
        lost = int(np.sum((y < -dmean) | (y > height + dmean) | (np.abs(x - xc) > (1.5 if weak else 1.0) * width)))
        gamma = d.strain()
        row = dict(iter=O.iter, time=O.time, strain=gamma, shearStress=tau, normalStress=sigma,
                   stressRatio=tau / sigma if sigma else NAN, height=height, dilatancy=height / d.height0 - 1, width=width,
                   solidFraction=phi, meanSpin=float(spins.mean()), rmsSpin=float(np.sqrt((spins ** 2).mean())),
                   kineticEnergy=float(0.5 * np.sum(m * (vx ** 2 + vy ** 2))), nDisks=len(d.free), nLost=lost,
                   layerWraps=d.wraps, nRecuts=len(d.recuts))
        if weak:
            self._weak_columns(row, yb, height, gamma)
        else:
            row.update(work=NAN, mismatch=NAN, mismatchOverV=NAN, sideDifferenceOverV=NAN, nLeft=0, nRight=0, boundaryStatus='', usedMethod='',
                       nIdentify=0, nFallback=0, primaryFailures=0, keptPrevious=0, nSeamContacts=0, nLostContacts=0,
                       seamForceX=NAN, seamForceY=NAN)
        # vortices of the frame's velocity, less its mean profile, inside the layer (vortices.frame_census)
        if not (all(np.isfinite(a).all() for a in (x, y, vx, vy)) and 0 < width < 2 * d.width and 0 < height < 2 * d.height0):
            self.stopped = True
            raise RuntimeError('shear-box: the scene blew up at strain %.4g (non-finite positions or velocities, or the '
                               'width %g m / height %g m left (0, 2 x initial))' % (gamma, width, height))
        # too few disks inside gives an empty list, not an error: the count never stops a run
        found, _ = vortices.frame_census(x, y, vx, vy, dmean, (xc - width / 2, xc + width / 2, 0, height))
        for k, v in enumerate(found):
            self.vortex_rows.append(dict(iter=O.iter, strain=gamma, vortex=k, **{c: v[c] for c in vortices.FRAME_COLUMNS}))
        row.update(nVortices=len(found), vortexDiameter=float(np.mean([v['diameterOverD'] for v in found])) if found else NAN)
        self.series.append(row)
        try:
            self.monitor.check(row)
        except health.RunStopped:
            self.stopped = True
            raise
        if P.fieldFrom >= 0 and gamma >= P.fieldFrom:
            frame = len(self.series) - 1
            for k, i in enumerate(d.free):
                p_ = O.bodies[i].state.pos
                self.field_rows.append(dict(frame=frame, strain=gamma, id=i, x=float(p_[0]) - d.shifted.get(i, 0.0), y=float(p_[1]),
                                            xm=float(x[k]), ym=float(y[k]), vx=float(vx[k]), vy=float(vy[k])))
        k = np.clip((y / height * NBINS).astype(int), -1, NBINS)
        for b in range(NBINS):
            sel = k == b
            n = int(sel.sum())
            mean = float(vx[sel].mean()) if n else NAN
            self.profile.append(dict(iter=O.iter, strain=gamma, bin=b, yOverH=(b + 0.5) / NBINS, vx=mean, vxOverV=mean / d.velocity,
                                     count=n))
        if len(self.series) % max(1, P.records // 10) == 0:
            el = time.time() - self.t_shear
            frac = (O.iter - self.iter0) / self.total_steps
            print('shear-box [%s]: strain %.3f of %.3f, stress ratio %.3f, sigma %.3g Pa, %.0f s elapsed, about %.0f s left'
                  % (P.setup, gamma, P.strain, row['stressRatio'], sigma, el, el * (1 - frac) / max(frac, 1e-9)), flush=True)

    def write(self, out, head):
        """The recorded tables into the folder `out`: series.csv, profile.csv, sides.csv (weak box), vortices.csv and,
        with P.fieldFrom >= 0, fields.csv; each headed by the comment line(s) `head`."""
        write_csv(os.path.join(out, 'series.csv'), self.series, head)
        write_csv(os.path.join(out, 'profile.csv'), self.profile, head)
        if self.weak:
            write_csv(os.path.join(out, 'sides.csv'), self.side_profile, head)
        write_csv(os.path.join(out, 'vortices.csv'), self.vortex_rows, head, keys=['iter', 'strain', 'vortex'] + vortices.FRAME_COLUMNS)
        if self.P.fieldFrom >= 0:
            write_csv(os.path.join(out, 'fields.csv'), self.field_rows, head, keys=['frame', 'strain', 'id', 'x', 'y', 'xm', 'ym', 'vx', 'vy'])
