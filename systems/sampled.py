"""The sampled-data wiring of a controller kind (scenario ``controller.sample_period`` T):
the sampling, the hold, the compute delay, the discrete adaptation and the stacked log around
a kind's law (``compute``) and states (``state_derivative``), for every kind alike.

Per sample t_k = kT (a periodic unrestricted update; an initialization event computes the
law at the initial state, so the command held over [0, T) is not zero):

1. ``adaptation: discrete`` (the default): the kind's states are discrete states, stepped
   once per sample by ``discrete_update`` (forward Euler by default, see below) from the
   law of the previous sample, the state it was computed from and δc at the sample (the
   saturation degree of the command applied over the interval that ends there);
   ``adaptation: continuous``: they stay continuous states, integrated with the latest
   sample's quantities (s, Θ, H0, a regressor: a zero-order hold on the adaptive laws'
   inputs) and the live state and δc.
2. The law from the sampled inputs and the (new) states; counted in ``samples`` and the
   kind's ``evaluations``.
3. The command is a discrete state (the hold): ``u_c`` is its state output port, so between
   samples nothing of the controller runs in Python. With ``compute_delay`` d ∈ (0, T], a
   second periodic event at t_k + d applies the command computed at t_k (the previous one
   until then).
4. The monitor's checks (``monitor``: a callable set by the simulator) run on the sample.
5. The log: every output but e1, z (rebuilt from the logged x, q_d, ρ by ``live_log``) and
   ``bound_crossed``, stacked into one discrete state written at the events and logged
   through its state output port (``adaptation: continuous`` overwrites the state part with
   the live states, in Python).

Forward Euler x_{k+1} = x_k + T f(law_k, x_k, δc_k) is what a flight computer runs: explicit
and causal (the sample's quantities only), the same for every kind given its
``state_derivative``, and of local error O(T²) against the zero-order-held continuous law.
An exact zero-order-hold form exists for the linear adaptive laws: ĉm (eq. 31,
ĉ̇m = η(Θ‖s‖²/(2ε_N²) − ζ ĉm)) and ANFTSMC's ĉ (ĉ̇ = η1(r − η2 ĉ)) with their input held are
x_{k+1} = x∞ + (x_k − x∞) exp(−aT) (x∞ the input over the leak rate a = ηζ, η1η2); they differ
from Euler by the factor (1 − exp(−aT))/(aT) ≈ 1 − aT/2 on the increment, below 1e-4 at
T ≤ 1 ms for the Table 2/3 rates. Ω (eq. 32) is nonlinear (sig powers, the ‖Ω‖ gains, the
dead zone) and has none. A kind overrides ``discrete_update`` for its own discretization.
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, DiscreteStateIndex, EventStatus

from ffsm.systems.params import ADAPTATIONS  # noqa: F401 (controller.adaptation's values)

_concatenate = np.concatenate


class Held(tuple):
    """(applied law, latest computed law, whether that one is the initialization's) of the
    sampled mode: the abstract state. The laws are never changed once made, so a copy is the
    same object: Drake copies abstract state (``copy.deepcopy`` of a Python value) whenever it
    clones a State for an event, which otherwise deep-copied both laws' arrays at every sample."""

    def __new__(cls, applied, pending, initial=False):
        return super().__new__(cls, (applied, pending, initial))

    def __copy__(self):
        return self

    def __deepcopy__(self, memo):
        return self


class SampledMode:
    """The sampled-data block of controller ``ctrl`` (a ``JointSpaceController``): declares on
    it the held laws (abstract state), the command and log (discrete states, with their state
    output ports), the kind's states (discrete or continuous, ``adaptation``), the events and
    the outputs. ``ctrl.compute`` and ``ctrl.state_derivative`` are the kind's law and states;
    nothing here knows a kind."""

    def __init__(self, ctrl, period: float, delay: float, adaptation: str, initial_state):
        self.ctrl, self.period, self.delay, self.adaptation = ctrl, float(period), float(delay), adaptation
        self.discrete = adaptation == "discrete"
        #: the simulator's check at each sample: monitor(t, x, u_c, z, guarded) -> failure cause or None
        self.monitor = None
        n, nx = ctrl.n, ctrl._nx
        self._held = ctrl.DeclareAbstractState(AbstractValue.Make(Held(None, None)))
        self._held_i = int(self._held)
        self._states_i = None
        if nx and self.discrete:
            self._states_i = int(ctrl.DeclareDiscreteState(BasicVector(np.asarray(initial_state, float))))
        self._command_i = int(ctrl.DeclareDiscreteState(n))
        #: the stacked log: every output but the live ones (rebuilt by ``live_log``), OUTPUTS order
        self.layout, start = {}, 0
        for name, size in ctrl.OUTPUTS.items():
            if name not in ctrl.LIVE_OUTPUTS:
                self.layout[name] = slice(start, start + size)
                start += size
        self.live = tuple(name for name in ctrl.OUTPUTS if name in ctrl.LIVE_OUTPUTS and name != "bound_crossed")
        self._log_i = int(ctrl.DeclareDiscreteState(start))
        self._state_parts = [(self.layout[name], sl) for name, sl in ctrl.STATE_OUTPUTS.items()]
        self._held_parts = [(self.layout[name], name) for name in self.layout if name not in ctrl.STATE_OUTPUTS]
        #: the log's parts in order: (True, a held output's name) or (False, a slice of the states)
        self._log_parts = [
            (False, ctrl.STATE_OUTPUTS[name]) if name in ctrl.STATE_OUTPUTS else (True, name) for name in self.layout
        ]
        ctrl.DeclareInitializationUnrestrictedUpdateEvent(self._on_init)
        ctrl.DeclarePeriodicUnrestrictedUpdateEvent(self.period, 0.0, self._on_sample)
        if self.delay > 0:
            ctrl.DeclarePeriodicUnrestrictedUpdateEvent(self.period, self.delay, self._on_apply)

        held_ticket = {ctrl.abstract_state_ticket(self._held)}
        error_inputs = {p.ticket() for p in (ctrl._x, ctrl._q_d, ctrl._qdot_d, ctrl._rho)}
        for name, size in ctrl.OUTPUTS.items():
            if name == "u_c":
                ctrl.DeclareStateOutputPort("u_c", DiscreteStateIndex(self._command_i))
            elif name in ctrl.STATE_OUTPUTS:
                calc, prereq = self._state_output_calc(ctrl.STATE_OUTPUTS[name])
                ctrl.DeclareVectorOutputPort(name, size, calc, prerequisites_of_calc=prereq)
            elif name in ctrl.LIVE_OUTPUTS:
                ctrl.DeclareVectorOutputPort(
                    name, size, self._live_output_calc(name), prerequisites_of_calc=error_inputs
                )
            else:
                ctrl.DeclareVectorOutputPort(
                    name, size, self._held_output_calc(name), prerequisites_of_calc=held_ticket
                )
        if self.discrete or not ctrl.STATE_OUTPUTS:
            ctrl.DeclareStateOutputPort("log", DiscreteStateIndex(self._log_i))
        else:  # the state part is the live continuous state
            ctrl.DeclareVectorOutputPort(
                "log",
                start,
                self._calc_log_live_states,
                prerequisites_of_calc={ctrl.discrete_state_ticket(DiscreteStateIndex(self._log_i)), ctrl.xc_ticket()},
            )

    # ------------------------------------------------------------------ the kind's states
    def states(self, context):
        """The kind's states in ``context`` (discrete or continuous), a copy."""
        ctrl = self.ctrl
        if not ctrl._nx:
            return np.zeros(0)
        if self.discrete:
            return context.get_discrete_state(self._states_i).CopyToVector()
        return context.get_continuous_state_vector().CopyToVector()

    # ------------------------------------------------------------------ events
    def _write(self, state, applied, xc):
        """The command and the stacked log after an event: ``applied``'s outputs, states ``xc``."""
        ctrl = self.ctrl
        if not ctrl._sizes_checked:
            ctrl._check_sizes(applied, self._held_parts)
        dv = state.get_mutable_discrete_state()
        dv.get_mutable_vector(self._command_i).SetFromVector(applied.u_c)
        dv.get_mutable_vector(self._log_i).SetFromVector(
            _concatenate([getattr(applied, part) if held else xc[part] for held, part in self._log_parts])
        )

    def _on_init(self, context, state):
        xc = self.states(context)
        before = self.ctrl.law_wall_s  # the first law loads the compiled kernels: not a sample's cost
        law = self.ctrl._compute_from(context, xc)
        self.ctrl.law_wall_s = before
        state.get_mutable_abstract_state(self._held_i).set_value(Held(law, law, True))
        self._write(state, law, xc)

    def _on_sample(self, context, state):
        # reads the applied law from the context (before this time's updates): an apply event
        # at the same instant (delay = T) writes the applied slot from it
        ctrl = self.ctrl
        ctrl.samples += 1
        applied, pending, initial = context.get_abstract_state(self._held_i).get_value()
        xc = self.states(context)
        if self.discrete and ctrl._nx and pending is not None and not initial:
            xc = np.asarray(ctrl.discrete_update(pending, xc, lambda: ctrl._delta_c.Eval(context), self.period), float)
            state.get_mutable_discrete_state(self._states_i).SetFromVector(xc)
        law = ctrl._compute_from(context, xc)
        if self.delay == 0 or applied is None:
            applied = law
        state.get_mutable_abstract_state(self._held_i).set_value(Held(applied, law))
        self._write(state, applied, xc)
        if self.monitor is not None:
            cause = self.monitor(context.get_time(), ctrl._x.Eval(context), law.u_c, law.z, law.guarded)
            if cause is not None:
                return EventStatus.ReachedTermination(ctrl, cause)
        return EventStatus.Succeeded()

    def _on_apply(self, context, state):
        pending = context.get_abstract_state(self._held_i).get_value()[1]
        held = state.get_mutable_abstract_state(self._held_i)
        latest = held.get_value()
        held.set_value(Held(pending, latest[1], latest[2]))
        xc = (
            state.get_discrete_state().get_vector(self._states_i).CopyToVector()
            if self._states_i is not None
            else self.states(context)
        )
        self._write(state, pending, xc)

    # ------------------------------------------------------------------ reading the held law
    def held_law(self, context, which: int = 0):
        """The applied (0) or latest computed (1) law; computed on the spot (not stored) in a
        context whose initialization event has not run."""
        law = context.get_abstract_state(self._held_i).get_value()[which]
        return law if law is not None else self.ctrl._compute_from(context, self.states(context))

    def _held_output_calc(self, name):
        def calc(context, out):
            out.SetFromVector(getattr(self.held_law(context), name))

        return calc

    def _live_output_calc(self, name):
        def calc(context, out):
            z = self.ctrl.live_errors(context)
            out.SetFromVector(
                {"e1": z[2], "z": z[4], "bound_crossed": np.array([float(np.abs(z[4]).max() >= 1.0)])}[name]
            )

        return calc

    def _state_output_calc(self, sl):
        ctrl = self.ctrl
        if self.discrete:
            i = self._states_i

            def calc(context, out):
                out.SetFromVector(context.get_discrete_state(i).CopyToVector()[sl])

            return calc, {ctrl.discrete_state_ticket(DiscreteStateIndex(i))}

        def calc(context, out):
            out.SetFromVector(context.get_continuous_state_vector().CopyToVector()[sl])

        return calc, {ctrl.xc_ticket()}

    def _calc_log_live_states(self, context, out):
        log = context.get_discrete_state(self._log_i).CopyToVector()
        xc = context.get_continuous_state_vector().CopyToVector()
        for sl, xs in self._state_parts:
            log[sl] = xc[xs]
        out.SetFromVector(log)

    def time_derivatives(self, context):
        """The continuous states' derivatives (``adaptation: continuous``): the latest
        computed law's quantities with the live states and δc."""
        ctrl = self.ctrl
        xc = context.get_continuous_state_vector().CopyToVector()
        return ctrl.state_derivative(self.held_law(context, 1), xc, lambda: ctrl._delta_c.Eval(context))

    def live_log(self, x, q_d, rho) -> dict:
        """e1 and z over a run from the logged x, q_d and ρ (time-major): the live outputs,
        by ``errors``' formulas (the same numbers as the ports at each log time)."""
        e1 = x[:, self.ctrl._jq] - q_d
        return {name: value for name, value in (("e1", e1), ("z", e1 / rho)) if name in self.live}
