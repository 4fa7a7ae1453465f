"""A run stopped by SIGINT or SIGTERM (Ctrl-C, kill, a cluster's time limit) as people stop runs: what can be kept
is kept, one line says how to go on, no traceback (studies/run_shear_box.py, through dem.shear_run).

YADE's O.run(n, True) holds the main thread in C++ until its n steps are done, and Python runs its signal handlers
(KeyboardInterrupt) in the main thread only, so a plain Ctrl-C takes effect only once the whole run has ended.
Stopper.install() has the signals written to a pipe (signal.set_wakeup_fd) that a watcher thread reads, so that a
signal acts at once whatever the main thread is doing. What it does depends on the run's stage (Stopper.stage):
  'prepare'  compaction, consolidation, a checkpoint being loaded: the run's state is what its checkpoints keep,
             so the process prints its one line (Stopper.kept: what is kept and what the same command again
             redoes) and ends by the signal at once;
  'shear'    the simulation loop is asked to end after the step in progress (Stopper.end_loop, called every
             POLL seconds until the shear's O.run has returned); the driver then saves a checkpoint and the frames
             recorded so far, prints its line and ends by the signal (die());
  'finish'   the last frame and the run's files: the run finishes as if no signal had come.
A second signal while the first is being handled ends the process at once with its line (a checkpoint is
written so that a process killed while saving keeps the one before it).

Ending by the signal itself (its default action restored, then sent to the process) is the convention: a shell
reports exit status 128 + n (130 for SIGINT, 143 for SIGTERM) and a parent process sees the signal
(subprocess: returncode -n), which is how dem.sweep tells a killed run, which it resumes, from one that failed.
A SIGINT ignored when the process started (a background job of a script, nohup) stays ignored.
Pure Python (no YADE): the driver gives the loop's stop as a callable.
"""
import ctypes
import os
import select
import signal
import sys
import threading
import time

SIGNALS = (signal.SIGINT, signal.SIGTERM)
POLL = 0.02  # how often the watcher re-asks a running loop to end [s]


def name(signum):
    """'SIGINT', 'SIGTERM', ... of a signal number."""
    try:
        return signal.Signals(signum).name
    except ValueError:
        return 'signal %d' % signum


def die(signum):
    """Ends this process by the signal `signum` (its default action), from any thread, stdout and stderr flushed."""
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):
            pass
    if threading.current_thread() is threading.main_thread():
        signal.signal(signum, signal.SIG_DFL)
    else:  # Python lets only the main thread set a handler; the C library lets any thread
        libc = ctypes.CDLL(None)
        libc.signal.argtypes, libc.signal.restype = [ctypes.c_int, ctypes.c_void_p], ctypes.c_void_p
        libc.signal(signum, None)  # SIG_DFL
    signal.pthread_sigmask(signal.SIG_UNBLOCK, [signum])
    os.kill(os.getpid(), signum)
    time.sleep(10)  # the signal's default action ends the process first
    os._exit(128 + signum)


class Stopper:
    """SIGINT and SIGTERM for one run (see the module docstring).

    stage     'prepare', 'shear' or 'finish': what a signal does now
    kept      a callable giving the rest of the line after 'interrupted (SIGINT) ' for a signal that ends the
              process at once (stage 'prepare', or a second signal): where the run was, what is kept and what the
              same command again redoes; the driver sets it as the run goes on
    end_loop  for stage 'shear': a callable, called from the watcher thread, that ends the running simulation loop
              after the step in progress (and does nothing when none runs)
    say       prints the line (default: to stderr, prefixed by `prefix`)
    signum    the first signal received, or None
    A Stopper that is not installed never sees a signal: a driver can always be given one."""

    def __init__(self, prefix=''):
        self.prefix = prefix
        self.stage = 'prepare'
        self.kept = lambda: 'before the run started: nothing is kept; the same command again starts it'
        self.end_loop = None
        self.signum = None
        self.installed = False
        self._read = None

    def say(self, text):
        print(self.prefix + text, file=sys.stderr, flush=True)

    def install(self):
        """Handles SIGINT (unless it was ignored) and SIGTERM from now on. Returns self; outside the main thread,
        where Python cannot handle signals, it installs nothing (installed stays False)."""
        if threading.current_thread() is not threading.main_thread():
            return self
        r, w = os.pipe()
        os.set_blocking(w, False)
        self._saved = (signal.set_wakeup_fd(w, warn_on_full_buffer=False), {s: signal.getsignal(s) for s in SIGNALS}, w)
        for s in SIGNALS:
            if s == signal.SIGINT and signal.getsignal(s) == signal.SIG_IGN:
                continue
            signal.signal(s, lambda *_: None)  # the watcher acts; Python's own handler (KeyboardInterrupt) never runs
        self._read = r
        threading.Thread(target=self._watch, name='signal-watcher', daemon=True).start()
        self.installed = True
        return self

    def uninstall(self):
        """The signals' handling as it was before install() (from the main thread); the watcher ends."""
        if not self.installed:
            return
        fd, handlers, w = self._saved
        signal.set_wakeup_fd(fd)
        for s, h in handlers.items():
            signal.signal(s, h if h is not None else signal.SIG_DFL)
        self.installed = False
        os.close(w)  # the watcher's read sees the end of the pipe

    def _watch(self):
        while True:
            # no signal yet: wait for one; one seen in the shear: poll, to end an O.run that starts after it
            ready, _, _ = select.select([self._read], [], [], POLL if self.signum is not None else None)
            if ready:
                data = os.read(self._read, 64)
                if not data:  # uninstall() closed the pipe
                    os.close(self._read)
                    return
                for s in data:
                    if s in SIGNALS:
                        self._received(s)
            if self.signum is not None and self.stage == 'shear' and self.end_loop is not None:
                self.end_loop()  # again: an O.run started just now sets its own end

    def _received(self, signum):
        if self.signum is not None:  # a second signal: end now; the checkpoints on disk are complete ones
            self.say('interrupted again (%s) %s' % (name(signum), self.kept()))
            die(signum)
        self.signum = signum
        if self.stage == 'prepare':
            self.say('interrupted (%s) %s' % (name(signum), self.kept()))
            die(signum)
        if self.stage == 'shear' and self.end_loop is not None:
            self.end_loop()
