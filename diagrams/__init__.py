"""Wiring, scenarios, runs, metrics, plots and the ``ffsm`` command.

Library use::

    from ffsm.diagrams import load_scenario, build_diagram, simulate
    scenario = load_scenario("healthy-proposed", overrides={"horizon": 2.0})
    result = simulate(scenario, out="results/demo")
"""

from ffsm.diagrams.build import Handles, build_diagram  # noqa: F401
from ffsm.diagrams.scenario import Scenario, load_scenario, shipped_scenarios  # noqa: F401
from ffsm.diagrams.simulate import RunResult, simulate  # noqa: F401
