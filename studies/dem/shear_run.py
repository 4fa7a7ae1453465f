"""One shear run of studies/run_shear_box.py, stage by stage: prepare or resume, shear, write.

  start          resume from the latest checkpoint in the run's folder, else prepare
  prepare        the packing (a file's, or compacted in YADE's periodic cell), the set-up built on it
                 (shear_box.build) and consolidated at the normal stress with no shear (shear_box.consolidate)
  resume         the latest checkpoint (dem.checkpoint) of a run with the same parameters, loaded
  shear          the shear to the strain asked for, its frames recorded (dem.recorder.Recorder), with checkpoints
  write_results  the run's files (series.csv ... params.json, summary.csv; see studies/run_shear_box.py)
  save_interrupted   a shear stopped by SIGINT or SIGTERM (dem.interrupt): its checkpoint and its frames so far
  finished, clear   a folder that holds a finished run (its params.json); its outputs removed (overwrite=1)

Checkpoints (dem.checkpoint, in the run's folder). The compaction's result is saved as soon as it is there (stage
'compacted'), the shear's state when the shear starts, that is, right after the consolidation, then every
P.checkpointShare of the shear's steps (5 % of its strain by default) and every CHECKPOINT_SECONDS of wall time,
whichever comes first (one PyRunner; each restarts both counts), and when a signal stops the shear (stage 'shear').
A checkpoint by strain is skipped while less than the last save's time / checkpoint.COST_SHARE (1 %) has passed
since the last checkpoint, so that saving never costs more than 1 % of a run: a resume loses at most the share of
the strain or that time, whichever is longer (a save takes 0.02 s at 400 disks, 0.17 s at 4000: 2 s and 17 s).
Only the latest complete checkpoint is kept (dem.checkpoint.save removes the older ones once the new one is
complete). A run started again with the same parameters goes on from the latest one: from a 'shear' checkpoint it
shears on; from a 'compacted' one it builds and consolidates, never compacting again. Each state records the
parameters as read (compared_params: simple_params, before the preparation sets any, without the run-control ones,
RUN_CONTROL), which a resume compares; params.json's resumedAt lists the steps it resumed at.

Failures that are the run's result: a consolidation that cannot settle, or whose weak-periodic coupling cannot
start (shear_box.NotSettled, raised by start), and a shear stopped by its frames' checks (the health check's
health.RunStopped, or the scene blown up: shear()'s `stopped`). The run script records them with dem.sweep's
STOPPED marker, so that a sweep does not run them again.
"""
import csv
import json
import math
import os
import time

from yade import O
from yade.wrapper import PyRunner
import yade.config

from dem import checkpoint, cli, interrupt, packing, runners, shear_box, snapshots, steady, sweep
from dem.checkpoint import CHECKPOINT_SECONDS  # the period of the shear's timed checkpoints [s]
from dem.recorder import Recorder, write_csv

# parameters that control how the run is done or checked, not what it computes: a resume or a finished run does not
# compare them
RUN_CONTROL = ('overwrite', 'checkpointShare', 'unitsChecked')
# what a run writes into its folder (overwrite=1 removes these, its figures (*.png) and its checkpoints first)
RUN_FILES = ('series.csv', 'profile.csv', 'sides.csv', 'vortices.csv', 'events.csv', 'fields.csv', 'particles.csv',
             'boundary.csv', 'summary.csv', 'params.json', sweep.STOPPED)


def simple_params(P):
    """The run's parameters as a plain dict (the ones params.json lists)."""
    return {k: getattr(P, k) for k in sorted(vars(P)) if not k.startswith('_') and isinstance(getattr(P, k), (int, float, str))}


def compared_params(P):
    """simple_params(P) without the run-control parameters (RUN_CONTROL): the ones a checkpoint records and a resume,
    or a finished run in the folder, must match."""
    return {k: v for k, v in simple_params(P).items() if k not in RUN_CONTROL}


def check_control(P):
    """ValueError (one line) for a run-control parameter out of range: overwrite 0 or 1; checkpointShare in [0, 1]."""
    if getattr(P, 'overwrite', 0) not in (0, 1):
        raise ValueError('overwrite must be 0 (a finished run in OUT_DIR is kept) or 1 (start over), got %r' % P.overwrite)
    share = getattr(P, 'checkpointShare', 0.0)
    if not (isinstance(share, (int, float)) and 0 <= share <= 1):
        raise ValueError('checkpointShare must be in [0, 1] of the shear\'s strain (0: timed checkpoints only), got %r' % (share,))


def finished(out):
    """The params.json of the finished run in the folder `out` (a run writes it when it ends: done, degraded or
    failed; a run interrupted or killed has none), as a dict, or None."""
    try:
        with open(os.path.join(out, 'params.json')) as f:
            params = json.load(f)
    except (OSError, ValueError):
        return None
    return params if isinstance(params, dict) and 'status' in params else None


def differing(params, given, P):
    """['key=VALUE there, VALUE asked', ...]: the parameters `given` (compared_params) that the finished run's
    params.json `params` holds with another value (a parameter it does not list is not compared; nParticles not
    with a packing of one's own, whose count the run sets)."""
    out = []
    for k, v in given.items():
        if k in params and params[k] != v and not (k == 'nParticles' and P.packing):
            out.append('%s=%r there, %r asked' % (k, params[k], v))
    return out


def clear(out):
    """Removes from the folder `out` what a run writes there (RUN_FILES), its figures (*.png) and its checkpoints;
    returns the names removed."""
    removed = []
    for name in sorted(os.listdir(out)):
        if name in RUN_FILES or name.endswith('.png'):
            os.remove(os.path.join(out, name))
            removed.append(name)
    removed += [c for c in sorted(os.listdir(out)) if c.startswith('checkpoint-')]
    checkpoint.remove_checkpoints(out)
    return removed


def start(P, out, given, t_start, stopper=None):
    """The run's start: resumed from the latest checkpoint in `out` if it is of these parameters (`given`), else
    prepared. Returns (prep, resumed): prepare()'s dict, and for shear() None or a loaded shear checkpoint's
    (Recorder, shear state). shear_box.NotSettled when the consolidation cannot settle; CheckpointError (a
    ValueError) when the latest checkpoint cannot be used. stopper: the run's interrupt.Stopper, told what a
    signal now would leave (its `kept`)."""
    saved = resume(out, P, given, stopper)
    if saved is not None and saved['stage'] == 'shear':
        return saved['prep'], (saved['recorder'], saved['shear'])
    return prepare(P, t_start, out, given, compacted=saved, stopper=stopper), None


def _consolidating(out, it):
    """A Stopper's `kept` while the box is built and consolidated on the compaction saved at step `it` in `out`."""
    return lambda: ('while consolidating: the compaction is kept (the checkpoint at step %d in %s); the same command '
                    'again builds and consolidates the box from it' % (it, out))


def prepare(P, t_start, out=None, given=None, compacted=None, stopper=None):
    """The packing (P.packing, or compacted in the periodic cell), the set-up built on it (shear_box.build) and
    consolidated at P.pressure with no shear. With `out`, a compaction is saved there as a checkpoint (stage
    'compacted', recording `given`); `compacted`: such a checkpoint, loaded (resume()): its compaction is used, not
    repeated. stopper: the run's interrupt.Stopper, told what a signal now would leave. Returns dict(comp, drive,
    consolidation, shearRate [1/s], meanDiameter [m], resumedAt [steps]: the compaction checkpoint's step when
    resumed from one, else empty)."""
    stopper = stopper or interrupt.Stopper()
    radius = 1e-3
    if compacted is not None:
        comp = compacted['comp']
        stopper.kept = _consolidating(out, compacted['iter'])
    elif P.packing:
        stopper.kept = lambda: ('while consolidating the packing of %s: nothing is kept; the same command again '
                                'starts the run over' % P.packing)
        comp = packing.load_packing(P.packing, young=P.young, friction=P.friction, density=P.density,
                                    tolerance_in_radii=P.toleranceInRadii, layer_depth_in_radii=P.layerDepthInRadii,
                                    level=bool(getattr(P, 'level', 1)))
        print('shear-box [%s]: %d disks from %s, period %.6g m (the images just touch), solid fraction %.4f'
              % (P.setup, len(comp['ids']), P.packing, comp['width'], comp['solidFraction']), flush=True)
    else:
        stopper.kept = lambda: 'while compacting: nothing is kept; the same command again starts the run over'
        print('shear-box [%s]: compacting %d disks to %.3g Pa ...' % (P.setup, P.nParticles, P.pressure), flush=True)
        comp = packing.compact_periodic(P.nParticles, radius=radius, rel_fuzz=P.polydispersity, seed=P.seed, young=P.young,
                                          density=P.density, pressure=P.pressure, friction=P.friction)
        print('shear-box [%s]: compacted in %.1f s: p = %.4g Pa, solid fraction %.4f, %d steps'
              % (P.setup, time.time() - t_start, comp['pressure'], comp['solidFraction'], comp['iters']), flush=True)
        if out is not None:  # a run killed from here on resumes without compacting again
            it = checkpoint.save(out, dict(params=given, stage='compacted', comp=comp))
            stopper.kept = _consolidating(out, it)
            print('shear-box [%s]: checkpoint at step %d (compacted)' % (P.setup, it), flush=True)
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
    return dict(comp=comp, drive=d, consolidation=cons, shearRate=gamma_dot, meanDiameter=dmean,
                resumedAt=[] if compacted is None else [compacted['iter']])


def resume(out, P, given, stopper=None):
    """The latest checkpoint in `out` of a run with these parameters (`given`: compared_params(P) as read, before
    the preparation sets any), its scene loaded into O: its state, a dict with 'stage' ('compacted': 'comp', for
    prepare; 'shear': 'prep', 'recorder' and 'shear', for shear(); the shear state's resumedAt has this step added)
    and 'iter'. None when there is none; checkpoints of other parameters are removed, with a line saying so.
    CheckpointError (one line, naming the file) when the checkpoint cannot be used. stopper: the run's
    interrupt.Stopper, told that a signal while loading leaves the checkpoint as it is."""
    found = checkpoint.latest(out)
    if found is None:
        return None
    it, scene, state_file, saved = found
    if stopper is not None:
        stopper.kept = lambda: ('while loading the checkpoint at step %d: it is kept; the same command again resumes '
                                'from it' % it)
    if saved.get('params') != given:
        print('shear-box [%s]: the checkpoint in %s is of other parameters: starting over' % (P.setup, out), flush=True)
        checkpoint.remove_checkpoints(out)
        return None
    if saved.get('stage') not in ('compacted', 'shear'):
        raise checkpoint.unusable(state_file, 'its stage %r is not one this driver knows' % saved.get('stage'))
    checkpoint.load_scene(scene, it)
    if saved['stage'] == 'compacted':
        print('shear-box [%s]: resumed from the checkpoint at step %d (compacted; building and consolidating)'
              % (P.setup, it), flush=True)
        return saved
    prep, rec = saved['prep'], saved['recorder']
    d = prep['drive']
    d.attach()
    rec.attach(P)
    P.nParticles = len(prep['comp']['ids'])
    calls = {'servo': d.step, 'wrap': d.wrap, 'recut': d.recut, 'recorder': rec}  # the PyRunners' callables
    for e in O.engines:
        if isinstance(e, PyRunner) and e.label != 'checkpoint':
            if e.label not in calls:
                raise checkpoint.unusable(scene, 'a PyRunner labelled %r that this driver does not know' % e.label)
            e.command = runners.command(calls[e.label])
    saved['shear']['resumedAt'] = saved['shear'].get('resumedAt', []) + [it]
    print('shear-box [%s]: resumed from the checkpoint at step %d (strain %.4g of %.4g)' % (P.setup, it, d.strain(), P.strain), flush=True)
    return saved


class Checkpointer:
    """Saves the shear's scene and the driver's state (the preparation's results, the Recorder's frames, the shear's
    step count and times) into `out` as a checkpoint (dem.checkpoint, stage 'shear'), which removes the older ones.
    A PyRunner (label 'checkpoint') calls scheduled() every P.checkpointShare of the shear's steps and every
    CHECKPOINT_SECONDS of wall time, whichever comes first; shear() calls it once when the shear starts,
    save_interrupted() when a signal stops the shear. last: (step, strain) of the latest checkpoint saved (or loaded), None before one."""

    def __init__(self, out, P, given, prep, rec, state):
        self.out, self.P, self.given, self.prep, self.rec, self.state = out, P, given, prep, rec, state
        self.t0, self.cpu0 = time.time(), time.process_time()  # the start of this process's share of the shear
        self.last = None
        self.saved_at, self.cost = time.time(), 0.0  # when the last save ended, and what it took [s]

    def times(self):
        """The shear's wall and CPU seconds so far, earlier processes' kept work included."""
        return (self.state['wallSeconds'] + time.time() - self.t0, self.state['cpuSeconds'] + time.process_time() - self.cpu0)

    def __call__(self, say=True):
        wall, cpu = self.times()
        t = time.time()
        it = checkpoint.save(self.out, dict(params=self.given, stage='shear', prep=self.prep, recorder=self.rec,
                                            shear=dict(self.state, wallSeconds=wall, cpuSeconds=cpu)))
        self.last = (it, self.prep['drive'].strain())
        self.saved_at = time.time()
        self.cost = self.saved_at - t
        if say:
            print('shear-box [%s]: checkpoint at step %d (strain %.4g; saved in %.2f s)'
                  % (self.P.setup, it, self.last[1], self.cost), flush=True)

    def scheduled(self):
        """The PyRunner's call: a checkpoint, but for one by strain that comes less than the last save's time /
        checkpoint.COST_SHARE after the last checkpoint (a short run's saves would cost more than that share of
        it, for little to keep); a timed one (CHECKPOINT_SECONDS since the last) always saves."""
        since = time.time() - self.saved_at
        if since < CHECKPOINT_SECONDS and since < self.cost / checkpoint.COST_SHARE:
            return
        self()

    def kept(self):
        """A Stopper's `kept` during the shear: the latest checkpoint is kept, the same command again resumes."""
        it, strain = self.last
        return ('at strain %.4g of %.4g: the checkpoint at step %d (strain %.4g) in %s is kept; the same command '
                'again resumes from it' % (self.prep['drive'].strain(), self.P.strain, it, strain, self.out))


def checkpoint_every(P, total_steps):
    """The shear's steps between two of its checkpoints by strain: P.checkpointShare of its `total_steps` (at least
    1), or 0 (none, only the timed ones) when the share is 0."""
    share = getattr(P, 'checkpointShare', 0.0)
    return max(1, int(round(share * total_steps))) if share > 0 else 0


def end_loop():
    """From another thread (dem.interrupt's watcher): the running O.run ends after the step in progress and the next
    one at the latest (O.stopAtIter; two steps, since the loop may just be passing its check of the current one).
    Nothing when no loop runs."""
    if O.running and O.stopAtIter > O.iter + 2:
        O.stopAtIter = O.iter + 2


def _failure(e):
    """An exception raised outside YADE's loop as O.run gives it, one line: 'module.Class: message'."""
    kind = type(e).__name__ if type(e).__module__ == 'builtins' else '%s.%s' % (type(e).__module__, type(e).__name__)
    lines = str(e).strip().splitlines()
    return '%s: %s' % (kind, lines[-1]) if lines else kind


def shear(P, given, prep, out, resumed=None, stopper=None):
    """Shears the consolidated set-up to P.strain, recording P.records frames, with checkpoints in `out` (which record
    `given`, the parameters as read, to be compared when resuming); or, with
    `resumed` (resume()'s Recorder and shear state), goes on from a loaded checkpoint. stopper: the run's
    interrupt.Stopper (a signal during the shear ends it after the step in progress). Returns dict(recorder, steps,
    recordEvery, wallSeconds, cpuSeconds, failure ('' or the one-line cause of a breakdown), stopped (True when the
    Recorder's checks stopped the run: the failure is the run's result), strainReached, resumedAt, interrupted (the
    signal that ended the shear before its strain, else None; then no last frame is taken: save_interrupted() saves
    the run), checkpointer (its Checkpointer))."""
    stopper = stopper or interrupt.Stopper()
    d, gamma_dot = prep['drive'], prep['shearRate']
    if resumed is None:
        total_steps = int(math.ceil(P.strain / gamma_dot / O.dt))
        record_every = max(1, total_steps // P.records)
        rec = Recorder(P, d, prep['meanDiameter'], total_steps)
        if P.sideKick:
            O.step()  # the first identification finds the sides
            for i in rec.bi.right:
                O.bodies[i].state.vel += __import__('yade').Vector3(P.sideKick * d.velocity, 0, 0)
        state = dict(totalSteps=total_steps, recordEvery=record_every, iterStart=O.iter, wallSeconds=0.0, cpuSeconds=0.0,
                     resumedAt=list(prep.get('resumedAt', [])))
        O.engines = O.engines + [PyRunner(command=runners.command(rec), iterPeriod=record_every, label='recorder')]
        print('shear-box [%s]: V = %.4g m/s, shear rate %.4g 1/s, dt %.3g s, %d steps, record every %d'
              % (P.setup, d.velocity, gamma_dot, O.dt, total_steps, record_every), flush=True)
    else:
        rec, state = resumed
    ck = Checkpointer(out, P, given, prep, rec, state)
    runner = [e for e in O.engines if isinstance(e, PyRunner) and e.label == 'checkpoint']
    if runner:
        runner = runner[0]
        runner.command = runners.command(ck.scheduled)
        ck.last = (O.iter, d.strain())  # the checkpoint this run resumed from
    else:
        runner = PyRunner(command=runners.command(ck.scheduled), realPeriod=CHECKPOINT_SECONDS, label='checkpoint')
        runner.iterLast = O.iter  # the first checkpoint by strain comes that share after this one
        O.engines = O.engines + [runner]
        ck()  # the preparation is never repeated
    runner.iterPeriod = checkpoint_every(P, state['totalSteps'])  # also a checkpoint of its time, resumed or not
    rec.start()
    end = state['iterStart'] + state['totalSteps']
    rec.iter0, rec.total_steps = O.iter, end - O.iter  # the progress line: this process's part
    failure = ''
    stopper.kept, stopper.end_loop = ck.kept, end_loop
    stopper.stage = 'shear'  # from here a signal ends the loop after its step
    try:
        if stopper.signum is None and end > O.iter:  # (O.run(0) would run on without end)
            O.run(end - O.iter, True)
    except RuntimeError as e:  # the set-up broke down: what was recorded up to then is written, then the run fails
        failure = str(e).strip().splitlines()[-1] if str(e).strip() else type(e).__name__
    stopper.stage = 'finish'  # a signal from here on: the run finishes
    interrupted = stopper.signum if stopper.signum is not None and not failure and O.iter < end else None
    wall, cpu = ck.times()
    if not failure and not interrupted and rec.series[-1]['iter'] != O.iter:
        try:
            rec()  # the last frame is at the final strain
        except RuntimeError as e:  # its checks stopped the run there: as inside the loop
            failure = _failure(e)
    if failure:
        rec.monitor.status = 'failed'
    return dict(recorder=rec, steps=state['totalSteps'], recordEvery=state['recordEvery'], wallSeconds=wall, cpuSeconds=cpu,
                failure=failure, stopped=bool(failure) and rec.stopped,
                strainReached=rec.series[-1]['strain'] if rec.series else 0.0, resumedAt=state['resumedAt'],
                interrupted=interrupted, checkpointer=ck)


def save_interrupted(out, P, prep, run):
    """A shear that a signal stopped (shear()'s result `run`, interrupted set): its checkpoint at this step saved (it
    is the latest already when a timed one came at this step), its frames so far written (write_frames: series.csv
    ..., events.csv; no params.json, which marks a finished run). Returns the one line to print: where it stopped,
    what is kept, and that the same command again resumes."""
    ck = run['checkpointer']
    if ck.last is None or ck.last[0] != O.iter:  # (a second signal while saving: the one before is kept, ck.kept)
        ck(say=False)
    write_frames(out, P, prep, run['recorder'])
    return ('interrupted (%s) at strain %.4g of %.4g: checkpoint at step %d and the %d frames so far (series.csv ...) in '
            '%s; the same command again resumes from there' % (interrupt.name(run['interrupted']), prep['drive'].strain(),
                                                               P.strain, O.iter, len(run['recorder'].series), out))


def _head(P, prep):
    d, comp = prep['drive'], prep['comp']
    return ('# shear %s, N=%d, V=%.6g m/s, thickness t=%.6g m, mean diameter %.6g m, YADE %s\n'
            % (P.setup, P.nParticles, d.velocity, comp['thickness'], prep['meanDiameter'], yade.config.version))


def write_frames(out, P, prep, rec):
    """The frames recorded so far into `out`: the Recorder's tables (series.csv, profile.csv, sides.csv,
    vortices.csv, fields.csv) and events.csv."""
    head = _head(P, prep)
    rec.write(out, head)
    write_csv(os.path.join(out, 'events.csv'), prep['drive'].events(), head,
              keys=['iter', 'strain', 'event', 'primaryStatus', 'status', 'usedMethod', 'action', 'keptPrevious', 'nMoved', 'movedIds'])


def write_summary(out, frames):
    """summary.csv in `out`, as dem.snapshots wrote it (one row per identifier: the final boundary's status and
    sizes; a set-up without one gets a row of empty cells, method 'final'), with the steady state of the frames
    (dem.steady.summary_columns: the means over the second half of the strain with their standard errors)."""
    path = os.path.join(out, 'summary.csv')
    with open(path) as f:
        rows = list(csv.reader(f))
    head, body = rows[0], rows[1:] or [['final'] + [''] * (len(rows[0]) - 1)]
    extra = steady.summary_columns(frames)
    with open(path, 'w', newline='') as f:
        w = csv.writer(f)
        w.writerow(head + list(extra))
        for r in body:
            w.writerow(r + [('%.9g' % v) if isinstance(v, float) else v for v in extra.values()])


def write_results(out, P, prep, run):
    """The run's files (see studies/run_shear_box.py's docstring) into `out`: the frames (write_frames), the final
    snapshot (dem.snapshots) with summary.csv (write_summary) and params.json."""
    d, comp, rec, dmean = prep['drive'], prep['comp'], run['recorder'], prep['meanDiameter']
    write_frames(out, P, prep, rec)
    roles = {'drivenTop': list(d.top), 'drivenBottom': list(d.bottom)}  # with the layers' images
    if rec.weak:
        roles.update(weakLeft=list(rec.bi.left), weakRight=list(rec.bi.right))
        if P.coupling != 'velocity':
            roles.update(seamLeft=list(rec.wp.leftLayer), seamRight=list(rec.wp.rightLayer))
    snapshots.write(out, d.free + roles['drivenTop'] + roles['drivenBottom'], {'final': rec.bi} if rec.weak else {},
                    extra_roles={'final': roles})
    write_summary(out, rec.series)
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
