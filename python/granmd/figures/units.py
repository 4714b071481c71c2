"""granmd's units for the figures: the strings of src/granmd/core/units.hpp (docs/analysis.md,
"Units"; tests/analysis/test_units.cpp checks that the two agree).

m = 1, R1 = 1, k_B = 1 and the paper's V0 = 10 in the energy unit eps: lengths in R1, energies
and temperatures in eps = V0/10, times in tau = R1 sqrt(m/eps), velocities in R1/tau.

The figures take a column's unit from its table (`Table.unit`: analysis.h5 or the CSV header) and
use the constants here only where a file carries none (thermo.csv, trajectory.h5); `latex` renders a
unit string for an axis label.
"""
from __future__ import annotations

STATEMENT = ("lengths in R1; energies and temperatures in eps = V0/10 (V0 = 10 eps, k_B = 1, m = 1); "
             "times in tau = R1 sqrt(m/eps); velocities in R1/tau")

LENGTH = "R1"
AREA = "R1^2"
AREA_DENSITY = "1/R1^2"
WAVENUMBER = "1/R1"
TIME = "tau"
ENERGY = "eps"
TEMPERATURE = "eps/k_B"
VELOCITY = "R1/tau"
INVERSE_VELOCITY = "tau/R1"
DIMENSIONLESS = "1"
PARTICLES = "particles"
LATTICE_LENGTH = "lattice units"
LATTICE_SITES = "lattice sites"

# Axis-label renderings; the time axis also says what tau is.
_LATEX = {
    LENGTH: r"$R_1$",
    AREA: r"$R_1^2$",
    AREA_DENSITY: r"$R_1^{-2}$",
    WAVENUMBER: r"$R_1^{-1}$",
    TIME: r"$\tau = R_1\sqrt{m/\epsilon}$",
    ENERGY: r"$\epsilon$",
    TEMPERATURE: r"$\epsilon/k_B$",
    VELOCITY: r"$R_1/\tau$",
    INVERSE_VELOCITY: r"$\tau/R_1$",
}


def latex(unit: str) -> str:
    """A unit string as it appears in an axis label (unknown strings as they are)."""
    return _LATEX.get(unit, unit)


def label(quantity: str, unit: str) -> str:
    """'quantity  [unit]' for an axis; no brackets for a dimensionless quantity."""
    if not unit or unit == DIMENSIONLESS:
        return quantity
    return f"{quantity}  [{latex(unit)}]"
