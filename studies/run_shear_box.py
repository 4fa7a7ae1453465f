"""Shear study driver: compaction in YADE's periodic cell, then simple shear in one of three set-ups.

Run alone:         scripts/yade-ext -n -x studies/run_shear_box.py [OUT_DIR [KEY=VALUE ...]]
                   (default OUT_DIR out/shear-box; KEY=VALUE overrides a parameter, e.g. strain=5)
Under yade-batch:  scripts/yade-ext-batch TABLE studies/run_shear_box.py (columns = the parameters below;
                   outputs then go to out/shear-box/<description>).
Parameters (defaults in readParamsFromTable below):
  setup             weakPeriodic (the paper's box), periodicCell (reference a), walls (reference b)
  nParticles, seed  packing (radii uniform in 1 mm * (1 +- polydispersity)); the same seed gives the same packing
                    in every set-up; young [Pa], density [kg/m3] of the disks
  strain            total shear strain; inertial: inertial number I = gdot d sqrt(rho/p)
  pressure [Pa]     compaction pressure, and the normal stress the servo holds
  normalControl     servo (top layer / cell height servo-controlled to `pressure`) or fixed
  servoGain         fraction of the servo's stability bound (shear_box.Drive.gain): the top (cell height) moves at
                    dh/dt = g * gdot * h * (sigma/pressure - 1), g = servoGain * bound, capped at gdot * h / 2;
                    servoPeriod: steps between servo updates, 0: automatic
                    (the longest period, at most 20, that allows a gain of about 2)
  friction, damping (NewtonIntegrator), layerDepthInRadii (depth of the driven layers / mean radius)
  iterPeriod        re-identification period [steps]; toleranceInRadii: neighbourTolerance / mean radius;
  moveTrigger       BoundaryIdentifier.moveTrigger: also re-identify when a boundary disk has moved more than this
                    fraction of its radius since the last identification (0, the default: off; iterPeriod then stays
                    the longest interval); moveReference: BoundaryIdentifier.moveReference, absolute (the default) or
                    neighbours (each boundary disk's move relative to the next one along the contour, so that the driven
                    layers' imposed translation triggers nothing); moveFraction: BoundaryIdentifier.moveFraction, the
                    share of the contour's disks that must have moved that far (0, the default: any one)
  method, fallback  BoundaryIdentifier's (fallback '' or none: no secondary method)
  coupling          WeakPeriodicEngine.coupling: contact (the default: contacts with the opposite layer's images,
                    period = the compaction cell's width), velocity (the paper's eq. 7) or contact+velocity
  stiffness, positionStiffness, vertical   WeakPeriodicEngine's velocity coupling (positionStiffness 0: the paper's
                    velocity-only coupling; vertical 1, the default here: also couple vy, see docs/shear-box.md for why);
                    with coupling=contact only `stiffness` matters, and only in contact+velocity
  sideKick          test aid: after the first identification the right side's disks get vx += sideKick * V,
                    a left/right mismatch that the weak periodic coupling must remove (0: off)
  records           number of output frames; variant: a free label that studies/compare_shear.py groups by
  fieldFrom         shear strain from which every frame's particle field goes to fields.csv (< 0, the default: none)
  packing           '' (compact nParticles disks in YADE's periodic cell) or FILE.csv: start from a packing of your own
                    (columns x, y, r in metres; at least 50 disks, 2D, finite): the driven layers are cut from its
                    top and bottom, its sides are coupled with the period at which its side images just touch
                    (setup weakPeriodic or walls; nParticles, seed, polydispersity are then unused)
  recutOverhang     weak box with contacts: re-cut (dem.recut) when a side overhangs the straight seam by this
                    fraction of the period, in (0, 0.4]; 0: never (the pure box, whose seam tilts with the layer)
  consolidationStrain  the consolidation gives up (RuntimeError) after the steps in which the servo could change the
                    height by about half this strain (shear_box.consolidate's max_strain; default 2)
Every run is first consolidated at `pressure` with no shear (shear_box.consolidate); strain and dilatancy count
from there. Resuming: a run saves a checkpoint into OUT_DIR (checkpoint-ITER.yade.gz, the scene, and
checkpoint-ITER.pickle, the driver's state) when its shear starts and every CHECKPOINT_SECONDS (30 min; the
environment variable SHEAR_BOX_CHECKPOINT_SECONDS sets another) of wall time after; started again into the same
OUT_DIR with the same parameters, it resumes from the latest one instead of compacting and consolidating again
(params.json's resumedAt lists the iterations it resumed at, and its times add up the work kept). A resumed run is
a continuation of the same experiment but not bit for bit the uninterrupted one: YADE rebuilds its collider and
interaction order on loading, and the round-off that changes grows in a dense packing
(studies/benchmarks/resume-divergence-2026-12-15.txt). The checkpoints are removed once the run ends.
A mistake in the parameters or the packing: one line on stderr, exit code 2. A run that stops (more
than 1 % of its disks lost, dem.health) or breaks down: what was recorded is written, exit code 1.

Writes tidy CSV (pandas reads them; comment lines start with '#'):
  series.csv    one row per frame: strain, stresses [Pa] (thickness t = nominal mean diameter), stressRatio,
                height (between the driven layers' mean lines; cell: cell height) [m], dilatancy (height/height0 - 1),
                width [m] (weakPeriodic: the images' period with contacts, else WeakPeriodicEngine.width; walls: wall
                gap; cell: cell width),
                solidFraction (covered fraction of the central half of the height, over the layer's width),
                meanSpin, rmsSpin [rad/s] (free disks), kineticEnergy [J] (free disks, box frame), nRecuts (re-cuts so far), nDisks (free
                disks present), nLost (free disks outside the layer: above or below it, or more than a width from the centre
                line, 1.5 periods in the weak box, where a disk may sit across the seam in a void of the images), weak-periodic work [W], mismatch [m/s] and
                mismatch/V (RMS over the coupled disks, WeakPeriodicEngine.mismatch), sideDifferenceOverV (mean vx of
                the left side minus that of the right side, over V), boundary status/method/fallback/failure counts (NaN/empty where a set-up has none),
                nVortices and vortexDiameter (mean, in mean diameters), nSeamContacts, nLostContacts (cumulative) and
                seamForceX/Y [N] (the seam contacts' total force on the left layer; 0/NaN without contacts).
                Positions x are in the material's frame in the weak box (measure.material_frame: each height band
                shifted back to the centre) and deskewed in the cell, so windows and nLost refer to a rectangle
  profile.csv   one row per frame and height bin: mean horizontal velocity [m/s] and over V
  vortices.csv  one row per vortex per frame (vortices.frame_census: the census of the frame's velocity less its
                mean profile): iter, strain, vortex, centre x, y [m], diameter [m], diameterOverD, sign (+1
                counter-clockwise), circulation [m^2/s], area [m^2]
  sides.csv     weakPeriodic only: one row per frame and height bin: mean vx / V of the left and of the right
                side's coupled disks in that bin (the left/right mismatch of the mean flow)
  events.csv    one row per boundary identification whose primary method failed (event 'identification': failure
                kind, final status, method used, action taken: fallback, keptPrevious, keptSides) and per re-cut
                (event 'recut': the disks moved each way, the contacts handed over, nMoved and movedIds)
  particles.csv, boundary.csv   final snapshot (positions, radii, velocities, spins; contour and segments)
  fields.csv    with fieldFrom >= 0: one row per free disk per frame from that strain on: frame, strain, id, x, y
                (positions as YADE holds them, never wrapped: displacements between frames are differences),
                xm (x in the material frame, as in series.csv), ym, vx, vy [m, m/s]
  params.json   parameters, compaction and consolidation results, YADE version, git commit; failure and
                strainReached (a run that breaks down still writes what it recorded, then exits with an error);
                status ('ok', 'degraded' or 'failed') and statusReason (dem.health); nRecuts
"""
import json
import math
import os
import pickle
import re
import sys
import time

import numpy as np
from yade import O
from yade.utils import readParamsFromTable
from yade.wrapper import PyRunner
import yade.config

from dem import cli
from dem import shear_box
from dem import packing
from dem import measure
from dem import snapshots
from dem import vortices
from dem import health
from dem import runners
def write_csv(path, rows, header, keys=None):
    with open(path, 'w') as f:
        f.write(header)
        keys = keys or (list(rows[0].keys()) if rows else [])
        f.write(','.join(keys) + '\n')
        for r in rows:
            f.write(','.join(('%.9g' % r[k]) if isinstance(r[k], float) else str(r[k]) for k in keys) + '\n')


NBINS = 10  # height bins of the velocity profile and of the sides' profile
NAN = float('nan')


def read_parameters(argv):
    """The run's parameters (yade.params.table, from readParamsFromTable and the KEY=VALUE overrides of argv),
    checked: ValueError naming the parameter; a packing of one's own is read and checked here too, before
    anything runs."""
    readParamsFromTable(setup='weakPeriodic', nParticles=400, seed=1, polydispersity=0.3, young=1e8, density=2600.0, strain=1.0, inertial=1e-2, pressure=1e5,
                        normalControl='servo', servoGain=0.5, servoPeriod=0, variant='', friction=0.5, damping=0.0, layerDepthInRadii=3.0,
                        iterPeriod=100, coupling='contact', method='mostRight', fallback='smallestDeviation', toleranceInRadii=0.3, stiffness=0.05, positionStiffness=0.001, vertical=1, sideKick=0.0, records=100, packing='', fieldFrom=-1.0,
                        recutOverhang=0.25, moveTrigger=0.0, moveReference='absolute', moveFraction=0.0,
                        consolidationStrain=2.0, noTableOk=True)
    import yade.params.table as P  # noqa: E402
    cli.apply_overrides(P, argv[2:])
    if P.setup not in shear_box.SETUPS:
        raise ValueError("setup must be one of %s, got %r" % (", ".join(shear_box.SETUPS), P.setup))
    if P.normalControl not in ('servo', 'fixed'):
        raise ValueError("normalControl must be 'servo' or 'fixed', got %r" % P.normalControl)
    for _name in ('strain', 'inertial', 'records', 'nParticles', 'pressure', 'young', 'density', 'layerDepthInRadii',
                  'consolidationStrain'):
        if not getattr(P, _name) > 0:
            raise ValueError('%s must be > 0, got %r' % (_name, getattr(P, _name)))
    if not (P.recutOverhang == 0 or 0 < P.recutOverhang <= 0.4):
        raise ValueError('recutOverhang must be 0 (never re-cut) or in (0, 0.4] periods, got %r' % P.recutOverhang)
    for _name, _lo, _hi in (('servoGain', 0, 1), ('polydispersity', 0, 0.99), ('friction', 0, 10), ('damping', 0, 0.99),
                            ('toleranceInRadii', 0, 10), ('stiffness', 0, 0.25), ('positionStiffness', 0, 0.25)):
        if not _lo <= getattr(P, _name) <= _hi or (_name == 'servoGain' and P.servoGain == 0):
            raise ValueError('%s must be in %s%g, %g], got %r' % (_name, '(' if _name == 'servoGain' else '[', _lo, _hi, getattr(P, _name)))
    if not 0 <= P.moveTrigger <= 10:
        raise ValueError('moveTrigger must be in [0, 10] radii (0: off), got %r' % P.moveTrigger)
    if P.moveReference not in ('absolute', 'neighbours'):
        raise ValueError("moveReference must be 'absolute' or 'neighbours', got %r" % P.moveReference)
    if not 0 <= P.moveFraction < 1:
        raise ValueError('moveFraction must be in [0, 1) (0: any one boundary disk), got %r' % P.moveFraction)
    if P.servoPeriod < 0 or P.iterPeriod < 1:
        raise ValueError('servoPeriod must be >= 0 (0: automatic) and iterPeriod >= 1, got %r, %r' % (P.servoPeriod, P.iterPeriod))
    if P.method not in ('mostRight', 'smallestDeviation') or P.fallback not in ('', 'none', 'mostRight', 'smallestDeviation') \
            or P.fallback == P.method:
        raise ValueError("method must be mostRight or smallestDeviation and fallback none or the other one, got %r, %r"
                         % (P.method, P.fallback))
    if P.coupling not in shear_box.COUPLINGS:
        raise ValueError('coupling must be one of %s, got %r' % (', '.join(shear_box.COUPLINGS), P.coupling))
    if P.sideKick and P.setup != 'weakPeriodic':
        raise ValueError('sideKick needs setup=weakPeriodic')
    if P.packing:
        if P.setup == 'periodicCell':
            raise ValueError('packing=FILE needs setup=weakPeriodic or walls: a packing of its own is not periodic in height')
        packing.read_packing(P.packing, tolerance_in_radii=P.toleranceInRadii,  # a packing that cannot be used
                             layer_depth_in_radii=P.layerDepthInRadii)  # fails here, before anything runs
    return P


def prepare(P, t_start):
    """The packing (P.packing, or compacted in the periodic cell), the set-up built on it (shear_box.build) and
    consolidated at P.pressure with no shear. Returns dict(comp, drive, consolidation, shearRate [1/s],
    meanDiameter [m])."""
    radius = 1e-3
    if P.packing:
        comp = packing.load_packing(P.packing, young=P.young, friction=P.friction, density=P.density,
                                    tolerance_in_radii=P.toleranceInRadii, layer_depth_in_radii=P.layerDepthInRadii)
        print('shear-box [%s]: %d disks from %s, period %.6g m (the images just touch), solid fraction %.4f'
              % (P.setup, len(comp['ids']), P.packing, comp['width'], comp['solidFraction']), flush=True)
    else:
        print('shear-box [%s]: compacting %d disks to %.3g Pa ...' % (P.setup, P.nParticles, P.pressure), flush=True)
        comp = packing.compact_periodic(P.nParticles, radius=radius, rel_fuzz=P.polydispersity, seed=P.seed, young=P.young,
                                          density=P.density, pressure=P.pressure, friction=P.friction)
        print('shear-box [%s]: compacted in %.1f s: p = %.4g Pa, solid fraction %.4f, %d steps'
              % (P.setup, time.time() - t_start, comp['pressure'], comp['solidFraction'], comp['iters']), flush=True)
    ids = comp['ids']
    P.nParticles = len(ids)
    rmean = sum(O.bodies[i].shape.radius for i in ids) / len(ids)
    dmean = 2 * rmean
    density = O.materials[0].density
    gamma_dot = P.inertial / (dmean * math.sqrt(density / P.pressure))
    O.dt = 0.5 * __import__('yade').utils.PWaveTimeStep()  # before build: the servo's period depends on it
    d = shear_box.build(P.setup, ids, comp, gamma_dot, layer_depth=P.layerDepthInRadii * rmean,
                        normal_stress=P.pressure if P.normalControl == 'servo' else None, servo_gain=P.servoGain, servo_period=P.servoPeriod,
                        tolerance=P.toleranceInRadii * rmean, iter_period=P.iterPeriod, method=P.method,
                        fallback='' if P.fallback in ('', 'none') else P.fallback, stiffness=P.stiffness,
                        position_stiffness=P.positionStiffness, damping=P.damping, vertical=bool(P.vertical),
                        coupling=P.coupling, recut_overhang=P.recutOverhang or None, move_trigger=P.moveTrigger,
                        move_reference=P.moveReference, move_fraction=P.moveFraction)
    # consolidation: the same normal stress with no shear first, at the rate scale of I = 1e-2 at the least
    t_cons = time.time()
    cons = shear_box.consolidate(d, P.pressure, max(gamma_dot, 1e-2 / (dmean * math.sqrt(density / P.pressure))),
                                 max_strain=P.consolidationStrain)
    print('shear-box [%s]: consolidated at %.4g Pa in %d steps (%.0f s): solid fraction %.4f, height %.4g m'
          % (P.setup, cons['normalStress'], cons['steps'], time.time() - t_cons, cons['solidFraction'], cons['height']), flush=True)
    return dict(comp=comp, drive=d, consolidation=cons, shearRate=gamma_dot, meanDiameter=dmean)


class Recorder:
    """The frames of a shear run (a PyRunner calls it through dem.runners): series, profile, sides, vortices and
    (from P.fieldFrom) the particle field, with the run's health (dem.health) checked at every frame and progress
    printed every tenth of the records."""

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
        self.t_shear, self.iter0 = time.time(), O.iter

    def start(self):
        """The shear starts now (for the progress line)."""
        self.t_shear, self.iter0 = time.time(), O.iter

    def __getstate__(self):  # for a checkpoint: the parameters and the engines are restored by resume()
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
            raise RuntimeError('shear-box: the scene blew up at strain %.4g (non-finite positions or velocities, or the '
                               'width %g m / height %g m left (0, 2 x initial))' % (gamma, width, height))
        # too few disks inside gives an empty list, not an error: the count never stops a run
        found, _ = vortices.frame_census(x, y, vx, vy, dmean, (xc - width / 2, xc + width / 2, 0, height))
        for k, v in enumerate(found):
            self.vortex_rows.append(dict(iter=O.iter, strain=gamma, vortex=k, **{c: v[c] for c in vortices.FRAME_COLUMNS}))
        row.update(nVortices=len(found), vortexDiameter=float(np.mean([v['diameterOverD'] for v in found])) if found else NAN)
        self.series.append(row)
        self.monitor.check(row)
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


# wall time between two checkpoints of a shear [s]; the environment variable SHEAR_BOX_CHECKPOINT_SECONDS sets another
CHECKPOINT_SECONDS = float(os.environ.get('SHEAR_BOX_CHECKPOINT_SECONDS', 1800.0))


def simple_params(P):
    """The run's parameters as a plain dict (the ones params.json lists)."""
    return {k: getattr(P, k) for k in sorted(vars(P)) if not k.startswith('_') and isinstance(getattr(P, k), (int, float, str))}


def checkpoints(out):
    """[(iteration, scene file, state file)] of the complete checkpoints in `out`, the latest last (a state file
    is written after its scene, so its presence marks a complete checkpoint)."""
    found = []
    for name in os.listdir(out):
        m = re.fullmatch(r'checkpoint-(\d+)\.pickle', name)
        scene = os.path.join(out, 'checkpoint-%s.yade.gz' % m.group(1)) if m else None
        if m and os.path.exists(scene):
            found.append((int(m.group(1)), scene, os.path.join(out, name)))
    return sorted(found)


def remove_checkpoints(out, keep=None):
    """Deletes the checkpoint files in `out`, but those of iteration `keep`."""
    for name in os.listdir(out):
        m = re.fullmatch(r'checkpoint-(\d+)\.(pickle|yade\.gz|tmp)', name)
        if m and (keep is None or int(m.group(1)) != keep):
            os.remove(os.path.join(out, name))


class Checkpointer:
    """Saves the shear's scene and the driver's state (the preparation's results, the Recorder's frames, the shear's
    step count and times) into `out` as checkpoint-ITER.*, then removes the older ones. A PyRunner calls it every
    CHECKPOINT_SECONDS of wall time; shear() once when the shear starts."""

    def __init__(self, out, P, given, prep, rec, state):
        self.out, self.P, self.given, self.prep, self.rec, self.state = out, P, given, prep, rec, state
        self.t0, self.cpu0 = time.time(), time.process_time()  # the start of this process's share of the shear

    def times(self):
        """The shear's wall and CPU seconds so far, earlier processes' kept work included."""
        return (self.state['wallSeconds'] + time.time() - self.t0, self.state['cpuSeconds'] + time.process_time() - self.cpu0)

    def __call__(self):
        it = O.iter
        O.save(os.path.join(self.out, 'checkpoint-%d.yade.gz' % it))
        wall, cpu = self.times()
        state = dict(self.state, wallSeconds=wall, cpuSeconds=cpu)
        tmp = os.path.join(self.out, 'checkpoint-%d.tmp' % it)
        with open(tmp, 'wb') as f:
            pickle.dump(dict(params=self.given, iter=it, prep=self.prep, recorder=self.rec, shear=state), f)
        os.replace(tmp, os.path.join(self.out, 'checkpoint-%d.pickle' % it))
        remove_checkpoints(self.out, keep=it)
        print('shear-box [%s]: checkpoint at step %d (strain %.4g)' % (self.P.setup, it, self.prep['drive'].strain()), flush=True)


def resume(out, P, given):
    """The latest checkpoint in `out` of a run with these parameters (`given`: simple_params(P) as read, before
    the preparation sets any), loaded: the scene into O, and
    (prep, Recorder, shear state) for shear(). None when there is none; checkpoints of other parameters are
    removed, with a line saying so."""
    found = checkpoints(out)
    if not found:
        return None
    it, scene, state_file = found[-1]
    with open(state_file, 'rb') as f:
        saved = pickle.load(f)
    if saved['params'] != given or saved['iter'] != it:
        print('shear-box [%s]: the checkpoint in %s is of other parameters: starting over' % (P.setup, out), flush=True)
        remove_checkpoints(out)
        return None
    O.load(scene)
    if O.iter != it:
        raise RuntimeError('checkpoint %s holds step %d, its state step %d' % (scene, O.iter, it))
    prep, rec = saved['prep'], saved['recorder']
    d = prep['drive']
    d.attach()
    rec.attach(P)
    P.nParticles = len(prep['comp']['ids'])
    calls = {'servo': d.step, 'wrap': d.wrap, 'recut': d.recut, 'recorder': rec}  # the PyRunners' callables
    for e in O.engines:
        if isinstance(e, PyRunner) and e.label != 'checkpoint':
            if e.label not in calls:
                raise RuntimeError('checkpoint %s: a PyRunner labelled %r that this driver does not know' % (scene, e.label))
            e.command = runners.command(calls[e.label])
    state = saved['shear']
    state['resumedAt'] = state.get('resumedAt', []) + [it]
    print('shear-box [%s]: resumed from the checkpoint at step %d (strain %.4g of %.4g)' % (P.setup, it, d.strain(), P.strain), flush=True)
    return prep, rec, state


def shear(P, given, prep, out, resumed=None):
    """Shears the consolidated set-up to P.strain, recording P.records frames, with checkpoints in `out` (which record
    `given`, the parameters as read, to be compared when resuming); or, with
    `resumed` (resume()'s Recorder and shear state), goes on from a loaded checkpoint. Returns dict(recorder, steps,
    recordEvery, wallSeconds, cpuSeconds, failure ('' or the one-line cause of a breakdown), strainReached, resumedAt)."""
    d, gamma_dot = prep['drive'], prep['shearRate']
    if resumed is None:
        total_steps = int(math.ceil(P.strain / gamma_dot / O.dt))
        record_every = max(1, total_steps // P.records)
        rec = Recorder(P, d, prep['meanDiameter'], total_steps)
        if P.sideKick:
            O.step()  # the first identification finds the sides
            for i in rec.bi.right:
                O.bodies[i].state.vel += __import__('yade').Vector3(P.sideKick * d.velocity, 0, 0)
        state = dict(totalSteps=total_steps, recordEvery=record_every, iterStart=O.iter, wallSeconds=0.0, cpuSeconds=0.0, resumedAt=[])
        O.engines = O.engines + [PyRunner(command=runners.command(rec), iterPeriod=record_every, label='recorder')]
        print('shear-box [%s]: V = %.4g m/s, shear rate %.4g 1/s, dt %.3g s, %d steps, record every %d'
              % (P.setup, d.velocity, gamma_dot, O.dt, total_steps, record_every), flush=True)
    else:
        rec, state = resumed
    ck = Checkpointer(out, P, given, prep, rec, state)
    runner = [e for e in O.engines if isinstance(e, PyRunner) and e.label == 'checkpoint']
    if runner:
        runner[0].command = runners.command(ck)
    else:
        O.engines = O.engines + [PyRunner(command=runners.command(ck), realPeriod=CHECKPOINT_SECONDS, label='checkpoint')]
        ck()  # the preparation is never repeated
    rec.start()
    rec.iter0, rec.total_steps = O.iter, state['iterStart'] + state['totalSteps'] - O.iter  # the progress line: this process's part
    failure = ''
    try:
        O.run(state['iterStart'] + state['totalSteps'] - O.iter, True)
    except RuntimeError as e:  # the set-up broke down: what was recorded up to then is written, then the run fails
        failure = str(e).strip().splitlines()[-1] if str(e).strip() else type(e).__name__
        rec.monitor.status = 'failed'
    wall, cpu = ck.times()
    if not failure and rec.series[-1]['iter'] != O.iter:
        rec()  # the last frame is at the final strain
    return dict(recorder=rec, steps=state['totalSteps'], recordEvery=state['recordEvery'], wallSeconds=wall, cpuSeconds=cpu,
                failure=failure, strainReached=rec.series[-1]['strain'] if rec.series else 0.0, resumedAt=state['resumedAt'])


def write_results(out, P, prep, run):
    """The run's files (see the module docstring) into `out`."""
    d, comp, rec, dmean = prep['drive'], prep['comp'], run['recorder'], prep['meanDiameter']
    head = ('# shear %s, N=%d, V=%.6g m/s, thickness t=%.6g m, mean diameter %.6g m, YADE %s\n'
            % (P.setup, P.nParticles, d.velocity, comp['thickness'], dmean, yade.config.version))
    write_csv(os.path.join(out, 'series.csv'), rec.series, head)
    write_csv(os.path.join(out, 'profile.csv'), rec.profile, head)
    if rec.weak:
        write_csv(os.path.join(out, 'sides.csv'), rec.side_profile, head)
    write_csv(os.path.join(out, 'vortices.csv'), rec.vortex_rows, head, keys=['iter', 'strain', 'vortex'] + vortices.FRAME_COLUMNS)
    write_csv(os.path.join(out, 'events.csv'), d.events(), head,
              keys=['iter', 'strain', 'event', 'primaryStatus', 'status', 'usedMethod', 'action', 'keptPrevious', 'nMoved', 'movedIds'])
    if P.fieldFrom >= 0:
        write_csv(os.path.join(out, 'fields.csv'), rec.field_rows, head, keys=['frame', 'strain', 'id', 'x', 'y', 'xm', 'ym', 'vx', 'vy'])
    roles = {'drivenTop': list(d.top), 'drivenBottom': list(d.bottom)}  # with the layers' images
    if rec.weak:
        roles.update(weakLeft=list(rec.bi.left), weakRight=list(rec.bi.right))
        if P.coupling != 'velocity':
            roles.update(seamLeft=list(rec.wp.leftLayer), seamRight=list(rec.wp.rightLayer))
    snapshots.write(out, d.free + roles['drivenTop'] + roles['drivenBottom'], {'final': rec.bi} if rec.weak else {},
                    extra_roles={'final': roles})
    params = simple_params(P)
    with open(os.path.join(out, 'params.json'), 'w') as f:
        json.dump(dict(params, velocity=d.velocity, effectiveServoGain=d.gain() if d.normalStress else 0.0, effectiveServoPeriod=d.servoPeriod,
                       shearRate=prep['shearRate'], dt=O.dt, steps=run['steps'], meanDiameter=dmean,
                       thickness=comp['thickness'], height0=d.height0, width0=d.width,
                       compaction={k: v for k, v in comp.items() if k != 'ids'},
                       wallSeconds=run['wallSeconds'], cpuSeconds=run['cpuSeconds'],
                       cpuSecondsPerStrain=run['cpuSeconds'] / max(run['strainReached'], 1e-12), failure=run['failure'],
                       strainReached=run['strainReached'], yadeVersion=yade.config.version, consolidation=prep['consolidation'],
                       nRecuts=len(d.recuts), resumedAt=run['resumedAt'], **rec.monitor.summary(),
                       commit=cli.git_commit(), table=O.tags['params'] if 'params' in O.tags.keys() else ''), f, indent=1)


def main(argv):
    """One shear run: parameters from argv (OUT_DIR KEY=VALUE ...), see the module docstring. Its stages:
    read_parameters, resume (from a checkpoint in OUT_DIR) or prepare (packing, build, consolidation), shear (with
    the Recorder and the Checkpointer), write_results."""
    P = read_parameters(argv)
    out = cli.output_folder(argv, 'shear-box', O.tags)
    t_start = time.time()
    given = simple_params(P)
    resumed = resume(out, P, given)
    if resumed:
        prep, rec, state = resumed
        result = shear(P, given, prep, out, (rec, state))
    else:
        prep = prepare(P, t_start)
        result = shear(P, given, prep, out)
    write_results(out, P, prep, result)
    remove_checkpoints(out)
    monitor = result['recorder'].monitor
    if result['failure']:
        print('shear-box [%s]: FAILED at strain %.4g: %s; what was recorded is in %s' % (P.setup, result['strainReached'], result['failure'], out),
              flush=True)
        return 1
    print('shear-box [%s]: %s in %.0f s (shear %.0f s); results in %s' % (P.setup, 'done' if monitor.status == 'ok' else
          'DEGRADED (%s)' % monitor.summary()['statusReason'], time.time() - t_start, result["wallSeconds"], out), flush=True)
    return 0


def run(argv):
    """main(argv) as a command: a user's mistake (ValueError: a bad parameter or packing) is one line on stderr and
    exit code 2; a run that stopped or broke down, or a preparation that did not settle, exits 1 (one line); else 0."""
    try:
        return main(argv)
    except ValueError as e:
        print('shear-box: error: %s' % str(e).strip().splitlines()[0], file=sys.stderr, flush=True)
        return 2
    except RuntimeError as e:  # the preparation could not reach its target (compaction, consolidation)
        print('shear-box: stopped: %s' % str(e).strip().splitlines()[-1], file=sys.stderr, flush=True)
        return 1


if __name__ == '__main__':
    code = run(sys.argv)
    if code:
        sys.stdout.flush(), sys.stderr.flush()
        os._exit(code)  # under YADE a SystemExit is caught by the launcher
