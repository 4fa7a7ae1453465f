"""A run's checkpoints: the scene and the driver's state saved into the run's folder, found again, loaded, removed.

A checkpoint of step ITER is two files in the run's folder OUT: checkpoint-ITER.yade.gz, the scene (O.save), and
checkpoint-ITER.pickle, the driver's state (a picklable dict; save() adds its step as 'iter'). The state is written
after its scene, through checkpoint-ITER.tmp renamed, so a state file marks a complete checkpoint; the older ones
are removed only once the new one is complete, and a run killed while saving keeps the one before. A folder so
keeps one checkpoint, the latest complete one (two files), besides at most the one being written. The latest
complete checkpoint is the one to resume from (latest(), then load_scene()).

A checkpoint that cannot be used (a file truncated or corrupt, or a state written by another version of the driver)
raises CheckpointError, a ValueError whose message is one line: the file, what is wrong, and to delete the run's
checkpoints, after which the run starts over.
"""
import os
import pickle
import re

from yade import O

# wall time between two timed checkpoints of a run [s]; the environment variable SHEAR_BOX_CHECKPOINT_SECONDS sets another
CHECKPOINT_SECONDS = float(os.environ.get('SHEAR_BOX_CHECKPOINT_SECONDS', 1800.0))
# the largest share of a run's wall time that its checkpoints by strain may cost: one is skipped while less than the
# last save's time / COST_SHARE has passed since the last checkpoint (a save takes 0.02 s at 400 disks, 0.17 s at 4000)
COST_SHARE = 0.01


class CheckpointError(ValueError):
    """A checkpoint that cannot be used; its message (one line) names the file and says what to do."""


def unusable(path, why):
    """The CheckpointError for the checkpoint file `path`: `why` (one line), and to delete the folder's checkpoints."""
    why = ' '.join(str(why).split()) or 'unreadable'
    return CheckpointError('checkpoint %s cannot be used (%s): delete %s and run again to start the run over'
                           % (path, why, os.path.join(os.path.dirname(path) or '.', 'checkpoint-*')))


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


def save(out, state):
    """Saves a checkpoint of this step into `out`: the scene, then `state` (a dict, pickled, with 'iter' set to the
    step), then removes the older checkpoints. Returns the step."""
    it = O.iter
    O.save(os.path.join(out, 'checkpoint-%d.yade.gz' % it))
    tmp = os.path.join(out, 'checkpoint-%d.tmp' % it)
    with open(tmp, 'wb') as f:
        pickle.dump(dict(state, iter=it), f)
    os.replace(tmp, os.path.join(out, 'checkpoint-%d.pickle' % it))
    remove_checkpoints(out, keep=it)
    return it


def latest(out):
    """The latest complete checkpoint in `out` as (iteration, scene file, state file, state), its state unpickled and
    its scene not loaded (load_scene); None when there is none. CheckpointError when its state cannot be read."""
    found = checkpoints(out)
    if not found:
        return None
    it, scene, state_file = found[-1]
    try:
        with open(state_file, 'rb') as f:
            state = pickle.load(f)
    except Exception as e:  # truncated (EOFError, UnpicklingError), corrupt, or of classes this code no longer has
        raise unusable(state_file, '%s: %s' % (type(e).__name__, e)) from None
    if not isinstance(state, dict) or state.get('iter') != it:
        raise unusable(state_file, 'it is not the state of step %d' % it)
    return it, scene, state_file, state


def load_scene(scene, it):
    """Loads the checkpoint's scene file `scene` into O; CheckpointError when it cannot be read or is not of step `it`."""
    try:
        O.load(scene)
    except RuntimeError as e:  # YADE's loader: a truncated or corrupt file ('gzip error', a serialization error)
        raise unusable(scene, e) from None
    if O.iter != it:
        raise unusable(scene, 'it holds step %d, its state step %d' % (O.iter, it))
