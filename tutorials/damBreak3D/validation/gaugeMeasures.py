# gaugeMeasures: onsets, time-weighted window means and medians of sampled series (times
# in s, increasing), for the 3D validation report.
import numpy as np

MEDIAN_STEP = 0.001  # s: medians are of the series sampled this often
PEAK_WINDOW = 0.005  # s: the running mean of P1 whose largest value is its impact peak, centred


def first_above(t, v, threshold, until=None):
    above = np.nonzero((v > threshold) & ((t <= until) if until is not None else True))[0]
    return float(t[above[0]]) if above.size else None


def window_means(t, v, lo, hi):
    """Time-weighted means of the piecewise-linear series over [lo, hi] (arrays)."""
    integral = np.concatenate([[0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) * np.diff(t))])

    def at(x):
        i = np.clip(np.searchsorted(t, x, "right") - 1, 0, len(t) - 2)
        dx = x - t[i]
        slope = (v[i + 1] - v[i]) / (t[i + 1] - t[i])
        return integral[i] + v[i] * dx + 0.5 * slope * dx * dx
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    return (at(hi) - at(lo)) / (hi - lo)


def centred_running_mean(t, v, width):
    """(times, means) at the samples whose centred window lies inside the series."""
    inside = (t - width / 2 >= t[0]) & (t + width / 2 <= t[-1])
    tc = t[inside]
    return tc, window_means(t, v, tc - width / 2, tc + width / 2)


def peak(t, v, width, until):
    """The largest centred running mean up to until, and its time (None where no mean is
    above 0: a sensor that stays dry has no peak time)."""
    tc, m = centred_running_mean(t, v, width)
    keep = tc <= until
    if not keep.any():
        return None, None
    i = int(np.argmax(m[keep]))
    value = float(m[keep][i])
    return value, float(tc[keep][i]) if value > 0 else None


def median_over(t, v, lo, hi):
    grid = np.arange(lo, hi + 1e-9, MEDIAN_STEP)
    return float(np.median(np.interp(grid, t, v)))
