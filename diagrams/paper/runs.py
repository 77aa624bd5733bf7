"""The runs of the reproduction as data: which scenarios, their half-peak twins, the
alternative baseline readings, the runs the barrier treatment reads, the paper's Tables
4-6, and each run's measured cost; and ``Run``, one finished run read back from its folder.

Adding a run to the reproduction is an entry here (and, for a claim, a row in
``ffsm.diagrams.paper.claims``).
"""

from pathlib import Path

import numpy as np

from ffsm.diagrams.yamlio import yaml_load
from ffsm.systems.params import PPCParams

SECTION4 = [
    "healthy-proposed",
    "healthy-afsmtc",
    "saturated-proposed",
    "saturated-no-compensator",
    "saturated-ftsmc",
    "saturated-anftsmc",
]
#: Section-4 scenario -> its half-peak twin (shipped files, limits frozen: diagrams/paper/halfpeak.py)
HALF_PEAK = {
    "saturated-proposed": "halfpeak-proposed",
    "saturated-no-compensator": "halfpeak-no-compensator",
    "saturated-ftsmc": "halfpeak-ftsmc",
    "saturated-anftsmc": "halfpeak-anftsmc",
}
TIGHT = "@tight"
#: The other reading of each baseline choice that decides a claim (issue 14): run beside the
#: shipped scenario, and the report gives Tables 4-6 and claims (d), (e) under both.
ALTERNATIVES = {
    "saturated-ftsmc-u2-abs": ("saturated-ftsmc", {"controller.ftsmc.u2_form": "abs_2ma"}),
    "saturated-ftsmc-unit-vector": ("saturated-ftsmc", {"controller.ftsmc.boundary_layer": "0.0"}),
}
#: Beyond the paper: a controller of the extension point (controller.kind by name) in the same
#: loop, reported beside the proposed one and in no claim.
BEYOND = ["saturated-computed-torque"]
#: Runs the report links a 3-D replay of (``ffsm replay``, written into the run's folder).
REPLAYED = ["healthy-proposed", "saturated-proposed"]
#: Measured wall time (s) of each run of the reproduction and of its tight twin
#: (--check-accuracy), two at a time on a 2-core machine (``ffsm reproduce --check-accuracy``):
#: the queue runs the slowest first, so
#: that few workers do not end on a long run, and the progress line's time left weighs the
#: runs by it. (The printed-s/‖s‖ FTSMC reading's tight twin stalls at 0.87 s.)
EXPECTED_S = {
    "saturated-ftsmc-unit-vector": 63,
    "halfpeak-anftsmc": 60,
    "halfpeak-no-compensator": 37,
    "halfpeak-proposed": 36,
    "healthy-proposed": 29,
    "saturated-proposed": 28,
    "saturated-no-compensator": 27,
    "halfpeak-ftsmc": 8,
    "healthy-afsmtc": 5,
    "saturated-anftsmc": 5,
    "saturated-ftsmc-u2-abs": 5,
    "saturated-ftsmc": 4,
    "saturated-computed-torque": 3,
    "halfpeak-anftsmc@tight": 68,
    "halfpeak-no-compensator@tight": 43,
    "halfpeak-proposed@tight": 43,
    "healthy-proposed@tight": 37,
    "saturated-no-compensator@tight": 37,
    "saturated-proposed@tight": 36,
    "saturated-ftsmc-unit-vector@tight": 15,
    "halfpeak-ftsmc@tight": 14,
    "saturated-ftsmc@tight": 9,
    "saturated-anftsmc@tight": 8,
    "healthy-afsmtc@tight": 6,
    "saturated-ftsmc-u2-abs@tight": 6,
    "saturated-computed-torque@tight": 5,
}
UNMEASURED_S = 10  # a run without a measurement (none of the shipped ones)


#: The proposed-controller runs that read the barrier treatment (``barrier_margin``).
TREATED = [
    "healthy-proposed",
    "saturated-proposed",
    "saturated-no-compensator",
    "halfpeak-proposed",
    "halfpeak-no-compensator",
]
TREATMENT_KEY = "controller.proposed.barrier_margin"

# Tables 4-6 of the paper (Table 6 is titled EC; its rows say ITAE).
PAPER = {
    "IAE": {
        "proposed": [44.6329, 18.7291, 35.7641, 46.7035, 20.7131, 46.0976, 23.8957],
        "ftsmc": [59.8012, 27.4211, 39.0169, 72.8579, 45.1611, 66.0547, 40.8324],
        "anftsmc": [61.2166, 28.3564, 39.6325, 73.2816, 35.2228, 65.6735, 33.5227],
    },
    "ITAE": {
        "proposed": [17.3168, 4.6532, 12.6477, 15.6069, 5.6454, 15.5378, 5.5794],
        "ftsmc": [32.2647, 9.6328, 14.6702, 34.4396, 23.233, 30.2576, 15.2854],
        "anftsmc": [36.1364, 11.9463, 16.5088, 39.6196, 12.2935, 31.1518, 10.6605],
    },
    "EC": {
        "proposed": [845770, 211200, 82180, 17180, 48370, 11290, 660],
        "ftsmc": [4153800, 1400400, 713900, 302300, 291900, 66700, 4500],
        "anftsmc": [901320, 283810, 127840, 37020, 59980, 13730, 800],
    },
}
COMPARED = [("proposed", "saturated-proposed"), ("ftsmc", "saturated-ftsmc"), ("anftsmc", "saturated-anftsmc")]


class Run:
    """One finished run of the reproduction, read back from its folder."""

    def __init__(self, outcome):
        self.key = outcome.key
        self.outcome = outcome
        self.metrics = outcome.metrics
        log = Path(outcome.out) / "log.npz"
        self.logs = dict(np.load(log)) if log.exists() else None

    @property
    def margin(self):
        """The barrier treatment of a proposed-controller run (its scenario.yaml), else None."""
        path = Path(self.outcome.out) / "scenario.yaml"
        if not path.is_file():
            return None
        ctrl = (yaml_load(filename=str(path)) or {}).get("controller") or {}
        if ctrl.get("kind") != "proposed":
            return None
        return float((ctrl.get("proposed") or {}).get("barrier_margin", PPCParams().barrier_margin))

    @property
    def usable(self):
        return self.metrics is not None and self.logs is not None and len(self.logs["t"]) > 1

    def crossed(self):
        if self.metrics is None or self.metrics["bound_held"] is None:
            return None
        return not self.metrics["bound_held"]

    def status(self):
        if self.metrics is None:
            return f"no result ({self.outcome.error or f'exit {self.outcome.exit_code}'})"
        f = self.metrics["failure"]
        return "complete" if f is None else f"stopped at t = {f['t']:.4g} s: {f['cause']}"
