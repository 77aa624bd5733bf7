"""Disturbance: the joint torque d(t) of Section 4, d_i = Σ_k a_ik sin(ω_ik t) (N·m).

The default is the paper's: a slow sine plus a 100 Hz (200π rad/s) term per joint. It is a
joint torque, internal to the free-floating system, so total momentum stays conserved.
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from ffsm.systems.params import N_JOINTS, DisturbanceParams


@TemplateSystem.define("Disturbance_")
def Disturbance_(T):

    class Impl(LeafSystem_[T]):
        """Output ``d`` (7, N·m). ``DisturbanceParams(enabled=False)`` outputs zeros;
        ``scale`` multiplies every amplitude."""

        def _construct(self, params=None, converter=None):
            LeafSystem_[T].__init__(self, converter)
            self._params = (params or DisturbanceParams()).validate()
            scale = float(self._params.scale) if self._params.enabled else 0.0
            self._a = scale * np.asarray(self._params.amplitude, float)
            self._w = np.asarray(self._params.frequency, float)
            self._d = self.DeclareVectorOutputPort(
                "d", N_JOINTS, self._calc, prerequisites_of_calc={self.time_ticket()})

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, params=other._params, converter=converter)

        def _calc(self, context, out):
            # np.sum(·, axis=1) is this reduce, without its Python wrapper (runs per stage)
            out.SetFromVector(np.add.reduce(self._a * np.sin(self._w * context.get_time()), 1))

    return Impl


Disturbance = Disturbance_[None]
