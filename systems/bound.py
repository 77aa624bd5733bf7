"""PerformanceBound: ρ(t) = (ρ0 − ρ∞) e^(−l0 t) + ρ∞ for every joint (eq. 22)."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from ffsm.systems.params import N_JOINTS, BoundParams


def rho(params: BoundParams, t):
    """Eq. (22) at time(s) t: a float, an array, or an AutoDiffXd."""
    return (params.rho0 - params.rho_inf) * np.exp(-params.l0 * t) + params.rho_inf


@TemplateSystem.define("PerformanceBound_")
def PerformanceBound_(T):

    class Impl(LeafSystem_[T]):
        """Output ``rho`` (7): the same ρ(t) of eq. (22) for each joint."""

        def _construct(self, params=None, converter=None):
            LeafSystem_[T].__init__(self, converter)
            self._params = (params or BoundParams()).validate()
            self._rho = self.DeclareVectorOutputPort(
                "rho", N_JOINTS, self._calc, prerequisites_of_calc={self.time_ticket()})

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, params=other._params, converter=converter)

        def _calc(self, context, out):
            out.SetFromVector(np.full(N_JOINTS, rho(self._params, context.get_time())))

    return Impl


PerformanceBound = PerformanceBound_[None]
