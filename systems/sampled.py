"""The sampled-data wiring of a controller kind (scenario ``controller.sample_period`` T):
the sampling, the hold, the compute delay, the discrete adaptation and the stacked log around
a kind's law (``compute``) and states (``state_derivative``), for every kind alike.

Per sample t_k = kT (a periodic discrete update; an initialization event computes the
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
   until then). The laws themselves (every intermediate, for ``discrete_update`` and the
   held outputs) stay Python objects, kept by the block under a sample number that a
   discrete state holds (applied, latest, whether the latest is the initialization's), so
   that every event is a discrete update: Drake copies no Python state at a sample and
   does not redetermine witness functions after it, as it does after an unrestricted
   update. The last ``KEEP`` laws are kept: a context copied more than ``KEEP`` samples
   before another one advanced cannot resume (its held law is gone; it says so).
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

from operator import attrgetter

import numpy as np
from pydrake.systems.framework import BasicVector, DiscreteStateIndex, EventStatus

from ffsm.systems.params import ADAPTATIONS  # noqa: F401 (controller.adaptation's values)

_concatenate = np.concatenate
_NONE = -1.0  # no law held yet (a context whose initialization event has not run)


class SampledMode:
    """The sampled-data block of controller ``ctrl`` (a ``JointSpaceController``): declares on
    it the held laws' numbers, the command and log (discrete states, with their state output
    ports), the kind's states (discrete or continuous, ``adaptation``), the events and the
    outputs. ``ctrl.compute`` and ``ctrl.state_derivative`` are the kind's law and states;
    nothing here knows a kind."""

    #: how many of the latest laws are kept (by sample number) for the contexts that hold them
    KEEP = 1024

    def __init__(self, ctrl, period: float, delay: float, adaptation: str, initial_state):
        self.ctrl, self.period, self.delay, self.adaptation = ctrl, float(period), float(delay), adaptation
        self.discrete = adaptation == "discrete"
        #: the simulator's check at each sample: monitor(t, x, u_c, z, guarded) -> failure cause or None
        self.monitor = None
        n, nx = ctrl.n, ctrl._nx
        self._laws, self._next_id = {}, 0  # sample number -> law, the last KEEP
        self._states_i = None
        if nx and self.discrete:
            self._states_i = int(ctrl.DeclareDiscreteState(BasicVector(np.asarray(initial_state, float))))
        self._command_i = int(ctrl.DeclareDiscreteState(n))
        #: the held laws' numbers: (applied, latest computed, 1 when that one is the initialization's)
        self._ids_i = int(ctrl.DeclareDiscreteState(BasicVector([_NONE, _NONE, 0.0])))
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
        #: the log's parts: the held outputs read in one call, then the states' slices put in place
        names = [name for _, name in self._held_parts]
        self._log_get = attrgetter(*names) if len(names) > 1 else (lambda law, a=attrgetter(*names): (a(law),))
        self._log_states = [
            (i, ctrl.STATE_OUTPUTS[name]) for i, name in enumerate(self.layout) if name in ctrl.STATE_OUTPUTS
        ]
        ctrl.DeclareInitializationDiscreteUpdateEvent(self._on_init)
        ctrl.DeclarePeriodicDiscreteUpdateEvent(self.period, 0.0, self._on_sample)
        if self.delay > 0:
            ctrl.DeclarePeriodicDiscreteUpdateEvent(self.period, self.delay, self._on_apply)

        held_ticket = {ctrl.discrete_state_ticket(DiscreteStateIndex(self._ids_i))}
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

    # ------------------------------------------------------------------ the held laws
    def _keep(self, law) -> float:
        """``law`` kept under the next sample number (returned), the oldest beyond KEEP let go."""
        i = self._next_id
        self._next_id = i + 1
        self._laws[i] = law
        self._laws.pop(i - self.KEEP, None)
        return float(i)

    def _law(self, i):
        try:
            return self._laws[int(i)]
        except KeyError:
            raise RuntimeError(
                f"{self.ctrl.get_name()}: the law this context holds (sample {int(i)}) is no longer kept "
                f"(the last {self.KEEP} are): a context copied more than {self.KEEP} samples before "
                "another one advanced cannot resume"
            ) from None

    def held_law(self, context, which: int = 0):
        """The applied (0) or latest computed (1) law; computed on the spot (not stored) in a
        context whose initialization event has not run."""
        i = context.get_discrete_state(self._ids_i).get_value()[which]
        return self._law(i) if i >= 0 else self.ctrl._compute_from(context, self.states(context))

    # ------------------------------------------------------------------ events
    def _write(self, discrete_state, applied, xc):
        """The command and the stacked log after an event: ``applied``'s outputs, states ``xc``."""
        ctrl = self.ctrl
        if not ctrl._sizes_checked:
            ctrl._check_sizes(applied, self._held_parts)
        discrete_state.get_mutable_vector(self._command_i).SetFromVector(applied.u_c)
        parts = list(self._log_get(applied))
        for i, sl in self._log_states:
            parts.insert(i, xc[sl])
        discrete_state.get_mutable_vector(self._log_i).SetFromVector(_concatenate(parts))

    def _on_init(self, context, discrete_state):
        xc = self.states(context)
        before = self.ctrl.law_wall_s  # the initialization's law is not a sample's
        law = self.ctrl._compute_from(context, xc)
        self.ctrl.law_wall_s = before
        i = self._keep(law)
        discrete_state.get_mutable_vector(self._ids_i).SetFromVector([i, i, 1.0])
        self._write(discrete_state, law, xc)

    def _on_sample(self, context, discrete_state):
        # reads the applied law from the context (before this time's updates): an apply event
        # at the same instant (delay = T) writes the applied number from it
        ctrl = self.ctrl
        ctrl.samples += 1
        applied, pending, initial = context.get_discrete_state(self._ids_i).get_value()
        xc = self.states(context)
        if self._states_i is not None and pending >= 0 and not initial:
            xc = np.asarray(
                ctrl.discrete_update(self._law(pending), xc, lambda: ctrl._delta_c.Eval(context), self.period), float
            )
            discrete_state.get_mutable_vector(self._states_i).SetFromVector(xc)
        law = ctrl._compute_from(context, xc)
        latest = self._keep(law)
        if self.delay == 0 or applied < 0:
            applied, held = latest, law
        else:
            held = self._law(applied)
        discrete_state.get_mutable_vector(self._ids_i).SetFromVector([applied, latest, 0.0])
        self._write(discrete_state, held, xc)
        if self.monitor is not None:
            cause = self.monitor(context.get_time(), ctrl._x.Eval(context), law.u_c, law.z, law.guarded)
            if cause is not None:
                return EventStatus.ReachedTermination(ctrl, cause)
        return EventStatus.Succeeded()

    def _on_apply(self, context, discrete_state):
        pending = context.get_discrete_state(self._ids_i).get_value()[1]
        ids = discrete_state.get_mutable_vector(self._ids_i)
        latest = ids.CopyToVector()  # the sample's, when it is at the same instant (d = T)
        ids.SetFromVector([pending, latest[1], latest[2]])
        xc = (
            discrete_state.get_vector(self._states_i).CopyToVector()
            if self._states_i is not None
            else self.states(context)
        )
        self._write(discrete_state, self._law(pending), xc)

    # ------------------------------------------------------------------ reading the held law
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
