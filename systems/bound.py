"""PerformanceBound: ρ_i(t) = (ρ0_i − ρ∞_i) e^(−l0_i t) + ρ∞_i for every joint (eq. 22)."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder

from ffsm.systems.params import BoundParams, ParameterError
from ffsm.systems.trajectory import exponential_source


def rho(params: BoundParams, t, n: int = 1):
    """Eq. (22) at time t, one entry per joint (n; one number in the parameters stands for
    every joint)."""
    r0, ri, l0 = params.arrays(n)
    return (r0 - ri) * np.exp(-l0 * t) + ri


def PerformanceBound(params: BoundParams | None = None, n: int | None = None) -> Diagram:
    """A Diagram around one Drake ``TrajectorySource``, output ``rho`` (n): ρ(t) of eq. (22) for every joint,
    exactly (an ``ExponentialPlusPiecewisePolynomial``, evaluated in C++). ``n``, the number of
    joints, defaults to the parameters' length when some has one entry per joint."""
    p = params or BoundParams()
    if n is None:
        n = max(len(np.atleast_1d(v)) for v in (p.rho0, p.rho_inf, p.l0))
        if n == 1:
            raise ParameterError(
                "n", "give the number of joints: the bound's parameters are one number for every joint"
            )
    r0, ri, l0 = p.arrays(n)
    builder = DiagramBuilder()
    if np.all(l0 == l0[0]):  # one rate: one exponential for every joint
        source = exponential_source((r0 - ri).reshape(-1, 1), [l0[0]], ri)
    else:  # a rate per joint: one exponential per joint, on the diagonal
        source = exponential_source(np.diag(r0 - ri), l0, ri)
    source = builder.AddNamedSystem("exponential", source)
    builder.ExportOutput(source.get_output_port(), "rho")
    diagram = builder.Build()
    diagram.set_name("bound")
    return diagram
