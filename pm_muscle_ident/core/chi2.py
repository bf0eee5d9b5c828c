"""The χ² distribution's tail and quantile, from scipy.special (no ROS).

The same values as ``scipy.stats.chi2.sf`` and ``.ppf`` (those call these functions), without
importing scipy.stats, which takes longer than a fit of a lab's bag.
"""

import scipy.special


def chi2_sf(x: float, dof: float) -> float:
    """Return P(χ²(dof) > x): 1 for x ≤ 0."""
    return float(scipy.special.chdtrc(dof, x))


def chi2_ppf(probability: float, dof: float) -> float:
    """Return the ``probability`` quantile of χ²(dof), for 0 < probability < 1."""
    if not 0.0 < probability < 1.0:
        raise ValueError(f'a quantile needs a probability in (0, 1), got {probability}')
    return float(2.0 * scipy.special.gammaincinv(dof / 2.0, probability))
