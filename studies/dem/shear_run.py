"""One shear run of studies/run_shear_box.py, stage by stage: prepare or resume, shear, write.

  start          resume from the latest checkpoint in the run's folder, else prepare
  prepare        the packing (a file's, or compacted in YADE's periodic cell), the set-up built on it
                 (shear_box.build) and consolidated at the normal stress with no shear (shear_box.consolidate)
  resume         the latest checkpoint (dem.checkpoint) of a run with the same parameters, loaded
  shear          the shear to the strain asked for, its frames recorded (dem.recorder.Recorder), with checkpoints
  write_results  the run's files (series.csv ... params.json; see studies/run_shear_box.py)

Checkpoints (dem.checkpoint, in the run's folder). The compaction's result is saved as soon as it is there (stage
'compacted'), the shear's state when the shear starts, that is, right after the consolidation, and every
CHECKPOINT_SECONDS of wall time after (stage 'shear'). A run started again with the same parameters goes on from
the latest one: from a 'shear' checkpoint it shears on; from a 'compacted' one it builds and consolidates, never
compacting again. Each state records the parameters as read (simple_params, before the preparation sets any), which
a resume compares; params.json's resumedAt lists the steps it resumed at.

Failures that are the run's result: a consolidation that cannot settle, or whose weak-periodic coupling cannot
start (shear_box.NotSettled, raised by start), and a shear stopped by its frames' checks (the health check's
health.RunStopped, or the scene blown up: shear()'s `stopped`). The run script records them with dem.sweep's
STOPPED marker, so that a sweep does not run them again.
"""
import json
import math
import os
import time

from yade import O
from yade.wrapper import PyRunner
import yade.config

from dem import checkpoint, cli, packing, runners, shear_box, snapshots
from dem.checkpoint import CHECKPOINT_SECONDS  # the period of the shear's timed checkpoints [s]
from dem.recorder import Recorder, write_csv


def simple_params(P):
    """The run's parameters as a plain dict (the ones params.json lists)."""
    return {k: getattr(P, k) for k in sorted(vars(P)) if not k.startswith('_') and isinstance(getattr(P, k), (int, float, str))}


def start(P, out, given, t_start):
    """The run's start: resumed from the latest checkpoint in `out` if it is of these parameters (`given`), else
    prepared. Returns (prep, resumed): prepare()'s dict, and for shear() None or a loaded shear checkpoint's
    (Recorder, shear state). shear_box.NotSettled when the consolidation cannot settle; CheckpointError (a
    ValueError) when the latest checkpoint cannot be used."""
    saved = resume(out, P, given)
    if saved is not None and saved['stage'] == 'shear':
        return saved['prep'], (saved['recorder'], saved['shear'])
    return prepare(P, t_start, out, given, compacted=saved), None


def prepare(P, t_start, out=None, given=None, compacted=None):
    """The packing (P.packing, or compacted in the periodic cell), the set-up built on it (shear_box.build) and
    consolidated at P.pressure with no shear. With `out`, a compaction is saved there as a checkpoint (stage
    'compacted', recording `given`); `compacted`: such a checkpoint, loaded (resume()): its compaction is used, not
    repeated. Returns dict(comp, drive, consolidation, shearRate [1/s], meanDiameter [m], resumedAt [steps]: the
    compaction checkpoint's step when resumed from one, else empty)."""
    radius = 1e-3
    if compacted is not None:
        comp = compacted['comp']
    elif P.packing:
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
        if out is not None:  # a run killed from here on resumes without compacting again
            it = checkpoint.save(out, dict(params=given, stage='compacted', comp=comp))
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


def resume(out, P, given):
    """The latest checkpoint in `out` of a run with these parameters (`given`: simple_params(P) as read, before
    the preparation sets any), its scene loaded into O: its state, a dict with 'stage' ('compacted': 'comp', for
    prepare; 'shear': 'prep', 'recorder' and 'shear', for shear(); the shear state's resumedAt has this step added)
    and 'iter'. None when there is none; checkpoints of other parameters are removed, with a line saying so.
    CheckpointError (one line, naming the file) when the checkpoint cannot be used."""
    found = checkpoint.latest(out)
    if found is None:
        return None
    it, scene, state_file, saved = found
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
    A PyRunner calls it every CHECKPOINT_SECONDS of wall time; shear() once when the shear starts."""

    def __init__(self, out, P, given, prep, rec, state):
        self.out, self.P, self.given, self.prep, self.rec, self.state = out, P, given, prep, rec, state
        self.t0, self.cpu0 = time.time(), time.process_time()  # the start of this process's share of the shear

    def times(self):
        """The shear's wall and CPU seconds so far, earlier processes' kept work included."""
        return (self.state['wallSeconds'] + time.time() - self.t0, self.state['cpuSeconds'] + time.process_time() - self.cpu0)

    def __call__(self):
        wall, cpu = self.times()
        it = checkpoint.save(self.out, dict(params=self.given, stage='shear', prep=self.prep, recorder=self.rec,
                                            shear=dict(self.state, wallSeconds=wall, cpuSeconds=cpu)))
        print('shear-box [%s]: checkpoint at step %d (strain %.4g)' % (self.P.setup, it, self.prep['drive'].strain()), flush=True)


def _failure(e):
    """An exception raised outside YADE's loop as O.run gives it, one line: 'module.Class: message'."""
    kind = type(e).__name__ if type(e).__module__ == 'builtins' else '%s.%s' % (type(e).__module__, type(e).__name__)
    lines = str(e).strip().splitlines()
    return '%s: %s' % (kind, lines[-1]) if lines else kind


def shear(P, given, prep, out, resumed=None):
    """Shears the consolidated set-up to P.strain, recording P.records frames, with checkpoints in `out` (which record
    `given`, the parameters as read, to be compared when resuming); or, with
    `resumed` (resume()'s Recorder and shear state), goes on from a loaded checkpoint. Returns dict(recorder, steps,
    recordEvery, wallSeconds, cpuSeconds, failure ('' or the one-line cause of a breakdown), stopped (True when the
    Recorder's checks stopped the run: the failure is the run's result), strainReached, resumedAt)."""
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
    wall, cpu = ck.times()
    if not failure and rec.series[-1]['iter'] != O.iter:
        try:
            rec()  # the last frame is at the final strain
        except RuntimeError as e:  # its checks stopped the run there: as inside the loop
            failure = _failure(e)
    if failure:
        rec.monitor.status = 'failed'
    return dict(recorder=rec, steps=state['totalSteps'], recordEvery=state['recordEvery'], wallSeconds=wall, cpuSeconds=cpu,
                failure=failure, stopped=bool(failure) and rec.stopped,
                strainReached=rec.series[-1]['strain'] if rec.series else 0.0, resumedAt=state['resumedAt'])


def write_results(out, P, prep, run):
    """The run's files (see studies/run_shear_box.py's docstring) into `out`: the Recorder's tables, events.csv, the
    final snapshot (dem.snapshots) and params.json."""
    d, comp, rec, dmean = prep['drive'], prep['comp'], run['recorder'], prep['meanDiameter']
    head = ('# shear %s, N=%d, V=%.6g m/s, thickness t=%.6g m, mean diameter %.6g m, YADE %s\n'
            % (P.setup, P.nParticles, d.velocity, comp['thickness'], dmean, yade.config.version))
    rec.write(out, head)
    write_csv(os.path.join(out, 'events.csv'), d.events(), head,
              keys=['iter', 'strain', 'event', 'primaryStatus', 'status', 'usedMethod', 'action', 'keptPrevious', 'nMoved', 'movedIds'])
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
