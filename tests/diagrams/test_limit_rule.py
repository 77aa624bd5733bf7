"""The decision rule for a claim about a treated law (ffsm.diagrams.paper.limit), on
synthetic study tables: one test per branch, the outcome and its stated reason."""

import pytest

from ffsm.diagrams.paper.limit import (
    ABSENT,
    BELOW,
    FAILS,
    HOLDS,
    PRESENT,
    UNDECIDED,
    UNRESOLVED,
    Point,
    decide,
    read,
    resolve,
)

MARGINS = [1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8]


def table(excess, tight=None, log=None, complete=None):
    """Points at MARGINS: the steps' excess at the scenario's accuracy (``excess``), at 10x
    tighter (``tight``, default the same), the log's (default: the same as the steps)."""
    tight = excess if tight is None else tight
    log = list(zip(excess, tight)) if log is None else log
    complete = [(True, True)] * len(excess) if complete is None else complete
    return [Point(m, c, (a, b), lg) for m, a, b, lg, c in zip(MARGINS, excess, tight, log, complete)]


def test_resolve_needs_both_accuracies_and_a_size_beyond_their_difference():
    assert resolve(2e-3, 1.9e-3) == (PRESENT, 1.9e-3, pytest.approx(1e-4))
    assert resolve(-1e-6, -2e-3)[0] == ABSENT
    assert resolve(2e-3, -1e-6) == (BELOW, 2e-3, pytest.approx(2.001e-3))  # one accuracy only
    assert resolve(3e-4, 1e-4)[0] == BELOW  # 1e-4 < |3e-4 - 1e-4|: within the error estimate
    assert resolve(None, 1.0)[0] == UNRESOLVED


def test_shrinking_to_no_crossing_holds_in_the_limit():
    # the first crossing of healthy-proposed: a few times the margin, gone below 1e-7
    v = decide(table([7e-3, 6.8e-4, 4.4e-5, 2.1e-6, -2e-8, -2e-8]))
    assert v.outcome == HOLDS
    assert "shrinks from 0.007 at 0.001 to absent from 1e-07" in v.reason
    assert [r.state for r in v.readings] == [PRESENT] * 4 + [ABSENT] * 2


def test_constant_crossing_does_not_hold():
    v = decide(table([3e-3] * 6, tight=[3.05e-3] * 6))
    assert v.outcome == FAILS and v.reason.startswith("it stays as the treatment tightens")


def test_growing_crossing_does_not_hold():
    v = decide(table([0.1, 0.1, 2.86, 3.5, 3.6, 4.0]))
    assert v.outcome == FAILS and v.reason.startswith("it grows")


def test_stalled_early_is_not_decided_and_says_where_it_stalled():
    complete = [(True, True), (True, True), (True, False), (False, False), (False, False), (False, False)]
    pts = [
        dc_replace(p, note="stalled at t = 4.37 s" if not all(c) else "")
        for p, c in zip(table([0.1, 0.1, 2.9, 1.0, 1.0, 1.0], complete=complete), complete)
    ]
    v = decide(pts)
    assert v.outcome == UNDECIDED
    assert "only 2 value(s)" in v.reason and "stop completing at 1e-05 (stalled at t = 4.37 s)" in v.reason
    assert [m for m, _ in v.stalls] == [1e-5, 1e-6, 1e-7, 1e-8]


def test_a_crossing_one_accuracy_does_not_resolve_does_not_count():
    """Seen at the scenario's accuracy only (or no larger than the two accuracies' difference):
    below the resolution, so no crossing for the rule, and reported as such."""
    v = decide(table([7e-3, 6.8e-4, 4.4e-5, 2e-6, 3e-4, 3e-4], tight=[7e-3, 6.8e-4, 4.4e-5, 2e-6, -1e-8, 1e-6]))
    assert v.outcome == HOLDS
    assert [r.state for r in v.readings[-2:]] == [ABSENT, ABSENT] and v.readings[-1].below == 3e-4
    assert "(from 1e-07 on, a crossing below the resolution of the two accuracies, up to 0.0003)" in v.reason
    # a constant crossing at one accuracy alone cannot refute the claim either
    assert decide(table([3e-3] * 6, tight=[-1e-6] * 6)).outcome == HOLDS
    # a missing measure leaves it open
    pts = table([7e-3, 6.8e-4, 4.4e-5, 2e-6, 1e-6, 1e-6])
    pts[-1] = Point(1e-8, (True, True), (1e-6, None), (None, None))
    assert decide(pts).outcome == UNDECIDED and "a measure is missing" in decide(pts).reason


def test_the_inverted_direction_of_claim_c():
    """(c) claims the crossing: a persisting crossing holds it, a vanishing one refutes it."""
    persisting = table([0.1, 0.1, 2.85, 4.8, 5.0, 5.2])
    vanishing = table([7e-3, 6.8e-4, 4.4e-5, 2.1e-6, -2e-8, -2e-8])
    assert decide(persisting, claim_is_the_event=True).outcome == HOLDS
    assert decide(vanishing, claim_is_the_event=True).outcome == FAILS
    assert decide(persisting).outcome == FAILS and decide(vanishing).outcome == HOLDS


def test_log_inside_while_the_steps_cross_counts_as_a_crossing_between_samples():
    steps = [5e-4, 5e-4, 4e-4, 3.2e-4, 3.2e-4, 3.3e-4]
    log = [(-2e-7, -3e-7)] * 6  # the 1 ms log never outside
    v = decide(table(steps, log=log))
    assert v.outcome == FAILS
    assert all(r.state == PRESENT and r.between_samples for r in v.readings)
    # and the converse: a log outside is a crossing even where the steps' sizes disagree
    r = read(Point(1e-6, (True, True), (2e-3, 1e-3), (6e-4, 5.5e-4)))
    assert r.state == PRESENT and r.size == 5.5e-4 and not r.between_samples


def test_shrinking_but_still_resolved_at_the_tightest_value_is_not_decided():
    v = decide(table([7e-3, 6.8e-4, 4.4e-5, 2.1e-6, 2.1e-7, 2.0e-8]))
    assert v.outcome == UNDECIDED and "tighter values would be needed" in v.reason


def test_absent_only_at_the_tightest_value_is_not_decided():
    v = decide(table([7e-3, 6.8e-4, 4.4e-5, 2.1e-6, 2.1e-7, -1e-8]))
    assert v.outcome == UNDECIDED and "one value is no trend" in v.reason


def test_reappearing_or_non_monotone_is_not_decided():
    assert "present again" in decide(table([7e-3, 6.8e-4, 4.4e-5, 2.1e-6, -1e-8, 3e-6])).reason
    v = decide(table([7e-3, 6.8e-4, 4e-3, 2.1e-6, -1e-8, -1e-8]))
    assert v.outcome == UNDECIDED and "did not shrink steadily" in v.reason


def test_never_crossing_holds():
    v = decide(table([-1e-3] * 6))
    assert v.outcome == HOLDS and v.reason.startswith("absent at every value that completes")


def dc_replace(point, **kw):
    import dataclasses

    return dataclasses.replace(point, **kw)


def test_stays_is_decided_within_the_error_estimates_of_the_two_tightest_values():
    """Present at the two tightest values, the tightest a little smaller than the other:
    3.05e-3 (error 5e-5) against 3.1e-3 (error 1e-4) stays within their errors (1.5e-4),
    so the crossing does not shrink away (does not hold); 2.69e-3 (error 1e-5) is below
    3.1e-3 − 1.1e-4 and shrinks, still resolved (not decided)."""
    stays = decide(table([3e-3] * 6, tight=[3e-3, 3e-3, 3e-3, 3e-3, 3.1e-3, 3.05e-3]))
    assert stays.outcome == FAILS
    assert stays.reason.startswith("it stays as the treatment tightens: 0.0031 at 1e-07, 0.00305 at 1e-08")
    assert stays.readings[-1].error == pytest.approx(5e-5) and stays.readings[-2].error == pytest.approx(1e-4)
    assert decide(table([3e-3] * 6, tight=[3e-3, 3e-3, 3e-3, 3e-3, 3.1e-3, 3.05e-3]), True).outcome == HOLDS
    shrinks = decide(table([3e-3] * 5 + [2.7e-3], tight=[3e-3, 3e-3, 3e-3, 3e-3, 3.1e-3, 2.69e-3]))
    assert shrinks.outcome == UNDECIDED and shrinks.reason.startswith("it shrinks (0.0031 at 1e-07 to 0.00269")


def test_shrinking_is_judged_within_the_error_estimates():
    """Absent at the two tightest values; at 1e-4 a size 1.95e-3 (error 1e-4) after 1.9e-3
    (error 1e-4) at 1e-3: larger by 5e-5, within their errors (2e-4), so it shrinks steadily
    (holds in the limit); 2.3e-3 after it is beyond them (not decided)."""
    v = decide(
        table([2.0e-3, 2.05e-3, 5e-4, 5e-5, -1e-8, -1e-8], tight=[1.9e-3, 1.95e-3, 4.9e-4, 4.9e-5, -1e-8, -1e-8])
    )
    assert v.outcome == HOLDS and v.reason.startswith("it shrinks from 0.0019 at 0.001 to absent from 1e-07")
    grew = decide(
        table([2.0e-3, 2.4e-3, 5e-4, 5e-5, -1e-8, -1e-8], tight=[1.9e-3, 2.3e-3, 4.9e-4, 4.9e-5, -1e-8, -1e-8])
    )
    assert (
        grew.outcome == UNDECIDED and "but larger at 0.0001 (0.0023) than at the looser 0.001 (0.0019)" in grew.reason
    )
