"""The half-peak rule of the reproduction and the scenario files it froze.

On the 1 ms log of the healthy proposed run the paper's torque limits never bind, so the
saturated experiment of Section 4.2 says little about saturation. The reproduction adds
"half-peak" scenarios whose limits follow a rule fixed before their outcome was seen:

    u_max,i = ½ × max_t |u_c,i(t)| of the healthy proposed run, on its 1 ms log

(6 significant digits; ``peak_abs_u_c`` of its metrics). The log peak, not the peak over
every accepted integrator step (``peak_abs_u_c_any_step``, which claim (f) uses): the
any-step peaks are microsecond spikes of the barrier whose size the integrator and the
barrier treatment set. When the paper's limits already bind on that log, the rule gives
no half-peak limits (``None``).

The limits were computed once, from ``healthy-proposed`` at the tightest barrier treatment
of the treatment study (``barrier_margin`` 1e-6, accuracy 1e-6, 10 s; the run and its
versions are in ``scenarios/halfpeak-provenance.json``), and frozen as numbers in the four
``halfpeak-*.yaml`` files, so that they do not move with the treatment or the integrator.
``write_half_peak_scenarios`` regenerates them from another healthy run.
"""

import json
from pathlib import Path

import numpy as np

from ffsm.diagrams.paper import runs
from ffsm.diagrams.scenario import SCENARIO_DIR, load_scenario
from ffsm.systems.params import PAPER_U_MAX

PROVENANCE = SCENARIO_DIR / "halfpeak-provenance.json"
#: half-peak scenario -> the Section-4 scenario it copies (``runs.HALF_PEAK`` read backwards)
HALF_PEAK = {twin: source for source, twin in runs.HALF_PEAK.items()}


def half_peak_limits(peak_abs_u_c, paper_u_max=PAPER_U_MAX):
    """½ × ``peak_abs_u_c`` per joint (6 significant digits), or None when some peak reaches
    its paper limit (the limits bind on the log: no half-peak runs)."""
    peak = np.asarray(peak_abs_u_c, float)
    if peak.shape != (7,) or not np.all(np.isfinite(peak)):
        raise ValueError("peak_abs_u_c must be 7 finite numbers")
    if np.any(peak >= np.asarray(paper_u_max, float)):
        return None
    return [float(f"{0.5 * p:.6g}") for p in peak]


def shipped_limits() -> dict:
    """u_max of each shipped half-peak scenario, read from its file."""
    return {name: load_scenario(name).actuators.u_max for name in HALF_PEAK}


def write_half_peak_scenarios(healthy_run: Path, folder: Path = SCENARIO_DIR) -> list | None:
    """Writes the four half-peak scenario files and their provenance from the folder of a
    healthy proposed run; returns the limits (None, and nothing written, when they bind)."""
    healthy_run = Path(healthy_run)
    metrics = json.loads((healthy_run / "metrics.json").read_text())
    if metrics.get("failure") is not None or metrics.get("controller") != "proposed" or metrics.get("u_max"):
        raise ValueError(f"{healthy_run} is not a complete healthy proposed run")
    limits = half_peak_limits(metrics["peak_abs_u_c"])
    if limits is None:
        return None
    scen = (healthy_run / "scenario.yaml").read_text()
    prov = {
        "rule": "u_max,i = 0.5 * peak_abs_u_c,i of the healthy proposed run (1 ms log), 6 significant digits",
        "peak_abs_u_c": metrics["peak_abs_u_c"],
        "peak_abs_u_c_any_step": metrics["peak_abs_u_c_any_step"],
        "u_max": limits,
        "versions": metrics.get("versions"),
        "simulator": metrics["simulator"],
        "scenario_yaml": scen,
    }
    folder.mkdir(parents=True, exist_ok=True)
    (folder / PROVENANCE.name).write_text(json.dumps(prov, indent=1) + "\n")
    for name, source in HALF_PEAK.items():
        text = (
            f"# Half-peak limits (the reproduction's rule, diagrams/paper/halfpeak.py): u_max,i = 1/2 x peak |u_c,i|\n"
            f"# of healthy-proposed on its 1 ms log, frozen from the run recorded in {PROVENANCE.name}.\n"
            f"# Everything else as {source}.yaml.\n"
            f'description: "{source} under the half-peak torque limits"\n'
            f"base: {source}\n"
            f"actuators:\n  u_max: {json.dumps(limits)}\n"
            + (
                ""
                if source.endswith(("proposed", "compensator"))
                else "# Accuracy 1e-6, the proposed controller's: the baselines' 1e-5 is justified on their smooth\n"
                "# Section-4 runs only; under these limits they chatter (docs/paper/findings.md).\n"
                "simulator_config:\n  accuracy: 1.0e-6\n"
            )
        )
        (folder / f"{name}.yaml").write_text(text)
    return limits
