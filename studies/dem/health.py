"""Whether a shear run is still the experiment asked for: watches its recorded frames, warns once per cause
and stops the run when it no longer is. Pure Python (no YADE).

Causes (each a warning line and status 'degraded' with the cause and the strain where it was first seen):
  lost        a free disk outside the layer (series.csv's nLost > 0); the reason gives the largest count lost in any
              frame so far (and the strain it was first reached at, once it is more than the first count);
  sides       the boundary's sides not found for `side_failures` identifications in a row;
  stress      the normal stress, averaged over the last `stress_window` of strain, more than `stress_band`
              off the target (only with a servo).
Past `lost_limit` (a fraction of the disks) lost, check() raises RunStopped: the run stops, with status
'failed'.
"""


class RunStopped(RuntimeError):
    """The run is no longer the experiment asked for (its message is one line). A failure that is the run's result:
    studies/run_shear_box.py marks it so for a sweep (dem.sweep's STOPPED marker), which does not run it again."""


class RunHealth:
    def __init__(self, n_disks, pressure=None, lost_limit=0.01, side_failures=3, stress_band=0.2, stress_window=0.2,
                 warn=print):
        if not n_disks > 0:
            raise ValueError('n_disks must be > 0, got %r' % n_disks)
        self.n_disks, self.pressure, self.lost_limit = n_disks, pressure, lost_limit
        self.side_failures, self.stress_band, self.stress_window = side_failures, stress_band, stress_window
        self.warn = warn
        self.status = 'ok'
        self.reasons = []  # (cause, strain, text)
        self._seen = set()
        self._window = []  # (strain, normal stress)
        self._failed_in_a_row = 0
        self._last_failed_iter = None
        self._lost_most = 0  # the largest count of disks lost in a frame so far

    def _degrade(self, cause, strain, text):
        """Records `cause` (first seen at `strain`, described by `text`) and warns, once per cause."""
        if cause in self._seen:
            return
        self._seen.add(cause)
        self.reasons.append((cause, strain, text))
        if self.status == 'ok':
            self.status = 'degraded'
        self.warn('WARNING: run degraded at strain %.4g: %s' % (strain, text))

    def identification(self, iteration, status, period):
        """One identification's outcome (status 'ok' or a failure kind) at step `iteration`; identifications
        `period` steps apart or closer count as in a row. Returns the current run of failures."""
        if status == 'ok':
            self._failed_in_a_row = 0
        else:
            near = self._last_failed_iter is not None and iteration - self._last_failed_iter <= period
            self._failed_in_a_row = self._failed_in_a_row + 1 if near else 1
            self._last_failed_iter = iteration
        return self._failed_in_a_row

    def check(self, row):
        """One recorded frame (a dict with strain, nLost, normalStress). Raises RunStopped past the loss limit."""
        strain = row['strain']
        lost = int(row.get('nLost', 0))
        if lost > 0:
            self._degrade('lost', strain, '%d of %d disks lost (outside the layer)' % (lost, self.n_disks))
            self._most_lost(lost, strain)
        if lost > self.lost_limit * self.n_disks:
            self.status = 'failed'
            raise RunStopped('%d of %d disks lost by strain %.4g (more than %g %%): the box no longer holds its material'
                             % (lost, self.n_disks, strain, 100 * self.lost_limit))
        if self._failed_in_a_row >= self.side_failures:
            self._degrade('sides', strain, 'the boundary\'s sides not found for %d identifications in a row' % self._failed_in_a_row)
        if self.pressure:
            self._window.append((strain, row['normalStress']))
            while self._window and self._window[0][0] < strain - self.stress_window:
                self._window.pop(0)
            if self._window[-1][0] - self._window[0][0] >= 0.9 * self.stress_window:
                mean = sum(s for _, s in self._window) / len(self._window)
                if abs(mean / self.pressure - 1) > self.stress_band:
                    self._degrade('stress', strain, 'normal stress %.4g Pa over the last %g of strain, more than %g %% off the target %.4g Pa'
                                  % (mean, self.stress_window, 100 * self.stress_band, self.pressure))

    def _most_lost(self, lost, strain):
        """Keeps the 'lost' reason's text at the largest count of disks lost in a frame so far (`lost` at `strain`)."""
        if lost <= getattr(self, '_lost_most', 0):  # (absent in a RunHealth pickled by older code)
            return
        self._lost_most = lost
        k = next(k for k, r in enumerate(self.reasons) if r[0] == 'lost')
        cause, first, _ = self.reasons[k]
        text = '%d of %d disks lost (outside the layer)' % (lost, self.n_disks)
        self.reasons[k] = (cause, first, text if strain == first else '%s by strain %.4g' % (text, strain))

    def summary(self):
        """status ('ok', 'degraded' or 'failed'), and the causes as one line ('cause at strain X: text; ...', X where the
        cause was first seen; for 'lost' the text gives the largest count lost in a frame, e.g. 'lost at strain 1: 2 of
        400 disks lost (outside the layer) by strain 1.1')."""
        return dict(status=self.status, statusReason='; '.join('%s at strain %.4g: %s' % r for r in self.reasons))
