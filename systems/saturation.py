"""ActuatorSaturation: u = sat(u_c) (eq. 8) and δc = sat(u_c) − u_c (eqs. 9-10)."""

from __future__ import annotations

import sys

import numpy as np
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from ffsm.systems.params import ActuatorParams, ParameterError


@TemplateSystem.define("ActuatorSaturation_", scope=sys.modules[__name__])  # no stack walk
def ActuatorSaturation_(T):

    class Impl(LeafSystem_[T]):
        """Input ``u_c`` (n); outputs ``u`` and ``delta_c`` (n each, N·m or N).

        ``u_max=None`` means healthy actuators: u = u_c and δc = 0 exactly; ``n`` (the number
        of joints) is then needed, else it is ``u_max``'s length (one number with ``n``: the
        same limit on every joint).
        """

        def _construct(self, u_max=None, n=None, converter=None):
            LeafSystem_[T].__init__(self, converter)
            if u_max is None:
                if n is None:
                    raise ParameterError("u_max", "healthy actuators (u_max None) need the number of joints n")
            else:
                if n is None:
                    n = len(np.atleast_1d(u_max))
                u_max = ActuatorParams(u_max if np.ndim(u_max) else float(u_max)).limits(prefix="", n=n)
            self._n = int(n)
            self._u_max = None if u_max is None else np.asarray(u_max, float)
            self._u_min = None if u_max is None else -self._u_max
            self._u_c = self.DeclareVectorInputPort("u_c", self._n)
            dep = {self._u_c.ticket()}
            self._u = self.DeclareVectorOutputPort("u", self._n, self._calc_u, prerequisites_of_calc=dep)
            self._delta_c = self.DeclareVectorOutputPort(
                "delta_c", self._n, self._calc_delta, prerequisites_of_calc=dep
            )

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, u_max=other._u_max, n=other._n, converter=converter)

        @property
        def u_max(self):
            return None if self._u_max is None else self._u_max.copy()

        def _sat(self, u_c):
            # np.clip's result, without its Python wrapper (this runs at every stage)
            return u_c if self._u_max is None else np.minimum(np.maximum(u_c, self._u_min), self._u_max)

        def delta_c(self, u_c):
            """δc = sat(u_c) − u_c (eq. 10) of a command, or of commands stacked on the last axis."""
            return self._sat(u_c) - u_c

        def _calc_u(self, context, out):
            out.SetFromVector(self._sat(self._u_c.Eval(context)))

        def _calc_delta(self, context, out):
            out.SetFromVector(self.delta_c(self._u_c.Eval(context)))

    return Impl


ActuatorSaturation = ActuatorSaturation_[None]
