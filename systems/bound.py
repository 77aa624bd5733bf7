"""PerformanceBound: ρ(t) = (ρ0 − ρ∞) e^(−l0 t) + ρ∞ for every joint (eq. 22)."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder

from ffsm.systems.params import N_JOINTS, BoundParams
from ffsm.systems.trajectory import exponential_source


def rho(params: BoundParams, t):
    """Eq. (22) at time(s) t: a float, an array, or an AutoDiffXd."""
    return (params.rho0 - params.rho_inf) * np.exp(-params.l0 * t) + params.rho_inf


def PerformanceBound(params: BoundParams | None = None) -> Diagram:
    """A Diagram around one Drake ``TrajectorySource``, output ``rho`` (7): ρ(t) of eq. (22) for every joint,
    exactly (an ``ExponentialPlusPiecewisePolynomial``, evaluated in C++)."""
    p = (params or BoundParams()).validate()
    builder = DiagramBuilder()
    source = builder.AddNamedSystem("exponential", exponential_source(
        np.full((N_JOINTS, 1), p.rho0 - p.rho_inf), [p.l0], np.full(N_JOINTS, p.rho_inf)))
    builder.ExportOutput(source.get_output_port(), "rho")
    diagram = builder.Build()
    diagram.set_name("bound")
    return diagram
