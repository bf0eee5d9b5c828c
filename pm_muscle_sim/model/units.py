"""Unit conversions between SI (on the wire, in the cores) and the paper's units.

The paper writes its muscle model in kPa, mm and N, and its transfer functions (Table 1,
eq. 14, the PID) in cm/V and V/cm (see the design brief, section 2).  Every conversion
between those and SI lives here, so that no other module multiplies by a bare 1000.
"""

from typing import TYPE_CHECKING, TypeVar

if TYPE_CHECKING:
    import numpy as np
    from numpy.typing import NDArray

Quantity = TypeVar('Quantity', float, 'NDArray[np.float64]')
"""A number or an array of numbers: each conversion returns what it is given."""

STANDARD_GRAVITY = 9.80665
"""Standard gravity [m/s²]."""

ATMOSPHERIC_PRESSURE = 101325.0
"""Atmospheric pressure [Pa], the reference for gauge pressures."""

PA_PER_KPA = 1.0e3
PA_PER_BAR = 1.0e5
M_PER_MM = 1.0e-3
M_PER_CM = 1.0e-2


def bar_to_pa(pressure_bar: Quantity) -> Quantity:
    """Convert bar to Pa."""
    return pressure_bar * PA_PER_BAR


def pa_to_bar(pressure_pa: Quantity) -> Quantity:
    """Convert Pa to bar."""
    return pressure_pa / PA_PER_BAR


def gauge_to_absolute(gauge_pa: Quantity) -> Quantity:
    """Convert a gauge pressure [Pa] to an absolute pressure [Pa]."""
    return gauge_pa + ATMOSPHERIC_PRESSURE


def mm_to_m(length_mm: Quantity) -> Quantity:
    """Convert mm to m."""
    return length_mm * M_PER_MM


def m_to_mm(length_m: Quantity) -> Quantity:
    """Convert m to mm."""
    return length_m / M_PER_MM


def plant_gain_si_to_paper(gain_m_per_volt: Quantity) -> Quantity:
    """Convert a plant gain from SI m/V to the paper's cm/V."""
    return gain_m_per_volt / M_PER_CM


def controller_gain_paper_to_si(gain_volt_per_cm: Quantity) -> Quantity:
    """Convert a controller gain from the paper's V/cm to SI V/m."""
    return gain_volt_per_cm / M_PER_CM
