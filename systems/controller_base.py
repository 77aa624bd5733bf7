"""The common controller interface shared by the PPC controller and the baselines.

For a model of n joints (``self.n``, in Drake's velocity order, named ``self.joint_names``):
inputs ``x`` (13 + 2n, the plant state), ``q_d``, ``qdot_d``, ``qddot_d``, ``rho`` (n each),
``delta_c`` (n, saturation degree δc of eq. 10). Outputs: ``u_c``, ``e1``, ``z`` (n each)
and ``bound_crossed`` (1) for every kind, plus each kind's own (the shipped three: ``s``
and their terms); a size in ``OUTPUTS`` written ``"n"`` is the number of joints. The law is
computed once per context in one cache
entry that depends on every input but ``delta_c`` and on the continuous state; every
output reads that entry, so no output feeds through from ``delta_c`` (the saturation
feedback is no algebraic loop). Only the state derivatives read ``delta_c``. One more
output, ``log``, stacks every output but ``bound_crossed`` in ``OUTPUTS`` order
(``log_layout``: name → slice), so that the diagram logs them with one logger and one Python
call per sample (the sizes are checked against ``OUTPUTS`` at the first one).

The controller holds its own *nominal* plant (masses scaled, by default to 90 %) and
evaluates H0, c0 there at the measured full state; it never sees the true plant.

Sampled-data mode (``sample_period`` T, scenario ``controller.sample_period``): the
sampling, the hold, the compute delay, the adaptation (``adaptation``: discrete, the default,
or continuous) and the log are ``ffsm.systems.sampled.SampledMode``, wired around the same
``compute`` and ``state_derivative``; its forward-Euler ``discrete_update`` is the discrete
adaptation of every kind that does not override it.
"""

from __future__ import annotations

from time import perf_counter as _clock
from types import SimpleNamespace

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, LeafSystem, ValueProducer

from ffsm.models.dynamics import ReducedDynamics
from ffsm.models.plant import MODEL_URL, make_nominal_plant
from ffsm.systems.params import check_sampling, positive
from ffsm.systems.sampled import SampledMode

_EMPTY = np.zeros(0)
# a law's bound_crossed (read-only: every law shares one of the two)
_CROSSED, _INSIDE = np.ones(1), np.zeros(1)
_CROSSED.flags.writeable = _INSIDE.flags.writeable = False
_VARIANTS = {}  # kind -> its discrete sampled variant (JointSpaceController.__new__)
_max = np.maximum.reduce  # the ufunc's reduce: NaN-propagating max, without ndarray.max's wrappers


class JointSpaceController(LeafSystem):
    """Base class of every controller kind (the shipped three and a user's: see
    ``ffsm.systems.registry``). A subclass sets

    - ``Params``: its parameter dataclass (the scenario's ``controller.<kind>`` block for a
      shipped kind, ``controller.params`` for any other), optionally with ``validate(prefix)``;
    - ``OUTPUTS``: name → size of its outputs, an int or ``"n"`` (the number of joints);
      ``u_c`` (first), ``e1``, ``z`` (n each) and ``bound_crossed`` (1) are added when
      missing: every kind has them;
    - ``compute(x, q_d, qdot_d, qddot_d, rho, xc) -> law``: an object (or a mapping) with
      an entry per output but ``bound_crossed``; ``e1`` and ``z`` may be omitted (the base
      fills them from ``errors``). It reads no ``delta_c``: the law is cached on the other
      inputs and the state, so no output feeds through from the saturation block;
    - with continuous states, ``initial_state`` passed to ``__init__`` (a list, or a function
      of n that returns one) and
      ``state_derivative(law, xc, delta_c)``, where ``delta_c()`` returns δc: it is
      evaluated only when called, so that the saturation block is not run for a state
      equation that does not read δc (e.g. Ω̇ inside its dead zone).

    Its constructor is ``Kind(params, *, nominal, sample_period, compute_delay)`` (and
    ``adaptation`` when the scenario sets it, ``joint_names`` when the robot's names are not
    the plant's: a composed robot's prefixed names), the keywords passed on to this ``__init__``;
    ``sample_period`` makes any kind a sampled-data controller without code of its own (its
    states discrete, stepped by ``discrete_update``, unless ``adaptation="continuous"``).
    After ``super().__init__(**kwargs)`` the kind knows ``self.n`` and ``self.joint_names``
    (validate per-joint gains there, e.g. with ``ffsm.systems.params.joint_vector``)."""

    #: The kind's parameter dataclass, loaded by the scenario's typed loader from
    #: ``controller.<kind>`` (shipped) or ``controller.params``. Its optional
    #: ``validate(self, prefix, n=None) -> self`` checks the values (``prefix``: the dotted
    #: scenario path, e.g. ``"controller.params."``; ``n``: the number of joints, when the
    #: method takes it) and raises ``ffsm.systems.params.ParameterError(prefix + field,
    #: "what is allowed", value)`` for a bad one: exit 2 with that one line (a ValueError or
    #: TypeError becomes the same, named by the prefix).
    Params: type | None = None
    #: The kind's outputs: name → size, an int or ``"n"`` (the number of joints), in port
    #: order. ``u_c`` is first; ``e1``, ``z`` (n) and ``bound_crossed`` (1) are added when
    #: missing. ``compute``'s law has an entry of that size per name (but ``bound_crossed``);
    #: each becomes an output port, logged under its name (``RESERVED_OUTPUTS`` excepted).
    OUTPUTS: dict = {"u_c": "n"}
    #: added to every kind's OUTPUTS when missing
    STANDARD_OUTPUTS = {"u_c": "n", "e1": "n", "z": "n", "bound_crossed": 1}

    def __new__(cls, *args, sample_period=None, adaptation=None, **kwargs):
        # A discrete sampled controller has no continuous states, yet Drake calls a Python
        # DoCalcTimeDerivatives at every integrator stage: its instance is of a subclass
        # (same name, one per kind) that leaves Drake's own in place, so that between
        # samples nothing of the controller runs in Python.
        if sample_period is not None and adaptation in (None, "discrete"):
            cls = _VARIANTS.get(cls) or _VARIANTS.setdefault(
                cls,
                type(
                    cls.__name__,
                    (cls,),
                    {
                        "DoCalcTimeDerivatives": LeafSystem.DoCalcTimeDerivatives,
                        "__module__": cls.__module__,
                        "__qualname__": cls.__qualname__,
                        "__doc__": cls.__doc__,
                    },
                ),
            )
        return super().__new__(cls)

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        outputs = {"u_c": cls.OUTPUTS.get("u_c", "n")}
        outputs.update(cls.OUTPUTS)
        for name, size in cls.STANDARD_OUTPUTS.items():
            outputs.setdefault(name, size)
        cls.OUTPUTS = outputs

    #: A non-finite u_c (only ever seen in an integrator's wild trial stage) is replaced by
    #: ±U_C_GUARD N·m (NaN by +U_C_GUARD), so that error control rejects the stage instead of
    #: the plant aborting the run on a NaN actuation. The simulator's monitor treats
    #: a guarded law (``law.guarded``) at an accepted step as a failure.
    U_C_GUARD = 1e12

    #: outputs that are continuous states: name -> slice of the state vector
    STATE_OUTPUTS: dict[str, slice] = {}
    #: outputs that stay continuous in sampled mode (errors; cheap, no law)
    LIVE_OUTPUTS = ("e1", "z", "bound_crossed")
    #: names no kind's output may take: the stacked log port and the diagram's other logs
    RESERVED_OUTPUTS = ("log", "t", "x", "qd", "dqd", "ddqd", "rho", "u", "delta_c", "d")

    def __init__(
        self,
        *,
        initial_state=(),
        nominal=None,
        mass_scale: float = 0.9,
        model_url: str | None = None,
        packages=(),
        sample_period: float | None = None,
        compute_delay: float = 0.0,
        adaptation: str | None = None,
        joint_names=None,
    ):
        super().__init__()
        #: "discrete" or "continuous" when sampled (discrete unless given), None when continuous
        self.adaptation = check_sampling(sample_period, compute_delay, adaptation=adaptation)
        self.sample_period, self.compute_delay = sample_period, float(compute_delay)
        if nominal is None:
            positive("model.nominal_mass_scale", mass_scale)
            nominal = make_nominal_plant(mass_scale, model_url or MODEL_URL, packages)
        self.nominal_plant, nominal_context = nominal
        self._dynamics = ReducedDynamics(self.nominal_plant, nominal_context)
        plant = self.nominal_plant
        #: the number of joints and their names, in Drake's velocity order
        self.n = n = plant.num_velocities() - 6
        joints = sorted(
            (plant.get_joint(i) for i in plant.GetJointIndices() if plant.get_joint(i).num_velocities() == 1),
            key=lambda j: j.velocity_start(),
        )
        # the robot's names (an arm's prefix, SDFormat's scope) when given, else the plant's
        self.joint_names = list(joint_names) if joint_names is not None else [j.name() for j in joints]
        if len(self.joint_names) != n:
            raise ValueError(f"joint_names: {len(self.joint_names)} names for {n} joints")
        nq = plant.num_positions()
        self._jq, self._jv = slice(nq - n, nq), slice(nq + 6, nq + 6 + n)  # joint positions, rates in x
        self.OUTPUTS = {name: n if size == "n" else size for name, size in type(self).OUTPUTS.items()}

        self._x = self.DeclareVectorInputPort("x", nq + 6 + n)
        self._q_d = self.DeclareVectorInputPort("q_d", n)
        self._qdot_d = self.DeclareVectorInputPort("qdot_d", n)
        self._qddot_d = self.DeclareVectorInputPort("qddot_d", n)
        self._rho = self.DeclareVectorInputPort("rho", n)
        self._delta_c = self.DeclareVectorInputPort("delta_c", n)

        if callable(initial_state):
            initial_state = initial_state(n)
        self._nx = len(initial_state)
        if self._nx and self.adaptation != "discrete":
            self.DeclareContinuousState(BasicVector(np.asarray(initial_state, float)))
        law_inputs = [self._x, self._q_d, self._qdot_d, self._qddot_d, self._rho]
        self._law = self.DeclareCacheEntry(
            "control law",
            ValueProducer(allocate=lambda: AbstractValue.Make(object()), calc=self._calc_law),
            prerequisites_of_calc={p.ticket() for p in law_inputs} | {self.xc_ticket()},
        )
        self.evaluations = 0  # number of law computations (for `ffsm bench`)
        self.reused = 0  # cache fills served by a kept computation (see _calc_law)
        self.guarded = 0  # evaluations whose u_c was not finite (see U_C_GUARD)
        self.samples = 0  # periodic samples taken (sampled mode)
        self.law_wall_s = 0.0  # wall time in the samples' law computations (inputs, compute, checks)
        self._last = None  # (inputs and state, law) of the last computation
        self._anchor = None  # the same of the last reused one: the step's initial state
        self._sizes_checked = False
        cls = type(self).__name__
        reserved = [n for n in self.OUTPUTS if n in self.RESERVED_OUTPUTS]
        if reserved:
            raise ValueError(
                f"{cls}.OUTPUTS may not name an output {reserved[0]!r} (reserved for the "
                f"diagram's logs: {', '.join(self.RESERVED_OUTPUTS)})"
            )
        for name, sl in self.STATE_OUTPUTS.items():
            if name not in self.OUTPUTS or len(range(*sl.indices(self._nx))) != self.OUTPUTS[name]:
                raise ValueError(
                    f"{cls}.STATE_OUTPUTS[{name!r}] must be a slice of the {self._nx} states "
                    f"as long as OUTPUTS[{name!r}] ({self.OUTPUTS.get(name)})"
                )
        #: the ``log`` port: every output but bound_crossed, stacked in OUTPUTS order
        self.log_layout, start = {}, 0
        for name, size in self.OUTPUTS.items():
            if name != "bound_crossed":
                self.log_layout[name] = slice(start, start + size)
                start += size
        self.sampled = None
        if sample_period is None:
            for name, size in self.OUTPUTS.items():
                self.DeclareVectorOutputPort(
                    name, size, self._output_calc(name), prerequisites_of_calc={self._law.ticket()}
                )
            self.DeclareVectorOutputPort(
                "log", start, self._calc_log_continuous, prerequisites_of_calc={self._law.ticket()}
            )
            return
        #: the sampled-data block (None when continuous): ``ffsm.systems.sampled``
        self.sampled = SampledMode(self, sample_period, self.compute_delay, self.adaptation, initial_state)
        self.log_layout = self.sampled.layout  # e1 and z: rebuilt from the logged x, q_d, ρ

    def _inputs(self, context, xc) -> tuple:
        """The law's arguments at ``context``: x, q_d, q̇_d, q̈_d, ρ and the states ``xc``."""
        return (
            self._x.Eval(context),
            self._q_d.Eval(context),
            self._qdot_d.Eval(context),
            self._qddot_d.Eval(context),
            self._rho.Eval(context),
            xc,
        )

    # ------------------------------------------------------------------ sampled mode
    def _compute_from(self, context, xc):
        """The law at the inputs of ``context`` and states ``xc``, counted; guarded u_c."""
        t0 = _clock()
        inputs = self._inputs(context, xc)
        self.evaluations += 1
        law = self._finish(self.compute(*inputs), inputs)
        self.law_wall_s += _clock() - t0
        return law

    def _finish(self, law, inputs):
        """The law completed: a mapping made an object, e1 and z filled when the kind's
        ``compute`` left them out, ``bound_crossed`` set and a non-finite u_c guarded."""
        if isinstance(law, dict):
            law = SimpleNamespace(**law)
        u_c = getattr(law, "u_c", None)
        if type(u_c) is not np.ndarray or u_c.shape != (self.n,):
            if np.shape(u_c) != (self.n,):
                raise ValueError(
                    f"{type(self).__name__}.compute must return u_c of {self.n} numbers "
                    f"(got {type(law).__name__} with u_c of shape {np.shape(u_c)})"
                )
            law.u_c = np.asarray(u_c, float)
        if not (hasattr(law, "e1") and hasattr(law, "z")):
            _, _, e1, _, z = self.errors(inputs[0], inputs[1], inputs[2], inputs[4])
            law.e1, law.z = getattr(law, "e1", e1), getattr(law, "z", z)
        law.bound_crossed = _CROSSED if _max(np.abs(law.z)) >= 1.0 else _INSIDE
        law.guarded = not _max(np.abs(law.u_c)) < self.U_C_GUARD  # NaN anywhere: guarded
        if law.guarded:
            self.guarded += 1
            law.u_c = np.clip(np.nan_to_num(law.u_c, nan=self.U_C_GUARD), -self.U_C_GUARD, self.U_C_GUARD)
        return law

    def _check_sizes(self, law, parts=None):
        """Once per controller (at the first log sample, or the first sample's log when
        sampled): every output the stacked log reads from the law (``parts``: (slice, name)
        pairs; all of ``log_layout`` by default) has its OUTPUTS size, so that no output's
        values land in another's columns; the state outputs' slices are checked in ``__init__``."""
        for name in self.log_layout if parts is None else [name for _, name in parts]:
            got = np.shape(getattr(law, name, None))
            if got != (self.OUTPUTS[name],):
                raise ValueError(
                    f"{type(self).__name__}.compute must return {name} of "
                    f"{self.OUTPUTS[name]} numbers (OUTPUTS), got shape {got}"
                )
        self._sizes_checked = True

    def _calc_log_continuous(self, context, out):
        law = self._law.Eval(context)
        if not self._sizes_checked:
            self._check_sizes(law)
        out.SetFromVector(np.concatenate([getattr(law, name) for name in self.log_layout]))

    def monitor_values(self, context):
        """(u_c, z, guarded) at an accepted step of a continuous controller, for the
        simulator's monitor: the cached law. (Sampled, the checks run at each sample:
        ``SampledMode.monitor``.)"""
        law = self._law.Eval(context)
        return law.u_c, law.z, law.guarded

    # ------------------------------------------------------------------ plumbing
    def _output_calc(self, name):
        def calc(context, out):
            out.SetFromVector(getattr(self._law.Eval(context), name))

        return calc

    def _calc_law(self, context, value):
        """Fills the law cache entry. The law is a pure function of the five inputs and the
        state, so when they equal those of an earlier computation bit for bit, that law is
        reused. Two are kept: the last one, and the last one reused (the ``anchor``). An
        error-controlled integrator rewrites the step's initial state before each attempt,
        which invalidates Drake's cache although nothing changed: the law there was already
        computed for the log and the monitor at the end of the last step (a hit on the last
        one, which becomes the anchor), and after a rejected attempt the retry starts from
        the same state again (a hit on the anchor; the attempt's stages came in between)."""
        xc = context.get_continuous_state_vector().CopyToVector() if self._nx else _EMPTY
        inputs = self._inputs(context, xc)
        key = np.concatenate(inputs).tobytes()  # bit for bit (NaN equals its own bits)
        for kept in (self._last, self._anchor):
            if kept is not None and key == kept[0]:
                self.reused += 1
                self._anchor = kept
                value.set_value(kept[1])
                return
        self.evaluations += 1
        law = self._finish(self.compute(*inputs), inputs)
        anchor = self._anchor
        if anchor is not None and (law is anchor[1] or law.u_c is anchor[1].u_c):
            self._anchor = None  # a kind that refills one object: the kept law was overwritten
        self._last = (key, law)
        value.set_value(law)

    def warm_up(self, context) -> None:
        """Computes the law and its states' rates once at ``context`` (δc zero) and keeps
        nothing, counts nothing: the compiled kernels are loaded (``ffsm.models.jit``, about
        0.5 s per process here) before a timed run starts. An error here is left to the run."""
        if self.sampled is not None:
            xc = self.sampled.states(context)
        else:
            xc = context.get_continuous_state_vector().CopyToVector() if self._nx else _EMPTY
        try:
            law = self.compute(*self._inputs(context, xc))
            if self._nx:
                self.state_derivative(law, xc, lambda: np.zeros(self.n))
        except Exception:  # the run computes the same law and reports its failure
            pass

    def law(self, context):
        """The law (all outputs and intermediates) at ``context``: the cached one when
        continuous, the applied (held) one when sampled."""
        return self._law.Eval(context) if self.sampled is None else self.sampled.held_law(context)

    def held_law(self, context, which: int = 0):
        """Sampled: the applied (0) or latest computed (1) law (``SampledMode.held_law``)."""
        return self.sampled.held_law(context, which)

    def DoCalcTimeDerivatives(self, context, derivatives):
        if not self._nx or self.adaptation == "discrete":
            return
        if self.sampled is not None:
            derivatives.get_mutable_vector().SetFromVector(self.sampled.time_derivatives(context))
            return
        xc = context.get_continuous_state_vector().CopyToVector()
        derivatives.get_mutable_vector().SetFromVector(
            self.state_derivative(self._law.Eval(context), xc, lambda: self._delta_c.Eval(context))
        )

    def live_errors(self, context):
        """``errors`` at the inputs of ``context`` (the sampled mode's live outputs, its log
        and the monitor: no law)."""
        return self.errors(
            self._x.Eval(context), self._q_d.Eval(context), self._qdot_d.Eval(context), self._rho.Eval(context)
        )

    def errors(self, x, q_d, qdot_d, rho):
        """q, q̇ (joint parts of x), e1, e2 (eq. 11) and z = e1/ρ."""
        q, v = x[self._jq], x[self._jv]
        e1 = q - q_d
        return q, v, e1, v - qdot_d, e1 / rho

    def nominal_dynamics(self, x):
        """(H0, c0) of the nominal model at full plant state x."""
        return self._dynamics(x)

    # ------------------------------------------------------------------ to override
    def compute(self, x, q_d, qdot_d, qddot_d, rho, xc):
        """The kind's law at one instant: an object (or a mapping) with an entry per name in
        ``OUTPUTS`` but ``bound_crossed`` (``e1`` and ``z`` may be left out: the base fills
        them from ``errors``), plus whatever ``state_derivative`` needs.

        ``x`` is the plant state (13 + 2n), ``q_d``, ``qdot_d``, ``qddot_d`` the desired joint
        motion, ``rho`` the bound ρ (n each), ``xc`` the kind's states (empty without). It
        reads no δc, and must not change ``xc`` nor keep state of its own: continuous, it is
        called for every integrator stage (its result cached); sampled, once per sample."""
        raise NotImplementedError

    def state_derivative(self, law, xc, delta_c):
        """ẋc, the kind's state equations, from ``law`` (what ``compute`` returned, with its
        inputs' states ``xc``) and ``delta_c()``, a function returning δc (called only when
        needed: the saturation block runs only then). Continuous, it is evaluated at every
        integrator stage; sampled with ``adaptation: continuous``, with the latest sample's
        law and the live states and δc; with ``adaptation: discrete``, ``discrete_update``
        calls it once per sample."""
        raise NotImplementedError

    def discrete_update(self, law, xc, delta_c, period):
        """x_{k+1}, the kind's states one sample on (``adaptation: discrete``): forward Euler
        ``xc + period · state_derivative(law, xc, delta_c)``, from the previous sample's law,
        its states ``xc`` and δc at this sample. Override it for another discretization (the
        result is an array as long as ``xc``); ``ffsm.systems.sampled`` says why Euler."""
        return xc + period * np.asarray(self.state_derivative(law, xc, delta_c), float)
