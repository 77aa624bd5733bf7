"""The common controller interface shared by the PPC controller and the baselines.

Inputs: ``x`` (27, the plant state), ``q_d``, ``qdot_d``, ``qddot_d``, ``rho`` (7 each),
``delta_c`` (7, saturation degree δc of eq. 10). Outputs: ``u_c`` and ``s`` (7 each), plus
each controller's own diagnostics. The law is computed once per context in one cache
entry that depends on every input but ``delta_c`` and on the continuous state; every
output reads that entry, so no output feeds through from ``delta_c`` (the saturation
feedback is no algebraic loop). Only the state derivatives read ``delta_c``.

The controller holds its own *nominal* plant (masses scaled, by default to 90 %) and
evaluates H0, c0 there at the measured full state; it never sees the true plant.
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, LeafSystem, ValueProducer

from ffsm.models.dynamics import ReducedDynamics
from ffsm.models.plant import JOINT_Q, JOINT_V, NQ, NV, make_nominal_plant
from ffsm.systems.params import N_JOINTS, positive

X_JOINT_V = slice(NQ + JOINT_V.start, NQ + JOINT_V.stop)  # joint rates inside x


class JointSpaceController(LeafSystem):
    """Base class. Subclasses set ``OUTPUTS`` (name → size; ``u_c`` and ``s`` first),
    implement ``compute(x, q_d, qdot_d, qddot_d, rho, xc) -> law`` (an object with an
    attribute per output but ``bound_crossed``, which this class sets from ``law.z``) and,
    with states, ``state_derivative(law, xc, delta_c)``, where ``delta_c()`` returns δc: it is
    evaluated only when called, so that the saturation block is not run for a state equation
    that does not read δc (e.g. Ω̇ inside its dead zone)."""

    OUTPUTS: dict[str, int] = {"u_c": N_JOINTS, "s": N_JOINTS}
    #: A non-finite u_c (only ever seen in an integrator's wild trial stage) is replaced by
    #: ±U_C_GUARD N·m (NaN by +U_C_GUARD), so that error control rejects the stage instead of
    #: the plant aborting the run on a NaN actuation. The simulator's monitor treats
    #: a guarded law (``law.guarded``) at an accepted step as a failure.
    U_C_GUARD = 1e12

    def __init__(self, *, initial_state=(), nominal=None, mass_scale: float = 0.9,
                 model_url: str | None = None):
        super().__init__()
        if nominal is None:
            positive("model.nominal_mass_scale", mass_scale)
            kwargs = {} if model_url is None else {"url": model_url}
            nominal = make_nominal_plant(mass_scale, **kwargs)
        self.nominal_plant, nominal_context = nominal
        self._dynamics = ReducedDynamics(self.nominal_plant, nominal_context)

        self._x = self.DeclareVectorInputPort("x", NQ + NV)
        self._q_d = self.DeclareVectorInputPort("q_d", N_JOINTS)
        self._qdot_d = self.DeclareVectorInputPort("qdot_d", N_JOINTS)
        self._qddot_d = self.DeclareVectorInputPort("qddot_d", N_JOINTS)
        self._rho = self.DeclareVectorInputPort("rho", N_JOINTS)
        self._delta_c = self.DeclareVectorInputPort("delta_c", N_JOINTS)

        self._nx = len(initial_state)
        if self._nx:
            self.DeclareContinuousState(BasicVector(np.asarray(initial_state, float)))
        law_inputs = [self._x, self._q_d, self._qdot_d, self._qddot_d, self._rho]
        self._law = self.DeclareCacheEntry(
            "control law", ValueProducer(allocate=lambda: AbstractValue.Make(object()),
                                         calc=self._calc_law),
            prerequisites_of_calc={p.ticket() for p in law_inputs} | {self.xc_ticket()})
        self.evaluations = 0  # number of law computations (for `ffsm bench`)
        self.reused = 0       # cache fills served by the last computation (see _calc_law)
        self.guarded = 0      # evaluations whose u_c was not finite (see U_C_GUARD)
        self._last = None     # (inputs and state, law) of the last computation
        for name, size in self.OUTPUTS.items():
            self.DeclareVectorOutputPort(
                name, size, self._output_calc(name),
                prerequisites_of_calc={self._law.ticket()})

    # ------------------------------------------------------------------ plumbing
    def _output_calc(self, name):
        def calc(context, out):
            out.SetFromVector(getattr(self._law.Eval(context), name))
        return calc

    def _calc_law(self, context, value):
        """Fills the law cache entry. The law is a pure function of the five inputs and the
        state, so when they equal those of the last computation bit for bit, that law is
        reused: an error-controlled integrator rewrites the step's initial state before
        each attempt, which invalidates Drake's cache although nothing changed, and the law
        there was already computed for the log and the monitor at the end of the last step."""
        xc = context.get_continuous_state_vector().CopyToVector() if self._nx else np.zeros(0)
        inputs = (self._x.Eval(context), self._q_d.Eval(context), self._qdot_d.Eval(context),
                  self._qddot_d.Eval(context), self._rho.Eval(context), xc)
        key = np.concatenate(inputs)
        if self._last is not None and np.array_equal(key, self._last[0]):
            self.reused += 1
            value.set_value(self._last[1])
            return
        self.evaluations += 1
        law = self.compute(*inputs)
        law.bound_crossed = np.array([float(np.abs(law.z).max() >= 1.0)])
        law.guarded = not (np.abs(law.u_c) < self.U_C_GUARD).all()
        if law.guarded:
            self.guarded += 1
            law.u_c = np.clip(np.nan_to_num(law.u_c, nan=self.U_C_GUARD), -self.U_C_GUARD, self.U_C_GUARD)
        self._last = (key, law)
        value.set_value(law)

    def law(self, context):
        """The cached law (all outputs and intermediates) at ``context``."""
        return self._law.Eval(context)

    def DoCalcTimeDerivatives(self, context, derivatives):
        if not self._nx:
            return
        xc = context.get_continuous_state_vector().CopyToVector()
        derivatives.get_mutable_vector().SetFromVector(
            self.state_derivative(self._law.Eval(context), xc, lambda: self._delta_c.Eval(context)))

    @staticmethod
    def errors(x, q_d, qdot_d, rho):
        """q, q̇ (joint parts of x), e1, e2 (eq. 11) and z = e1/ρ."""
        q, v = x[JOINT_Q], x[X_JOINT_V]
        e1 = q - q_d
        return q, v, e1, v - qdot_d, e1 / rho

    def nominal_dynamics(self, x):
        """(H0, c0) of the nominal model at full plant state x."""
        return self._dynamics(x)

    # ------------------------------------------------------------------ to override
    def compute(self, x, q_d, qdot_d, qddot_d, rho, xc):
        raise NotImplementedError

    def state_derivative(self, law, xc, delta_c):
        raise NotImplementedError
