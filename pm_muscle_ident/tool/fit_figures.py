"""The figure of one fit (``pm-muscle fit --plot DIR``): Bode with its band, and residuals.

The top row is the continuous model's Bode plot with the band that holds 99 % of the plants
drawn from the fit's covariance (:func:`~pm_muscle_ident.core.uncertainty.frequency_band`),
and each record's empirical response with its simultaneous 99 % band
(:mod:`~pm_muscle_ident.core.spectral`) around the shaped loop's crossover, the range
checked shaded, red lines where the fit's discrete response leaves the band;
the bottom row is ``resid``'s: the residuals' autocorrelation and their cross-correlation
with the input, against the 99 % band of one lag.
"""

import numpy as np

from pm_muscle_ident.core.residuals import independence_text, whiteness_text
from pm_muscle_ident.core.uncertainty import BAND_LEVEL, frequency_band
from pm_muscle_ident.reproduction.figures import pyplot
from pm_muscle_ident.reproduction.fitting import FittedBag
from pm_muscle_sim.model import units

FIGURE_SUFFIX = '_fit.png'


def _bode(axes, item, omega):
    magnitude_axis, phase_axis = axes
    band = frequency_band(item.result, omega)
    gain = units.plant_gain_si_to_paper(1.0)
    to_db = lambda values: 20.0 * np.log10(gain * values)  # noqa: E731
    magnitude_axis.fill_between(omega, to_db(band.magnitude_low),
                                to_db(band.magnitude_high), color='C0', alpha=0.25,
                                label=f'{100 * BAND_LEVEL:g} % of the plants the fit allows')
    magnitude_axis.semilogx(omega, to_db(band.magnitude), 'C0', label='the fit')
    phase_axis.fill_between(omega, band.phase_low, band.phase_high, color='C0',
                            alpha=0.25)
    phase_axis.semilogx(omega, band.phase_deg, 'C0')
    for number, check in enumerate(item.spectral):
        if check.estimate is None:
            continue
        _spectral(axes, check, to_db, f'C{number + 1}',
                  f'spa, record {number + 1}' if len(item.spectral) > 1 else 'spa')
    magnitude_axis.set_ylabel('magnitude [dB re 1 cm/V]')
    phase_axis.set_ylabel('phase [deg]')
    for axis in axes:
        axis.set_xscale('log')
        axis.set_xlabel('frequency [rad/s]')
        axis.grid(True, which='both', alpha=0.3)
    magnitude_axis.legend(fontsize=8)


def _spectral(axes, check, to_db, colour, label):
    """Draw a record's empirical response, its band, and the range checked against it."""
    magnitude_axis, phase_axis = axes
    estimate = check.estimate
    low_m, high_m, low_p, high_p = estimate.band()
    omega = estimate.omega
    # a band that reaches |G| = 0 is drawn down to 40 dB below the estimate
    floor = np.abs(estimate.response) / 100.0
    magnitude_axis.fill_between(omega, to_db(np.maximum(low_m, floor)), to_db(high_m),
                                color=colour, alpha=0.2)
    magnitude_axis.semilogx(omega, to_db(np.abs(estimate.response)), colour + '--',
                            label=f'{label} ({estimate.lags} lags), simultaneous 99 % band')
    phase_axis.fill_between(omega, low_p, high_p, color=colour, alpha=0.2)
    phase_axis.semilogx(omega, np.degrees(np.unwrap(np.angle(estimate.response))),
                        colour + '--')
    # The fit as spa sees it: sampled, with its hold (what the check compares).
    magnitude_axis.semilogx(omega, to_db(np.abs(check.model)), colour + ':',
                            label='the fit, sampled (held against the band)')
    phase_axis.semilogx(omega, np.degrees(np.unwrap(np.angle(check.model))), colour + ':')
    if check.checked is not None:
        for axis in axes:
            axis.axvspan(*check.checked, color='0.5', alpha=0.08)
    for frequency in check.outside:
        magnitude_axis.axvline(frequency, color='C3', alpha=0.3, lw=0.8)


def _correlations(axes, analysis):
    auto_axis, cross_axis = axes
    lags = np.arange(1, analysis.autocorrelation.size + 1)
    auto_axis.stem(lags, analysis.autocorrelation, basefmt=' ')
    cross_axis.stem(analysis.cross_lags, analysis.cross_correlation, basefmt=' ')
    auto_axis.set_title('autocorrelation of the residuals: ' + whiteness_text(
        analysis.whiteness_passed, analysis.whiteness_p), fontsize=9)
    cross_axis.set_title('cross-correlation with u: ' + independence_text(
        analysis.cross_correlation_passed, analysis.cross_correlation_p), fontsize=9)
    for axis in axes:
        axis.axhspan(-analysis.band, analysis.band, color='C1', alpha=0.2,
                     label='99 % band of one lag')
        axis.set_xlabel('lag [samples]')
        axis.grid(True, alpha=0.3)
    auto_axis.legend(fontsize=8)


def fit_figure(item: FittedBag, path: str) -> None:
    """Write the figure of a :class:`~pm_muscle_ident.reproduction.fitting.FittedBag`."""
    plt = pyplot()
    fig, axes = plt.subplots(2, 2, figsize=(11, 7))
    nyquist = np.pi / item.result.sample_time
    omega = np.logspace(-2, np.log10(nyquist), 300)
    _bode(axes[0], item, omega)
    _correlations(axes[1], item.result.residuals)
    fig.suptitle(f'{item.model.name}: {item.result.structure.upper()}({item.result.order}), '
                 f'nk = {item.result.delay}, fit {item.model.fit_percent:.1f} %')
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
