"""The χ² distribution's tail and quantile for whole degrees of freedom, in plain Python (no ROS).

Every χ² the package uses has a whole number of degrees of freedom k (the residual tests'
lags and ranks, a region's parameters, a spectrum's two), and for those the tail has a closed
form, a finite sum of positive terms (no cancellation):

* k even: Q = e^(−h)·Σ_{i<k/2} h^i/i!, with h = x/2;
* k odd: Q = erfc(√h) + e^(−h)·Σ_{1≤i≤(k−1)/2} h^(i−½)/Γ(i + ½).

The terms are summed in logarithms, so that a tail of 1e-250 (a residual test of a bad model)
keeps its digits.  The quantile is Newton's iteration in log x on the log of the smaller tail
(the lower one by its series), from the Wilson–Hilferty approximation or the series' first
term.  Both agree with ``scipy.stats.chi2`` to within 1e-12 relative (the tests hold them to
it), without importing scipy, which took a third of a lab bag's fit.
"""

import math
import operator
import statistics

_NEWTON_STEPS = 100
_LARGEST_STEP = 20.0
"""The largest step of log x: a factor of e^20, which the lowest quantiles need."""


def _checked_dof(dof: int) -> int:
    try:
        whole = operator.index(dof)     # an int or numpy's, not a float or a bool
    except TypeError:
        whole = 0
    if isinstance(dof, bool) or whole < 1:
        raise ValueError(f'χ² needs a whole number of degrees of freedom ≥ 1, got {dof!r}')
    return whole


def _log_sum_exp(logs: list[float]) -> float:
    top = max(logs)
    if top == -math.inf:
        return top
    return top + math.log(math.fsum(math.exp(value - top) for value in logs))


def _log_sf(x: float, dof: int) -> float:
    """Return log P(χ²(dof) > x) for x > 0."""
    half = x / 2.0
    log_half = math.log(half)
    if dof % 2 == 0:
        logs = [i * log_half - math.lgamma(i + 1.0) for i in range(dof // 2)]
        return -half + _log_sum_exp(logs)
    erfc = math.erfc(math.sqrt(half))
    logs = [-half + (i - 0.5) * log_half - math.lgamma(i + 0.5)
            for i in range(1, (dof + 1) // 2)]
    if erfc > 0.0:
        logs.append(math.log(erfc))
    return _log_sum_exp(logs) if logs else -math.inf


def chi2_sf(x: float, dof: int) -> float:
    """Return P(χ²(dof) > x): 1 for x ≤ 0, 0 for x = ∞ (``scipy.stats.chi2.sf``)."""
    dof = _checked_dof(dof)
    if math.isnan(x):
        return math.nan
    if x <= 0.0:
        return 1.0
    if math.isinf(x):
        return 0.0
    return min(1.0, math.exp(_log_sf(x, dof)))


def _log_pdf(x: float, dof: int) -> float:
    half_dof = dof / 2.0
    return ((half_dof - 1.0) * math.log(x) - x / 2.0 - half_dof * math.log(2.0)
            - math.lgamma(half_dof))


def _log_cdf(x: float, dof: int) -> float:
    """Return log P(χ²(dof) ≤ x) for 0 < x ≤ dof, from the lower incomplete gamma's series."""
    a, half = dof / 2.0, x / 2.0
    term = total = 1.0
    n = 1
    while term > 1e-17 * total:
        term *= half / (a + n)
        total += term
        n += 1
    return a * math.log(half) - half - math.lgamma(a + 1.0) + math.log(total)


def _log_lower(x: float, dof: int) -> float:
    """Return log P(χ²(dof) ≤ x) for x > 0."""
    if x <= dof:
        return _log_cdf(x, dof)
    return math.log(-math.expm1(_log_sf(x, dof)))


def chi2_ppf(probability: float, dof: int) -> float:
    """Return the ``probability`` quantile of χ²(dof), for 0 < probability < 1."""
    dof = _checked_dof(dof)
    if not 0.0 < probability < 1.0:
        raise ValueError(f'a quantile needs a probability in (0, 1), got {probability}')
    if dof == 2:
        return -2.0 * math.log1p(-probability)
    upper = probability >= 0.5
    if upper:
        z = statistics.NormalDist().inv_cdf(probability)
        scale = 2.0 / (9.0 * dof)
        x = max(dof * (1.0 - scale + z * math.sqrt(scale)) ** 3, 1e-3 * dof)
    else:
        # P ≤ h^a/Γ(a + 1) (h = x/2, a = k/2), so this x is at most the quantile, and close
        # to it for small probabilities.
        a = dof / 2.0
        x = 2.0 * math.exp((math.log(probability) + math.lgamma(a + 1.0)) / a)
        if x == 0.0:
            return 0.0      # below the smallest double, as scipy's is
    # Newton's iteration on the log of the smaller tail, which keeps its digits (log Q above
    # the median, log P below it: the median of χ²(k) is below k), against log x, which keeps
    # x positive: d(log Q)/d(log x) = −x·f/Q and d(log P)/d(log x) = x·f/P.
    target = math.log1p(-probability) if upper else math.log(probability)
    for _ in range(_NEWTON_STEPS):
        log_tail = _log_sf(x, dof) if upper else _log_lower(x, dof)
        slope = math.exp(math.log(x) + _log_pdf(x, dof) - log_tail)
        step = (log_tail - target) / (-slope if upper else slope)
        following = x * math.exp(-max(-_LARGEST_STEP, min(_LARGEST_STEP, step)))
        if abs(following - x) <= 4.0 * math.ulp(x):
            return following
        x = following
    return x
