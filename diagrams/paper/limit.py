"""Claims about a treated law, decided in the limit of the treatment (docs/paper/reading.md,
item 5: the decision rule).

A numerical treatment with parameter m (the barrier margin) makes a law computable; the law
is the paper's exactly where the treatment is inactive, and the treated law tends to the
paper's as m → 0. A verdict at one value of m speaks of the treated law. About the paper's
law a claim is decided from its measure as a function of m, read towards m → 0:

* a claim's *excess* is a number that is > 0 where the claim's event happens: a crossing of
  the bound (max |z| − 1) or a command beyond the limits (max_i peak |u_c,i|/u_max,i − 1);
* at each value of m it is read at two accuracies (the scenario's and 10× tighter), over the
  accepted integrator steps and on the 1 ms log. One measure is *present* where both
  accuracies show it (> 0) and its size exceeds their difference (the error estimate),
  *absent* where neither shows it, and *below resolution* where one or both show it but no
  larger than their difference: a crossing counts only where it is present, so below
  resolution counts as absent in the trend (and is reported as such). The value is present
  where the steps or the log show it present (the log's samples are accepted steps, so the
  steps see every crossing the log sees, and more between samples), absent otherwise;
* only values of m at which both accuracies reach the horizon count ("complete"); a stall is a
  result reported at its value, and the trend stops there. Fewer than three complete values
  decide nothing;
* *shrinks to absent*: absent at the two tightest complete values, and over the complete
  values the size never grows as m tightens (absent counts as 0; unresolved values are
  skipped), within the error estimates;
* *stays or grows*: present at the two tightest complete values, and the tightest one's size
  at least the other's minus their error estimates.

For a claim that the event does *not* happen ((a): the bound holds; (f): the commands are
feasible), "shrinks to absent" is **holds in the limit** and "stays or grows" is **does not
hold**. For a claim that it *does* happen ((c): without the compensator the bound is crossed)
the two are swapped. Anything else is **not decided**, with the reason.
"""

import dataclasses as dc
import math
from collections.abc import Sequence

HOLDS, FAILS, UNDECIDED = "holds in the limit", "does not hold", "not decided"
OUTCOMES = (HOLDS, FAILS, UNDECIDED)
PRESENT, ABSENT, BELOW, UNRESOLVED = "present", "absent", "below resolution", "unresolved"
MIN_COMPLETE = 3


@dc.dataclass(frozen=True)
class Point:
    """One value of the treatment, run at the scenario's accuracy and at 10× tighter."""

    treatment: float
    complete: tuple  # (bool, bool): each accuracy reached its horizon
    steps: tuple  # (excess at the scenario's accuracy, at 10x tighter), over accepted steps
    log: tuple = (None, None)  # the same on the 1 ms log (None: not measured)
    note: str = ""  # what happened where a run did not complete


@dc.dataclass(frozen=True)
class Reading:
    """What one complete value shows: its state (present, absent, or unresolved where a value
    is missing), size (at the tighter accuracy; 0 when absent) and error; ``below``: what a
    crossing below the resolution measured (larger accuracy's size), None otherwise."""

    treatment: float
    state: str
    size: float | None
    error: float
    between_samples: bool = False  # present over the steps, absent on the 1 ms log
    below: float | None = None


@dc.dataclass(frozen=True)
class Verdict:
    outcome: str
    reason: str
    readings: tuple = ()
    stalls: tuple = ()  # (treatment, note) of the values that did not complete


def resolve(a: float | None, b: float | None) -> tuple:
    """(state, size, error) of one measure read at two accuracies (a: the scenario's, b: 10x
    tighter): present where both are > 0 and the smaller exceeds their difference; absent
    where neither is > 0; below resolution otherwise (unresolved: a value is missing)."""
    if a is None or b is None or not (math.isfinite(a) and math.isfinite(b)):
        return UNRESOLVED, None, math.inf
    err = abs(a - b)
    if a > 0 and b > 0 and min(a, b) > err:
        return PRESENT, b, err
    if a <= 0 and b <= 0:
        return ABSENT, 0.0, err
    return BELOW, max(a, b), err


def read(point: Point) -> Reading:
    """A complete value's reading, from its steps and log measures (module docstring)."""
    steps = resolve(*point.steps)
    log = resolve(*point.log) if point.log != (None, None) else (ABSENT, 0.0, 0.0)
    if steps[0] == PRESENT:
        return Reading(point.treatment, PRESENT, steps[1], steps[2], between_samples=log[0] == ABSENT)
    if log[0] == PRESENT:
        return Reading(point.treatment, PRESENT, log[1], log[2])
    if UNRESOLVED in (steps[0], log[0]):
        return Reading(point.treatment, UNRESOLVED, None, math.inf)
    below = max((m[1] for m in (steps, log) if m[0] == BELOW), default=None)
    return Reading(point.treatment, ABSENT, 0.0, max(steps[2], log[2]), below=below)


def _g(x) -> str:
    return f"{x:.3g}"


def decide(points: Sequence[Point], claim_is_the_event: bool = False) -> Verdict:
    """The outcome of one claim from its points (any order of the treatment; tighter = smaller)."""
    pts = sorted(points, key=lambda p: -p.treatment)
    stalls = tuple((p.treatment, p.note or "did not complete") for p in pts if not all(p.complete))
    done = [read(p) for p in pts if all(p.complete)]
    if len(done) < MIN_COMPLETE:
        where = f"; the runs stop completing at {_g(stalls[0][0])} ({stalls[0][1]})" if stalls else ""
        return Verdict(
            UNDECIDED,
            f"only {len(done)} value(s) of the treatment complete at both accuracies, "
            f"fewer than the {MIN_COMPLETE} a trend needs{where}",
            tuple(done),
            stalls,
        )
    last, prev = done[-1], done[-2]
    unresolved = [r for r in (prev, last) if r.state == UNRESOLVED]
    if unresolved:
        r = unresolved[0]
        return Verdict(
            UNDECIDED,
            f"at {_g(r.treatment)}, one of the two tightest values that complete, a measure is missing",
            tuple(done),
            stalls,
        )
    if last.state == prev.state == ABSENT:
        sizes = [(r.treatment, r.size, r.error) for r in done if r.state != UNRESOLVED]
        grew = [(a, b) for a, b in zip(sizes, sizes[1:]) if b[1] > a[1] + a[2] + b[2]]
        if grew:
            (ma, sa, _), (mb, sb, _) = grew[0]
            return Verdict(
                UNDECIDED,
                f"absent at the two tightest values that complete, but larger at {_g(mb)} "
                f"({_g(sb)}) than at the looser {_g(ma)} ({_g(sa)}): it did not shrink steadily",
                tuple(done),
                stalls,
            )
        present = [r for r in done if r.state == PRESENT]
        trend = (
            f"it shrinks from {_g(present[0].size)} at {_g(present[0].treatment)} to absent from "
            f"{_g(next(r.treatment for r in done if r.treatment < present[-1].treatment and r.state == ABSENT))}"
            if present
            else "absent at every value that completes"
        )
        last_present = present[-1].treatment if present else math.inf
        faint = [r for r in done if r.below is not None and r.treatment < last_present]
        if faint:
            trend += (
                f" (from {_g(faint[0].treatment)} on, a crossing below the resolution of the two accuracies, "
                f"up to {_g(max(r.below for r in faint))})"
            )
        outcome = FAILS if claim_is_the_event else HOLDS
        return Verdict(
            outcome,
            f"{trend}; absent at the two tightest values that complete ({_g(prev.treatment)}, {_g(last.treatment)})",
            tuple(done),
            stalls,
        )
    if last.state == prev.state == PRESENT:
        if last.size >= prev.size - (last.error + prev.error):
            outcome = HOLDS if claim_is_the_event else FAILS
            verb = "grows" if last.size > prev.size + last.error + prev.error else "stays"
            return Verdict(
                outcome,
                f"it {verb} as the treatment tightens: {_g(prev.size)} at {_g(prev.treatment)}, "
                f"{_g(last.size)} at {_g(last.treatment)} (both resolved at both accuracies)",
                tuple(done),
                stalls,
            )
        return Verdict(
            UNDECIDED,
            f"it shrinks ({_g(prev.size)} at {_g(prev.treatment)} to {_g(last.size)} at "
            f"{_g(last.treatment)}) but is still resolved at the tightest value that completes: tighter "
            "values would be needed",
            tuple(done),
            stalls,
        )
    if last.state == ABSENT:
        return Verdict(
            UNDECIDED,
            f"absent only at the tightest value that completes ({_g(last.treatment)}), present "
            f"at {_g(prev.treatment)}: one value is no trend",
            tuple(done),
            stalls,
        )
    return Verdict(
        UNDECIDED,
        f"present again at the tightest value that completes ({_g(last.treatment)}) after "
        f"being absent at {_g(prev.treatment)}",
        tuple(done),
        stalls,
    )
