"""A shear run's steady state: the means of its frames over the second half of the strain, each with the standard
error of a mean of correlated frames. Pure numpy (no YADE).

The frames of a run are correlated: a standard error from their scatter alone, as if they were independent, is too
small by the square root of the integrated autocorrelation time tau (in frames). For n frames of standard deviation
s, the error of their mean is s * sqrt(tau / n), with
    tau = 1 + 2 * sum_{t=1..M} rho(t),
rho the frames' normalised autocorrelation (estimated with the 1/n normalisation, through an FFT), summed up to
Sokal's automatic window: the smallest M with M >= C * tau(M), C = 5 (A. D. Sokal, Monte Carlo methods in
statistical mechanics, 1996; emcee's autocorr.integrated_time uses the same rule). The window sums the
autocorrelation where it is above its noise and stops before the noise of the longer lags adds up. The error is
trustworthy once the frames span many autocorrelation times (n >= 50 tau, emcee's rule; the columns give tau and
n so that a reader can judge). A tau below 1 (anti-correlated frames) is taken as 1: the error is never claimed
smaller than that of independent frames. On synthetic AR(1) series whose error is known the estimate is within a
few per cent of it (tests/yade/test_steady.py).

summary_columns() gives the run summary's columns (studies/run_shear_box.py's summary.csv): for each quantity Q of
QUANTITIES the mean QMean, its standard error QStderr and tau QTau [frames], over the frames whose strain is at
least half the last frame's, with steadyStrainFrom, steadyStrainTo and steadyFrames.
"""
import math

import numpy as np

C = 5.0  # Sokal's window constant: the window M is the smallest with M >= C * tau(M)
QUANTITIES = ('stressRatio', 'normalStress', 'solidFraction', 'dilatancy')  # series.csv's columns summarised
SHARE = 0.5  # the steady state: frames from this share of the last frame's strain on


def autocorrelation(x):
    """The normalised autocorrelation rho(t), t = 0 .. n-1, of the series x (its mean removed; 1/n normalisation,
    through an FFT); NaN for a constant series."""
    x = np.asarray(x, dtype=float)
    n = len(x)
    d = x - x.mean()
    f = np.fft.rfft(d, 2 * n)  # zero-padded: the circular correlation of 2n points is the linear one of n
    acf = np.fft.irfft(f * np.conj(f), 2 * n)[:n]
    return acf / acf[0] if acf[0] > 0 else np.full(n, np.nan)


def integrated_time(x, c=C):
    """(tau, M): the integrated autocorrelation time of the series x in samples, tau = 1 + 2 sum_{t=1..M} rho(t),
    and Sokal's window M, the smallest with M >= c * tau(M) (n - 1 when there is none: the series is too short
    for its correlation, and tau an underestimate). tau is at least 1 (see the module's docstring); NaN for a
    constant series or fewer than 2 samples."""
    x = np.asarray(x, dtype=float)
    if len(x) < 2:
        return float('nan'), 0
    rho = autocorrelation(x)
    if not np.isfinite(rho[0]):
        return float('nan'), 0
    taus = 2.0 * np.cumsum(rho) - 1.0  # tau(M) for M = 0 .. n-1
    ok = np.arange(len(taus)) >= c * taus
    m = int(np.argmax(ok)) if ok.any() else len(taus) - 1
    return max(1.0, float(taus[m])), m


def mean_and_error(x, c=C):
    """(mean, standard error, tau) of the finite values of the series x, the error from the integrated
    autocorrelation time tau (integrated_time). A constant series has error 0 and tau NaN; fewer than 2 values:
    error and tau NaN (no values: all NaN)."""
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    n = len(x)
    if n == 0:
        return float('nan'), float('nan'), float('nan')
    mean = float(x.mean())
    if n < 2:
        return mean, float('nan'), float('nan')
    var = float(x.var())
    if var == 0:
        return mean, 0.0, float('nan')
    tau, _ = integrated_time(x, c)
    return mean, math.sqrt(var * tau / n), tau


def summary_columns(frames, quantities=QUANTITIES, share=SHARE, c=C):
    """The steady state of a run's frames (series.csv's rows, dicts with 'strain' and the quantities): from the
    frames whose strain is at least `share` of the last frame's, {steadyStrainFrom, steadyStrainTo [strain],
    steadyFrames, and per quantity Q: QMean, QStderr (its unit), QTau [frames]}. NaN where there are no frames."""
    strain = np.array([float(f['strain']) for f in frames], dtype=float)
    last = strain[-1] if len(strain) else float('nan')
    sel = strain >= share * last if len(strain) else np.zeros(0, dtype=bool)
    out = dict(steadyStrainFrom=float(strain[sel].min()) if sel.any() else float('nan'),
               steadyStrainTo=float(last), steadyFrames=int(sel.sum()))
    for q in quantities:
        values = np.array([float(f[q]) for f, s in zip(frames, sel) if s], dtype=float)
        mean, err, tau = mean_and_error(values, c)
        out.update({q + 'Mean': mean, q + 'Stderr': err, q + 'Tau': tau})
    return out
