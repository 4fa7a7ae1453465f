"""dem.steady: the standard error of a mean of correlated frames, from the integrated autocorrelation time with
Sokal's automatic window, on synthetic AR(1) series whose true error is known."""
import math

import numpy as np
import pytest

from dem import steady


def ar1(phi, n, rng, burn=1000):
    """x_t = phi x_{t-1} + e_t, e_t standard normal, started in its stationary law and run in for `burn` steps."""
    e = rng.standard_normal(n + burn)
    x = np.empty(n + burn)
    x[0] = e[0] / math.sqrt(1 - phi ** 2)
    for t in range(1, n + burn):
        x[t] = phi * x[t - 1] + e[t]
    return x[burn:]


def true_error(phi, n):
    """The exact standard error of the mean of n values of the stationary AR(1) (variance 1 / (1 - phi^2),
    autocorrelation phi^t): sqrt(var / n * (1 + 2 sum_{t<n} (1 - t/n) phi^t))."""
    t = np.arange(1, n)
    return math.sqrt(1 / (1 - phi ** 2) / n * (1 + 2 * np.sum((1 - t / n) * phi ** t)))


@pytest.mark.parametrize('phi, n', [(0.0, 2000), (0.5, 2000), (0.9, 20000)])
def test_the_error_of_correlated_ar1_means_is_the_true_one(phi, n):
    """Over 100 series (fixed seed) of AR(1) with tau = (1 + phi) / (1 - phi) = 1, 3 and 19 samples, each n >= 100
    tau: the estimated error averages to the exact one within 5 % (its spread over the series, 3 to 7 %, makes that
    mean good to about 1 %), no single estimate is off by more than 30 %, tau averages to the true one within 8 %,
    and the mean lies within 1.96 estimated errors of 0 in 90 to 99 % of the series (95 % expected)."""
    rng = np.random.default_rng(20261215)
    res = np.array([steady.mean_and_error(ar1(phi, n, rng)) for _ in range(100)])
    ratio = res[:, 1] / true_error(phi, n)
    assert abs(ratio.mean() - 1) < 0.05 and np.all(np.abs(ratio - 1) < 0.3), (ratio.mean(), ratio.min(), ratio.max())
    assert res[:, 2].mean() == pytest.approx((1 + phi) / (1 - phi), rel=0.08)
    assert 0.90 <= np.mean(np.abs(res[:, 0]) < 1.96 * res[:, 1]) <= 0.99


def test_independent_frames_give_the_naive_error_and_a_window_of_a_few_lags():
    x = np.random.default_rng(3).standard_normal(5000)
    mean, err, tau = steady.mean_and_error(x)
    assert err == pytest.approx(x.std() / math.sqrt(len(x)), rel=0.15) and tau >= 1
    assert steady.integrated_time(x)[1] < 20  # the window stops where the noise of the lags starts


def test_degenerate_series():
    assert steady.mean_and_error([2.0, 2.0, 2.0]) == (2.0, 0.0, pytest.approx(float('nan'), nan_ok=True))
    mean, err, tau = steady.mean_and_error([1.0])
    assert mean == 1.0 and math.isnan(err) and math.isnan(tau)
    assert all(math.isnan(v) for v in steady.mean_and_error([]))
    mean, err, _ = steady.mean_and_error([1.0, float('nan'), 3.0, float('inf'), 2.0])  # only finite values count
    assert mean == 2.0 and err > 0
    anti = ar1(-0.5, 2000, np.random.default_rng(1))  # anti-correlated: never a smaller error than independent ones'
    assert steady.mean_and_error(anti)[2] == 1.0


def test_summary_columns_take_the_second_half_of_the_strain():
    frames = [dict(strain=0.01 * k, stressRatio=0.3 if k >= 50 else 9.0, normalStress=1e5 + k, solidFraction=0.8,
                   dilatancy=0.01) for k in range(1, 101)]
    c = steady.summary_columns(frames)
    assert c['steadyFrames'] == 51 and c['steadyStrainFrom'] == pytest.approx(0.5) and c['steadyStrainTo'] == 1.0
    assert c['stressRatioMean'] == pytest.approx(0.3) and c['stressRatioStderr'] < 1e-12
    assert c['normalStressMean'] == pytest.approx(1e5 + 75) and c['normalStressStderr'] > 0
    assert {q + s for q in steady.QUANTITIES for s in ('Mean', 'Stderr', 'Tau')} <= set(c)
    empty = steady.summary_columns([])
    assert empty['steadyFrames'] == 0 and math.isnan(empty['stressRatioMean'])
