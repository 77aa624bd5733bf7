"""A mutation check of the model rules, ``check-model``, the per-joint rules and the verdicts:
each mutant is a one-line bug, applied alone to this worktree's file; the test files that
cover that module run (``-x``: the first failure kills it); the file is then restored with
``git checkout``. Not part of the suite (pytest collects ``test_*.py`` only).

Which tests run per module (``SUITES``) is a choice of cost: the whole suite per mutant would
cost ~60 s on a 2-core machine, so each mutant runs the test files of its module, a few
seconds each. A mutant that survives these may still be killed elsewhere in the suite.

Usage, from the repository's root::

    python tests/mutation/run_mutants.py              # every mutant; a table and the score
    python tests/mutation/run_mutants.py --list       # the mutants, nothing run
    python tests/mutation/run_mutants.py --only P1 L1 --json out.json

The files it mutates must have no uncommitted changes (it restores them with git checkout).
"""

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

MODEL_TESTS = [
    "tests/models/test_robot_models.py",
    "tests/models/test_check_model_inputs.py",
    "tests/models/test_stock_arms.py",
    "tests/models/test_composed_surfaces.py",
]
SUITES = {
    "models/robot.py": MODEL_TESTS,
    "models/model_files.py": MODEL_TESTS,
    "models/check.py": MODEL_TESTS,
    "diagrams/per_joint.py": [
        "tests/diagrams/test_per_joint_defaults.py",
        "tests/diagrams/test_own_robot.py",
        "-k",
        "per_joint or one_number or defaults or missing or disturbance or case_id or eight",
    ],
    "diagrams/paper/limit.py": ["tests/diagrams/test_limit_rule.py", "tests/diagrams/test_treatment_report.py"],
    "diagrams/paper/treatment.py": [
        "tests/diagrams/test_treatment_report.py",
        "tests/diagrams/test_verdicts.py",
        "tests/diagrams/test_bad_input.py",
        "-k",
        "not ffsm_jit",
    ],
    "diagrams/paper/claims.py": ["tests/diagrams/test_verdicts.py", "tests/diagrams/test_treatment_report.py"],
    "diagrams/paper/reproduce.py": [
        "tests/diagrams/test_report.py",
        "tests/diagrams/test_bad_input.py",
        "-k",
        "not short_horizon and not ffsm_jit",
    ],
}

#: (id, file, the line's text as it is, as the bug makes it, what the bug does); the text must
#: occur exactly once in the file (else the mutant is stale), so where one line's text recurs
#: (T1, K4) it takes the lines around it along, the bug still on one line. P1, P2, C3, C4,
#: L1, T1 and X1 are the survivors of the issue's probe (its items 1-6 and 8; item 7, FFSM_JIT's
#: default, is models/jit.py's and decided by tests/diagrams/test_bad_input.py in a subprocess)
MUTANTS = [
    # ---- the model rules (models/robot.py)
    (
        "R1",
        "models/robot.py",
        "plant.world_body().index() and j.num_velocities() < 6:",
        "plant.world_body().index() and j.num_velocities() < 0:",
        "a joint to the world is allowed",
    ),
    (
        "R2",
        "models/robot.py",
        "if j.type_name() not in JOINT_TYPES:",
        "if j.type_name() in ():",
        "any joint type is allowed",
    ),
    ("R3", "models/robot.py", "if len(floating) > 1:", "if len(floating) > 2:", "two floating bodies allowed"),
    # equivalent: Drake's actuation matrix holds 0 or 1 (a gear ratio is the JointActuator's, for
    # the reflected inertia only: an MJCF motor of gear 2.5 gives B = 1), so B != 1 never holds
    (
        "R4",
        "models/robot.py",
        "if len(cols) > 1 or B[k, cols[0]] != 1.0:",
        "if len(cols) > 1:",
        "an actuator of gear ratio other than 1 allowed",
    ),
    # equivalent: a JointActuator drives one one-dof joint (one 1 in its column of B); once every
    # joint has exactly one column (raise_problems above), the n columns differ
    (
        "R5",
        "models/robot.py",
        "if len(actuators) != n or len(set(actuator_of)) != n:",
        "if len(actuators) != n:",
        "one actuator driving two joints allowed",
    ),
    (
        "R6",
        "models/robot.py",
        "mass < 0 or (mass <= 0 and not welded):",
        "mass < 0 or (mass < 0 and not welded):",
        "a massless moving body allowed",
    ),
    # equivalent (unreachable): Drake's URDF, SDFormat and MJCF parsers refuse such an inertia,
    # strict or not, and compose.py a bus's, before this check runs
    (
        "R7",
        "models/robot.py",
        "if mass > 0 and not central.CouldBePhysicallyValid():",
        "if mass < 0 and not central.CouldBePhysicallyValid():",
        "the triangle inequality unchecked",
    ),
    (
        "R8",
        "models/robot.py",
        'JOINT_TYPES = {"revolute": "rad", "prismatic": "m"}',
        'JOINT_TYPES = {"revolute": "rad", "prismatic": "rad"}',
        "a prismatic joint in rad",
    ),
    ("R9", "models/model_files.py", "        parser.SetStrictParsing()", "        pass", "lenient parsing"),
    (
        "R10",
        "models/robot.py",
        "if b.name not in children and b.name != name(base))",
        "if b.name in children and b.name != name(base))",
        "the end of each arm: the wrong bodies",
    ),
    (
        "R11",
        "models/robot.py",
        "        actuator_of.append(int(cols[0]))",
        "        actuator_of.append(k)",
        "actuators taken in joint order",
    ),
    ("R12", "models/robot.py", "    if declared == 0:", "    if declared == -1:", "no actuators added"),
    # ---- check-model (models/check.py)
    (
        "C1",
        "models/check.py",
        "ok = asym < 1e-12 and worst > SPD_RTOL",
        "ok = asym < 1e-12 or worst > SPD_RTOL",
        "a singular H* passes when symmetric",
    ),
    ("C2", "models/check.py", "SPD_RTOL = 1e-9", "SPD_RTOL = 1e-30", "the SPD tolerance far too loose"),
    ("C3", "models/check.py", "PIN_RTOL = 1e-8", "PIN_RTOL = 1e-3", "issue item 4: Pinocchio tolerance loose"),
    (
        "C4",
        "models/check.py",
        "ok = rel_L < MOMENTUM_RTOL and rel_P < MOMENTUM_RTOL",
        "ok = rel_L < MOMENTUM_RTOL or rel_P < MOMENTUM_RTOL",
        "issue item 3: one momentum suffices",
    ),
    (
        "C5",
        "models/check.py",
        "ok = worst_H < PIN_RTOL and (worst_a < PIN_RTOL if accelerations else True)",
        "ok = worst_H < PIN_RTOL",
        "the accelerations not compared",
    ),
    (
        "C6",
        "models/check.py",
        "value if k == 1 else (math.cos(value), math.sin(value))",
        "value if k == 1 else (math.sin(value), math.cos(value))",
        "a continuous joint as (sin, cos)",
    ),
    (
        "C7",
        "models/check.py",
        "continuous = sum(model.joints[model.getJointId(name)].nq == 2 for name in robot.joint_names)",
        "continuous = 0",
        "continuous joints not counted",
    ),
    # equivalent: in zero gravity a turn of the whole system (the base's orientation wrong, its
    # velocity in its own frame right) changes neither H* nor the joint accelerations
    (
        "C8",
        "models/check.py",
        "qp[:3], qp[3:6], qp[6] = x[4:7], x[1:4], x[0]",
        "qp[:3], qp[3:6], qp[6] = x[4:7], x[0:3], x[3]",
        "the quaternion read as (x, y, z, w)",
    ),
    # equivalent: the error is a uniform translational velocity of the whole system (Galilean
    # invariance), which changes neither H* nor the joint accelerations
    (
        "C9",
        "models/check.py",
        "vp[:3], vp[3:6] = R.T @ x[nq + 3 : nq + 6], R.T @ x[nq : nq + 3]",
        "vp[:3], vp[3:6] = x[nq + 3 : nq + 6], R.T @ x[nq : nq + 3]",
        "the base velocity in the world frame",
    ),
    (
        "C10",
        "models/check.py",
        "Hp = M[np.ix_(order, order)] - Mbm.T @ np.linalg.solve(Mb, Mbm)",
        "Hp = M[np.ix_(order, order)] + Mbm.T @ np.linalg.solve(Mb, Mbm)",
        "the Schur complement's sign",
    ),
    (
        "C11",
        "models/check.py",
        '("geometry", lambda: check_geometry(robot)),',
        '("geometry", lambda: {"status": "pass", "geometries": 0, "meshes": 0}),',
        "the meshes unchecked",
    ),
    (
        "C12",
        "models/check.py",
        "not isinstance(value, (int, np.integer)) or not low <= value <= high:",
        "not isinstance(value, (int, np.integer)) or not low <= value:",
        "--samples and --seed unbounded above",
    ),
    (
        "C13",
        "models/check.py",
        'status = "fail" if any(c["status"] == "fail" for c in checks.values()) else "pass"',
        'status = "fail" if all(c["status"] == "fail" for c in checks.values()) else "pass"',
        "the model passes unless every check fails",
    ),
    (
        "C14",
        "models/check.py",
        "x[7 : 7 + n] = rng.uniform(-1.0, 1.0, n) * span",
        "x[7 : 7 + n] = 0.0 * span",
        "every random configuration at q = 0",
    ),
    # ---- the per-joint rules (diagrams/per_joint.py)
    # equivalent in the program: prepare's one caller (scenario.py) passes paper= (is_paper_arm),
    # and n decides only when paper is None
    (
        "P1",
        "diagrams/per_joint.py",
        "other = not (n == PAPER_N if paper is None else paper)",
        "other = not (n >= PAPER_N if paper is None else paper)",
        "issue item 1: a model of more than 7 joints gets the paper's defaults",
    ),
    (
        "P2",
        "diagrams/per_joint.py",
        "and len(value) == 1 and _is_number(value[0]) and n != 1:",
        "and len(value) == 1 and _is_number(value[0]) and n == 0:",
        "issue item 2: a one-number list not expanded",
    ),
    (
        "P3",
        "diagrams/per_joint.py",
        "            return [list(value) for _ in range(n)]",
        "            return [list(value)]",
        "one row not expanded to n rows",
    ),
    (
        "P4",
        "diagrams/per_joint.py",
        "            return [value] * n",
        "            return [value]",
        "one number not expanded",
    ),
    (
        "P5",
        "diagrams/per_joint.py",
        '"controller.proposed.Omega_init": 0.0}',
        '"controller.proposed.Omega_init": 1.0}',
        "Omega(0) = 1 for another model",
    ),
    (
        "P6",
        "diagrams/per_joint.py",
        '_set(raw, "disturbance.enabled", False)',
        '_set(raw, "disturbance.enabled", True)',
        "the disturbance on for another model",
    ),
    (
        "P7",
        "diagrams/per_joint.py",
        "if len(absent) == 2 and enabled is not True:",
        "if len(absent) == 2 and enabled is not False:",
        "an enabled disturbance without amplitudes allowed",
    ),
    (
        "P8",
        "diagrams/per_joint.py",
        'start_on_trajectory = other and _get(raw, "initial.q") is _MISSING',
        'start_on_trajectory = other and _get(raw, "initial.q") is not _MISSING',
        "q(0) not on the trajectory",
    ),
    (
        "P9",
        "diagrams/per_joint.py",
        "if len(default) == 1:  # one for every joint",
        "if len(default) == n == 1:  # one for every joint",
        "a one-entry default not expanded",
    ),
    (
        "P10",
        "diagrams/per_joint.py",
        'return [expand(v, "vector", n) for v in value]',
        "return value",
        "a column field not expanded",
    ),
    # ---- the decision rule (diagrams/paper/limit.py)
    (
        "L1",
        "diagrams/paper/limit.py",
        "if last.size >= prev.size - (last.error + prev.error):",
        "if last.size >= prev.size:",
        "issue item 5: stays or grows without the error estimates",
    ),
    (
        "L2",
        "diagrams/paper/limit.py",
        "if a > 0 and b > 0 and min(a, b) > err:",
        "if a > 0 and b > 0 and max(a, b) > err:",
        "present though within the error estimate",
    ),
    ("L3", "diagrams/paper/limit.py", "MIN_COMPLETE = 3", "MIN_COMPLETE = 2", "two values make a trend"),
    (
        "L4",
        "diagrams/paper/limit.py",
        "if b[1] > a[1] + a[2] + b[2]]",
        "if b[1] > a[1]]",
        "shrinking judged without the error estimates",
    ),
    (
        "L5",
        "diagrams/paper/limit.py",
        "outcome = FAILS if claim_is_the_event else HOLDS",
        "outcome = HOLDS if claim_is_the_event else FAILS",
        "shrinks to absent: the direction inverted",
    ),
    (
        "L6",
        "diagrams/paper/limit.py",
        "pts = sorted(points, key=lambda p: -p.treatment)",
        "pts = sorted(points, key=lambda p: p.treatment)",
        "the trend read the wrong way",
    ),
    (
        "L7",
        "diagrams/paper/limit.py",
        "if a <= 0 and b <= 0:",
        "if a <= 0 or b <= 0:",
        "absent where one accuracy shows it",
    ),
    # ---- the treatment study (diagrams/paper/treatment.py)
    (
        "T1",
        "diagrams/paper/treatment.py",
        'lambda r: z_excess(r, "max_abs_z_max"),\n        True,',
        'lambda r: z_excess(r, "max_abs_z_max"),\n        False,',
        "issue item 6: claim (c)'s direction inverted",
    ),
    (
        "T2",
        "diagrams/paper/treatment.py",
        "max(p / u for p, u in zip(peaks, u_max)) - 1.0",
        "min(p / u for p, u in zip(peaks, u_max)) - 1.0",
        "the commands' excess on the least loaded joint",
    ),
    (
        "T3",
        "diagrams/paper/treatment.py",
        'keep = df.groupby("variant")[ACCURACY_KEY].transform("max")',
        'keep = df.groupby("variant")[ACCURACY_KEY].transform("min")',
        "the base rows at the tighter accuracy",
    ),
    (
        "T4",
        "diagrams/paper/treatment.py",
        'lambda r: not bool(r["bound_held"])',
        'lambda r: bool(r["bound_held"])',
        "claim (c) at each margin inverted",
    ),
    (
        "T5",
        "diagrams/paper/treatment.py",
        "np.all(peak <= np.array(PAPER_U_MAX))",
        "np.any(peak <= np.array(PAPER_U_MAX))",
        "feasible when one joint is",
    ),
    ("T6", "diagrams/paper/treatment.py", "if df.empty:", "if df is None:", "a study with no rows read"),
    # ---- the claims (diagrams/paper/claims.py)
    (
        "K1",
        "diagrams/paper/claims.py",
        "v = None if crossed is None else (not crossed)",
        "v = None if crossed is None else crossed",
        "claim (a) inverted",
    ),
    (
        "K2",
        "diagrams/paper/claims.py",
        "if not (P[m][i] < F[m][i] and P[m][i] < A[m][i])",
        "if not (P[m][i] < F[m][i] or P[m][i] < A[m][i])",
        "(d): lower than one baseline suffices",
    ),
    (
        "K3",
        "diagrams/paper/claims.py",
        "if cb is None or ca != cb:",
        "if cb is None:",
        "two accuracies that disagree decide",
    ),
    (
        "K4",
        "diagrams/paper/claims.py",
        '"(f) torque commands feasible (peak |u_c| ≤ u_max)",\n                not over,',
        '"(f) torque commands feasible (peak |u_c| ≤ u_max)",\n                bool(over),',
        "claim (f) inverted",
    ),
    # ---- the reproduction (diagrams/paper/reproduce.py)
    (
        "X1",
        "diagrams/paper/reproduce.py",
        "return on_disk == yaml_load(data=task.scenario_yaml) and written == run_versions()",
        "return on_disk == yaml_load(data=task.scenario_yaml)",
        "issue item 8: a resume keeps another version's runs",
    ),
    (
        "X2",
        "diagrams/paper/reproduce.py",
        'check_writable(out / "runs", field="--out")  # every run writes under it',
        "pass",
        "DIR/runs a file found only by the runs",
    ),
    (
        "X3",
        "diagrams/paper/reproduce.py",
        "treatment = check_study(load_treatment_study(study), study) if study is not None else None",
        "treatment = load_treatment_study(study) if study is not None else None",
        "the study read only after the runs",
    ),
    (
        "X4",
        "diagrams/paper/reproduce.py",
        "return 3 if any(o.failed for o in outcomes) else 0",
        "return 0",
        "a failed run exits 0",
    ),
    (
        "X5",
        "diagrams/paper/reproduce.py",
        "kept = [t for t in tasks if resume and reusable(t)]",
        "kept = [t for t in tasks if resume]",
        "a resume keeps every run",
    ),
]


def git(*args) -> subprocess.CompletedProcess:
    return subprocess.run(["git", "-C", str(ROOT), *args], capture_output=True, text=True)


def run_one(mid, path, old, new, timeout) -> dict:
    file = ROOT / path
    text = file.read_text()
    if text.count(old) != 1:
        return {"id": mid, "result": "stale", "why": f"the line occurs {text.count(old)} times in {path}"}
    file.write_text(text.replace(old, new))
    env = {**os.environ, "FFSM_JIT": "0", "PYTHONDONTWRITEBYTECODE": "1"}
    cmd = [sys.executable, "-m", "pytest", "-q", "-x", "-n0", "-p", "no:cacheprovider", *SUITES[path]]
    t0 = time.monotonic()
    try:
        p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, env=env, timeout=timeout)
        code, tail = p.returncode, (p.stdout.strip().splitlines() or [""])[-1]
    except subprocess.TimeoutExpired:
        code, tail = -1, f"timeout after {timeout} s"
    finally:
        git("checkout", "--", path)
    wall = time.monotonic() - t0
    result = "survived" if code == 0 else "killed" if code in (1, -1) else f"error (pytest exit {code})"
    failed = next(
        (ln.split(" ")[1] for ln in (p.stdout.splitlines() if code > 0 else []) if ln.startswith("FAILED")), ""
    )
    return {"id": mid, "result": result, "wall_s": round(wall, 1), "by": failed, "pytest": tail}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--only", nargs="*", help="run only these mutant ids")
    ap.add_argument("--list", action="store_true", help="list the mutants and their tests; run nothing")
    ap.add_argument("--json", help="also write the results here")
    ap.add_argument("--timeout", type=float, default=60.0, help="seconds per mutant (a timeout counts as killed)")
    args = ap.parse_args(argv)
    chosen = [m for m in MUTANTS if not args.only or m[0] in args.only]
    if args.list:
        for mid, path, old, new, what in chosen:
            print(f"{mid:4s} {path}: {what}\n     - {' '.join(old.split())}\n     + {' '.join(new.split())}")
        return 0
    dirty = sorted({path for _, path, *_ in chosen if git("diff", "--quiet", "HEAD", "--", path).returncode != 0})
    if dirty:
        print(
            f"run_mutants: uncommitted changes in {', '.join(dirty)}: commit them first (each mutant is "
            "undone with git checkout)",
            file=sys.stderr,
        )
        return 2
    results = []
    for mid, path, old, new, what in chosen:
        r = {**run_one(mid, path, old, new, args.timeout), "file": path, "what": what}
        results.append(r)
        print(
            f"{mid:4s} {r['result']:9s} {r.get('wall_s', 0):6.1f} s  {path}: {what}"
            + (f"  [{r['by']}]" if r.get("by") else "")
            + (f"  ({r['why']})" if "why" in r else ""),
            flush=True,
        )
    decided = [r for r in results if r["result"] in ("killed", "survived")]
    killed = sum(r["result"] == "killed" for r in decided)
    print(
        f"score: {killed} of {len(decided)} killed"
        + "".join(f"; survived: {r['id']} ({r['what']})" for r in decided if r["result"] == "survived")
    )
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
