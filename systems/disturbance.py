"""Disturbance: the joint torque d(t) of Section 4, d_i = Σ_k a_ik sin(ω_ik t) (N·m; N on a
prismatic joint), one row of terms per joint.

The default is the paper's: a slow sine plus a 100 Hz (200π rad/s) term per joint. It is a
joint torque, internal to the free-floating system, so total momentum stays conserved.
"""

from __future__ import annotations

import sys

import numpy as np
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from ffsm.systems.params import DisturbanceParams


@TemplateSystem.define("Disturbance_", scope=sys.modules[__name__])  # no stack walk
def Disturbance_(T):

    class Impl(LeafSystem_[T]):
        """Output ``d`` (n). ``DisturbanceParams(enabled=False)`` outputs zeros; ``scale``
        multiplies every amplitude. ``n`` (default: the amplitude's rows) is the number of
        joints; one row of amplitudes and frequencies then stands for every joint."""

        def _construct(self, params=None, n=None, converter=None):
            LeafSystem_[T].__init__(self, converter)
            self._params = (params or DisturbanceParams()).validate(n=n)
            if n is None:
                n = len(self._params.amplitude) if isinstance(self._params.amplitude[0], (list, tuple)) else 1
            self._n = n
            self._a, self._w = self._params.arrays(n)
            self._d = self.DeclareVectorOutputPort("d", n, self._calc, prerequisites_of_calc={self.time_ticket()})

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, params=other._params, n=other._n, converter=converter)

        def values(self, t):
            """d(t) (n), or d at each of the times ``t`` (an ndarray: len(t) × n), the same
            numbers either way."""
            if not isinstance(t, np.ndarray):  # np.sum(·, axis=1) is this reduce, without its wrapper (runs per stage)
                return np.add.reduce(self._a * np.sin(self._w * t), 1)
            return np.add.reduce(self._a * np.sin(self._w * np.asarray(t)[:, None, None]), 2)

        def _calc(self, context, out):
            out.SetFromVector(self.values(context.get_time()))

    return Impl


Disturbance = Disturbance_[None]
