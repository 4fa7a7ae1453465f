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
  checkpointShare   share of the shear's strain between two of its checkpoints, in [0, 1] (default 0.05: every 5 %
                    of the strain; 0: only the timed ones); not compared when resuming
  overwrite         1: start over in OUT_DIR: its earlier outputs (the tables and params.json below, figures *.png,
                    checkpoints, STOPPED) are removed first; 0 (the default): a finished run there is kept (below)
  level             packing=FILE whose top or bottom is not flat: 1 (the default) cuts it flat where its driven layer
                    spans the width, saying how many disks went (dem.packing.read_packing); 0 refuses it instead
  unitsChecked      1 (the default): refuse a mean radius outside 10 um - 0.1 m or a pressure outside 1e-4 - 1e-2 of
                    young (millimetres given as metres, kPa as Pa: dem.units); 0: take them as given
Every run is first consolidated at `pressure` with no shear (shear_box.consolidate); strain and dilatancy count
from there. Resuming: a run saves a checkpoint into OUT_DIR (checkpoint-ITER.yade.gz, the scene, and
checkpoint-ITER.pickle, the driver's state; dem.checkpoint) once its compaction is done, when its shear starts
(right after the consolidation), then every checkpointShare of the strain and every CHECKPOINT_SECONDS (30 min;
the environment variable SHEAR_BOX_CHECKPOINT_SECONDS sets another) of wall time, whichever comes first (one by
strain is skipped while less than 100 times the last save's time has passed since the last checkpoint, so that
saving costs at most 1 % of a run), and when a signal stops the shear. Only the latest complete checkpoint is kept
(two files; the one before is removed once the new one is complete). Started again into the same OUT_DIR with the
same parameters, a run resumes from the latest one: once compacted it never compacts again, and from a checkpoint
of the shear it never consolidates again either (params.json's resumedAt lists the iterations it resumed at, and
its times add up the work kept). A resumed run is a continuation of the same experiment but not bit for bit the
uninterrupted one: YADE rebuilds its collider and interaction order on loading, and the round-off that changes
grows in a dense packing (studies/benchmarks/resume-divergence-2026-12-15.txt). The checkpoints are removed once
the run ends. The stages are dem.shear_run's (prepare or resume, shear, write), the frames dem.recorder's.
Stopping (dem.interrupt): SIGINT (Ctrl-C) or SIGTERM (kill, a cluster's time limit) during the shear stops it after
the step in progress, saves a checkpoint there and the frames recorded so far (series.csv, profile.csv, sides.csv,
vortices.csv, fields.csv, events.csv; no params.json), prints one line on stderr (the same command again resumes
from there) and ends the process by that signal (a shell's exit status 130 for SIGINT, 143 for SIGTERM); while
compacting or consolidating the line says what is kept (the compaction's checkpoint, once there) and what the same
command again redoes, and the process ends at once. No traceback. A SIGINT ignored at the start (a background job)
stays ignored.
A folder that holds a finished run (its params.json: a run writes it when it ends, done, degraded or failed) is
not run again: with the same parameters the run says so in one line and exits 0; with others it is a mistake
(below) naming them; overwrite=1 starts over.
A mistake in the parameters or the packing, or a checkpoint that cannot be used (truncated or corrupt: the line
names it; delete OUT_DIR/checkpoint-* to start over), or a finished run of other parameters in OUT_DIR: one line
on stderr, exit code 2. A run that stops (more
than 1 % of its disks lost, dem.health) or breaks down: what was recorded is written, exit code 1. A run whose
failure is its result (a shear stopped by its health check or whose scene blew up; a consolidation that cannot
settle, or a weak box whose coupling cannot start because its first identification failed: shear_box.NotSettled)
also writes the marker STOPPED into OUT_DIR (dem.sweep.mark_stopped: its reason, one line), so that a sweep
(studies/dem/sweep.py) keeps it as finished; any other failure (a crash, a bug) leaves none.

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
  summary.csv   one row: the final boundary (method 'final': status, usedMethod, the contour's and segments' sizes;
                empty cells in a set-up without an identifier), and the steady state over the second half of the
                strain (the frames from half the last frame's strain on; dem.steady): steadyStrainFrom, steadyStrainTo,
                steadyFrames, and for Q in stressRatio, normalStress [Pa], solidFraction, dilatancy: QMean, QStderr
                (the standard error of the mean from the integrated autocorrelation time, Sokal's automatic window
                with c = 5) and QTau (that time, in frames; the error is trustworthy for steadyFrames >= 50 QTau)
"""
import os
import sys
import time

from yade import O
from yade.utils import readParamsFromTable

from dem import checkpoint, cli, interrupt, packing, shear_box, shear_run, sweep, units


def read_parameters(argv):
    """The run's parameters (yade.params.table, from readParamsFromTable and the KEY=VALUE overrides of argv),
    checked: ValueError naming the parameter; a packing of one's own is read and checked here too, before
    anything runs."""
    readParamsFromTable(setup='weakPeriodic', nParticles=400, seed=1, polydispersity=0.3, young=1e8, density=2600.0, strain=1.0, inertial=1e-2, pressure=1e5,
                        normalControl='servo', servoGain=0.5, servoPeriod=0, variant='', friction=0.5, damping=0.0, layerDepthInRadii=3.0,
                        iterPeriod=100, coupling='contact', method='mostRight', fallback='smallestDeviation', toleranceInRadii=0.3, stiffness=0.05, positionStiffness=0.001, vertical=1, sideKick=0.0, records=100, packing='', fieldFrom=-1.0,
                        recutOverhang=0.25, moveTrigger=0.0, moveReference='absolute', moveFraction=0.0,
                        consolidationStrain=2.0, checkpointShare=0.05, overwrite=0, unitsChecked=1, level=1, noTableOk=True)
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
    units.check_shear_parameters(P)  # radii in metres, pressure in Pa (unitsChecked=0: as given)
    if P.packing:
        if P.setup == 'periodicCell':
            raise ValueError('packing=FILE needs setup=weakPeriodic or walls: a packing of its own is not periodic in height')
        packing.read_packing(P.packing, tolerance_in_radii=P.toleranceInRadii,  # a packing that cannot be used
                             layer_depth_in_radii=P.layerDepthInRadii, level=bool(P.level))  # fails here, first
    return P


def main(argv, stopper=None):
    """One shear run: parameters from argv (OUT_DIR KEY=VALUE ...), see the module docstring. Its stages:
    read_parameters, a finished run in OUT_DIR kept (unless overwrite=1), shear_run.start (resume from a checkpoint
    in OUT_DIR, or prepare: packing, build, consolidation), shear_run.shear (with the Recorder and the checkpoints),
    shear_run.write_results. stopper: a dem.interrupt.Stopper installed for SIGINT and SIGTERM (the command's, see
    run()); a shear it stopped is saved (shear_run.save_interrupted) and the process ends by the signal. Returns the
    exit code: 0, or 1 for a run that broke down (what was recorded is written)."""
    stopper = stopper or interrupt.Stopper()
    P = read_parameters(argv)
    shear_run.check_control(P)
    out = cli.output_folder(argv, 'shear-box', O.tags)
    stopper.prefix = 'shear-box [%s]: ' % P.setup
    given = shear_run.compared_params(P)
    done = shear_run.finished(out)
    if P.overwrite:
        removed = shear_run.clear(out)
        if removed:
            print('shear-box [%s]: overwrite=1: removed the earlier outputs in %s (%s)' % (P.setup, out, ', '.join(removed)),
                  flush=True)
    elif done is not None:
        other = shear_run.differing(done, given, P)
        if other:
            raise ValueError('%s holds a finished run of other parameters (%s): give overwrite=1 to replace it, or '
                             'another OUT_DIR' % (out, '; '.join(other)))
        print('shear-box [%s]: %s holds this run, finished (%s at strain %.4g): nothing to do; overwrite=1 runs it '
              'again' % (P.setup, out, done.get('status'), done.get('strainReached', float('nan'))), flush=True)
        return 0
    t_start = time.time()
    try:
        prep, resumed = shear_run.start(P, out, given, t_start, stopper)
    except shear_box.NotSettled as e:  # the set-up cannot be brought to rest: that is this run's result
        checkpoint.remove_checkpoints(out)
        sweep.mark_stopped(out, str(e).strip().splitlines()[-1])
        raise
    result = shear_run.shear(P, given, prep, out, resumed, stopper)
    if result['interrupted']:
        stopper.say(shear_run.save_interrupted(out, P, prep, result))
        interrupt.die(result['interrupted'])
    shear_run.write_results(out, P, prep, result)
    checkpoint.remove_checkpoints(out)
    stopper.kept = lambda: 'after the run had finished: its results are in %s' % out
    monitor = result['recorder'].monitor
    if result['failure']:
        if result['stopped']:  # stopped by the run's own checks: the failure is its result
            sweep.mark_stopped(out, result['failure'])
        print('shear-box [%s]: FAILED at strain %.4g: %s; what was recorded is in %s' % (P.setup, result['strainReached'], result['failure'], out),
              flush=True)
        return 1
    print('shear-box [%s]: %s in %.0f s (shear %.0f s); results in %s' % (P.setup, 'done' if monitor.status == 'ok' else
          'DEGRADED (%s)' % monitor.summary()['statusReason'], time.time() - t_start, result["wallSeconds"], out), flush=True)
    return 0


def run(argv, stopper=None):
    """main(argv, stopper) as a command: a user's mistake (ValueError: a bad parameter or packing, an unusable
    checkpoint, a folder holding a finished run of other parameters) is one line on stderr and exit code 2; a run
    that stopped or broke down, or a preparation that did not settle, exits 1 (one line); else 0. A signal that
    stopped the run ends the process by that signal (dem.interrupt)."""
    try:
        return main(argv, stopper)
    except ValueError as e:
        print('shear-box: error: %s' % str(e).strip().splitlines()[0], file=sys.stderr, flush=True)
        return 2
    except RuntimeError as e:  # the preparation could not reach its target (compaction, consolidation)
        print('shear-box: stopped: %s' % str(e).strip().splitlines()[-1], file=sys.stderr, flush=True)
        return 1


if __name__ == '__main__':
    stopper = interrupt.Stopper('shear-box: ').install()  # SIGINT, SIGTERM: see dem.interrupt
    code = run(sys.argv, stopper)
    stopper.uninstall()  # (yade without -x goes on to its prompt, where Ctrl-C is Python's again)
    if code:
        sys.stdout.flush(), sys.stderr.flush()
        os._exit(code)  # under YADE a SystemExit is caught by the launcher
