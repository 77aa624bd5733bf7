"""The ``ffsm`` command (also ``python -m ffsm.diagrams``).

Exit codes: 0 success, 2 bad input (one line naming the field), 3 simulation failed,
130 interrupted. A command that runs several scenarios returns 3 if any failed, after
writing what the others produced.
"""

import argparse
import shutil
import subprocess
import sys
from pathlib import Path

EXIT_OK, EXIT_BAD_INPUT, EXIT_FAILED, EXIT_INTERRUPTED = 0, 2, 3, 130


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message}\n")


def _overrides(args) -> dict:
    from ffsm.systems.params import ParameterError

    out = {}
    for item in args.set or []:
        if "=" not in item:
            raise ParameterError(
                "--set", "must be key=value with a dotted key, e.g. controller.proposed.gamma1=1.0", item
            )
        key, value = item.split("=", 1)
        out[key.strip()] = value
    if getattr(args, "horizon", None) is not None:
        out["horizon"] = str(args.horizon)
    return out


class Progress:
    """A progress bar on a terminal; plain lines (every 10 % of the horizon) otherwise."""

    def __init__(self, name, stream=None):
        self.name, self.stream = name, stream or sys.stderr
        self.tty = self.stream.isatty()
        self._next_frac = 0.1

    def __call__(self, t, horizon, wall):
        frac = min(t / horizon, 1.0) if horizon > 0 else 1.0
        rtf = t / wall if wall > 0 else 0.0
        if self.tty:
            bar = "#" * int(30 * frac) + "." * (30 - int(30 * frac))
            self.stream.write(
                f"\r{self.name} [{bar}] t = {t:6.3f}/{horizon:g} s  wall {wall:6.1f} s  {rtf:5.2f}x real time"
            )
            self.stream.flush()
        elif frac >= self._next_frac:
            self._next_frac = (int(frac * 10) + 1) / 10
            print(
                f"{self.name}: t = {t:.3f}/{horizon:g} s, wall {wall:.1f} s, {rtf:.2f}x real time",
                file=self.stream,
                flush=True,
            )

    def done(self):
        if self.tty:
            self.stream.write("\n")
            self.stream.flush()


def cmd_run(args) -> int:
    from ffsm.diagrams.scenario import load_scenario
    from ffsm.diagrams.simulate import simulate

    scenario = load_scenario(args.scenario, _overrides(args))
    out = Path(args.out) if args.out else Path("results") / scenario.name
    progress = Progress(scenario.name)
    try:
        result = simulate(scenario, out, progress=progress, plots=not args.no_plots, replay=args.replay)
    finally:
        progress.done()
    print(summary_line(result))
    if result.failure is not None:
        f = result.failure
        print(
            f"{scenario.name}: simulation failed at t = {f['t']:.6g} s: {f['cause']} "
            f"(partial log kept in {result.out})",
            file=sys.stderr,
        )
        return EXIT_INTERRUPTED if f.get("interrupted") else EXIT_FAILED
    return EXIT_OK


def summary_line(result) -> str:
    """``ffsm run``'s one line: how far the run got, its bound verdict (over the partial log of a
    run that failed, when it logged more than its first sample; none otherwise), the time each
    joint spent outside the model file's limits (when any did), the replay's fate when one was
    asked for, and where it wrote."""
    m, f = result.metrics, result.failure
    name = result.scenario.name
    t0 = float(result.scenario.simulator_config.start_time)
    verdict = f"bound held: {m['bound_held']}, max |z| = {max(m['max_abs_z'] or [0]):.4g}"
    if f is not None:
        head = f"{name}: FAILED at t = {f['t']:.6g} s ({f['cause']})"
        verdict = (
            f"over the partial log {t0:g}-{m['t_end_s']:.4g} s: {verdict}"
            if m["samples"] > 1 and m["t_end_s"] > t0
            else "no bound verdict (nothing simulated)"
        )
    else:
        head = f"{name}: t_end = {m['t_end_s']:.4g} s"
        if not m["samples"]:
            verdict = "nothing logged (no bound verdict)"
    replay = getattr(result, "replay_error", None)
    replay = f"; no replay.html: {replay}" if replay else ""
    return (
        f"{head}, wall {m['wall_time_s']:.1f} s ({m['realtime_factor'] or 0:.2f}x real time), {verdict}"
        f"{_outside_limits(m)}{replay}; wrote {result.out}"
    )


def _outside_limits(m: dict) -> str:
    """'; outside the file's limits: position J1 0.183 s, velocity J1 0.203 s' (empty when none)."""
    parts = []
    for kind in ("position", "velocity"):
        times = m.get(f"time_outside_{kind}_limits_s") or []
        parts += [f"{kind} {name} {t:.3g} s" for name, t in zip(m.get("joints") or [], times) if t]
    return "; outside the file's limits: " + ", ".join(parts) if parts else ""


def cmd_replay(args) -> int:
    from ffsm.diagrams.replay import replay, serve

    if args.meshcat:
        if args.out:
            from ffsm.systems.params import ParameterError

            raise ParameterError("--out", "cannot be combined with --meshcat (served live, nothing written)")
        return serve(args.run_dir, fps=args.fps, base_scale=args.base_scale)
    path = replay(args.run_dir, args.out, fps=args.fps, base_scale=args.base_scale)
    print(f"wrote {path} (open it in a browser; it needs no server and no network)")
    return EXIT_OK


def cmd_list(args) -> int:
    from ffsm.diagrams.scenario import load_scenario, shipped_scenarios
    from ffsm.diagrams.sweeps.spec import load_spec, shipped_studies

    print("scenarios (ffsm run NAME):")
    for name in shipped_scenarios():
        s = load_scenario(name)
        print(f"  {name:30s} {s.description}")
    print("studies (ffsm sweep NAME):")
    for name in shipped_studies():
        print(f"  {name:30s} {load_spec(name).description}")
    from ffsm.systems.registry import kinds

    print("controller kinds (controller.kind; or an import path package.module:Class):")
    for k in kinds():
        where = k.target or "cannot be loaded"
        print(f"  {k.name:30s} {k.summary}  [{where}; {k.source}]")
    return EXIT_OK


def cmd_sweep(args) -> int:
    from ffsm.diagrams.sweeps.sweep import Interrupted, sweep
    from ffsm.systems.params import positive

    _check_workers("--workers", args.workers)
    positive("--connect-timeout", args.connect_timeout)
    out = Path(args.out) if args.out else Path("results") / "sweeps" / Path(args.spec).stem
    try:
        df = sweep(
            args.spec,
            out,
            workers=args.workers,
            scheduler=args.scheduler,
            logs=not args.no_logs,
            resume=not args.no_resume,
            connect_timeout=args.connect_timeout,
            report_only=args.report_only,
        )
    except Interrupted as err:
        n = int((err.summary["status"] != "not run").sum())
        print(f"ffsm sweep: interrupted; {n} finished cases kept in {out}", file=sys.stderr)
        return EXIT_INTERRUPTED
    failed = int((df["status"] != "ok").sum())
    if failed:
        print(
            f"ffsm sweep: {failed} of {len(df)} cases failed or were invalid (rows with their cause "
            f"in {out / 'summary.csv'})"
        )
    return EXIT_OK


def cmd_graph(args) -> int:
    from ffsm.diagrams.build import build_diagram
    from ffsm.diagrams.scenario import load_scenario
    from ffsm.systems.params import ParameterError

    scenario = load_scenario(args.scenario, _overrides(args))
    diagram, _ = build_diagram(scenario)
    if args.ports:
        from pydrake.systems.framework import PortDataType

        def size(port):
            return "abstract" if port.get_data_type() == PortDataType.kAbstractValued else port.size()

        for system in diagram.GetSystems():
            print(f"{system.get_name()} ({type(system).__name__.split('_𝓣')[0]})")
            for i in range(system.num_input_ports()):
                p = system.get_input_port(i)
                print(f"    in  {p.get_name():30s} {size(p)}")
            for i in range(system.num_output_ports()):
                p = system.get_output_port(i)
                print(f"    out {p.get_name():30s} {size(p)}")
        if not args.out:
            return EXIT_OK
    out = Path(args.out) if args.out else Path("results") / f"{scenario.name}.dot"
    wanted = out.suffix.lower().lstrip(".")
    if wanted not in ("dot", "svg", "png"):
        raise ParameterError("--out", "must end in .dot, .svg or .png", str(out))
    dot = shutil.which("dot")
    if wanted != "dot" and dot is None:
        raise ParameterError(
            "--out",
            f"a .{wanted} needs Graphviz's `dot` on PATH (e.g. apt-get install graphviz); ask for a .dot file instead",
            str(out),
        )
    from ffsm.diagrams.files import check_writable

    check_writable(out.parent, field="--out")
    out.parent.mkdir(parents=True, exist_ok=True)
    source = out.with_suffix(".dot")
    tmp = source.with_name(source.name + ".tmp")
    tmp.write_text(diagram.GetGraphvizString(max_depth=1))
    tmp.replace(source)
    print(f"wrote {source}")
    if dot:
        for fmt in [wanted] if wanted != "dot" else ["svg", "png"]:
            target = out.with_suffix(f".{fmt}")
            partial = target.with_name(target.name + ".tmp")
            r = subprocess.run([dot, f"-T{fmt}", str(source), "-o", str(partial)], capture_output=True, text=True)
            if r.returncode != 0 or not partial.is_file():
                partial.unlink(missing_ok=True)
                raise ParameterError(
                    "--out", f"`dot -T{fmt}` failed: {' '.join((r.stderr or '').split())[:120]}", str(target)
                )
            partial.replace(target)
            print(f"wrote {target}")
    else:
        print("hint: install Graphviz (`dot`) to also get .svg and .png, e.g. apt-get install graphviz")
    return EXIT_OK


def _check_jobs(jobs):
    from ffsm.systems.params import positive_int

    if jobs is not None:
        positive_int("--jobs", jobs)


def _check_workers(flag, n):
    """Worker processes of the engine: a positive count, or 0 for this process without Dask."""
    from ffsm.systems.params import ParameterError

    if n is not None and (isinstance(n, bool) or not isinstance(n, int) or n < 0):
        raise ParameterError(flag, "must be an integer >= 0 (0: run in this process, without Dask)", n)


def cmd_check_model(args) -> int:
    """Exit 0 when every check passes, 3 when one fails; bad input (a model that breaks the
    rules) is the usual exit 2."""
    import json

    from ffsm.models.check import check_model, check_sampling, format_report
    from ffsm.systems.params import ParameterError

    check_sampling(args.samples, args.seed, ("--samples", "--seed"))
    packages = {}
    for item in args.package or []:
        name, sep, folder = item.partition("=")
        if not sep or not name or not folder:
            raise ParameterError("--package", "must be NAME=FOLDER", item)
        packages[name] = str(Path(folder).resolve())
    from ffsm.diagrams.scenario import model_config, shipped_scenarios
    from ffsm.models.robot import model_source

    shipped = not Path(args.model).exists() and args.model in shipped_scenarios()
    if shipped or Path(args.model).suffix in (".yaml", ".yml"):  # a scenario (file or shipped name): its model block
        config = model_config(shipped_scenarios()[args.model] if shipped else args.model)
        config.packages = {**config.packages, **packages}
        config.strict = config.strict or args.strict
        source = config.source()
    else:
        url = args.model if args.model.startswith(("package://", "file://")) else str(Path(args.model).resolve())
        source = model_source(url, packages, strict=args.strict)
    report = check_model(samples=args.samples, seed=args.seed, source=source)
    print(json.dumps(report, indent=2) if args.json else format_report(report))
    return EXIT_OK if report["status"] == "pass" else EXIT_FAILED


def cmd_reproduce(args) -> int:
    from ffsm.diagrams.paper.reproduce import reproduce

    _check_workers("--jobs", args.jobs)
    return reproduce(
        Path(args.out),
        jobs=args.jobs,
        horizon=args.horizon,
        check_accuracy=args.check_accuracy,
        overrides=_overrides(argparse.Namespace(set=args.set)),
        run_plots=not args.no_run_plots,
        figures=not args.no_figures,
        study=Path(args.study) if args.study else None,
        scheduler=args.scheduler,
        only=args.only,
        resume=args.resume,
    )


def cmd_bench(args) -> int:
    from ffsm.diagrams.bench import bench
    from ffsm.diagrams.files import check_writable
    from ffsm.systems.params import positive

    _check_jobs(args.jobs)
    if args.horizon is not None:
        positive("--horizon", args.horizon)
    if args.json:
        check_writable(Path(args.json).parent, field="--json")
    if args.engine:
        from ffsm.diagrams.sweeps.engine import scheduler_overhead

        for w in (1, 2):
            r = scheduler_overhead(workers=w)
            print(
                f"engine: {r['tasks']} empty tasks on {w} worker(s): {r['wall_s']:.2f} s, "
                f"{r['per_task_ms']:.2f} ms per task"
            )
        return 0
    return bench(
        args.scenarios,
        overrides=_overrides(args),
        json_path=args.json,
        check_accuracy=args.check_accuracy,
        jobs=args.jobs,
    )


def make_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="ffsm",
        description="Free-floating space manipulator under adaptive "
        "fixed-time prescribed-performance control (Yan, Cui and Han), in Drake.",
    )
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    p = sub.add_parser("run", help="simulate one scenario, write log, metrics and plots")
    p.add_argument("scenario", help="a shipped scenario name (see `ffsm list`) or a YAML file")
    p.add_argument("--out", help="output folder (default results/<name>/)")
    p.add_argument("--horizon", type=float, help="simulated time in s (overrides the scenario)")
    p.add_argument(
        "--set", action="append", metavar="KEY=VALUE", help="override one scenario field, dotted key (repeatable)"
    )
    p.add_argument("--no-plots", action="store_true", help="skip the PNG plots")
    p.add_argument("--replay", action="store_true", help="also write replay.html, the 3-D replay (ffsm replay)")
    p.set_defaults(func=cmd_run)

    p = sub.add_parser("replay", help="a run's motion in 3-D: one self-contained Meshcat HTML file")
    p.add_argument("run_dir", metavar="RUN_DIR", help="a run folder (ffsm run, reproduce's runs/, a sweep case)")
    p.add_argument("--out", help="output .html (default RUN_DIR/replay.html)")
    p.add_argument("--fps", type=float, default=30.0, help="frames per simulated second (default 30)")
    p.add_argument(
        "--base-scale",
        type=float,
        default=1.0,
        help="magnify the base's displacement and rotation about the start (default 1: true scale)",
    )
    p.add_argument("--meshcat", action="store_true", help="serve it live on localhost instead (prints the URL)")
    p.set_defaults(func=cmd_replay)

    p = sub.add_parser("graph", help="write the diagram as Graphviz (.dot, and .svg/.png with dot)")
    p.add_argument("scenario")
    p.add_argument("--out", help="output .dot file (default results/<name>.dot)")
    p.add_argument("--ports", action="store_true", help="print every system with its ports and sizes")
    p.add_argument("--set", action="append", metavar="KEY=VALUE")
    p.set_defaults(func=cmd_graph)

    p = sub.add_parser("list", help="the shipped scenarios, studies and controller kinds")
    p.set_defaults(func=cmd_list)

    p = sub.add_parser("check-model", help="check a robot model file: its rules, H*, Pinocchio, momentum")
    p.add_argument(
        "model",
        metavar="MODEL",
        help="a URDF, SDFormat or MJCF file, a package:// or file:// URI, or a "
        "scenario (a .yaml file or a shipped scenario's name: its model block, e.g. a bus with arms)",
    )
    p.add_argument(
        "--strict",
        action="store_true",
        help="parse the file as written (Drake's strict parser, no pre-pass; model.strict)",
    )
    p.add_argument(
        "--package",
        action="append",
        metavar="NAME=FOLDER",
        help="map package NAME to FOLDER for package:// URIs (repeatable)",
    )
    p.add_argument("--json", action="store_true", help="print the report as JSON (for scripts)")
    p.add_argument(
        "--samples", type=int, default=5, help="random states of the H* and Pinocchio checks, 1 to 10,000 (default 5)"
    )
    p.add_argument(
        "--seed", type=int, default=0, help="seed of the random states and torques, 0 to 2**63 - 1 (default 0)"
    )
    p.set_defaults(func=cmd_check_model)

    p = sub.add_parser("sweep", help="run a study: variants, grids and Monte Carlo draws on Dask")
    p.add_argument("spec", help="a sweep spec (YAML) or a shipped study name (see `ffsm list`)")
    p.add_argument("--out", help="output folder (default results/sweeps/<spec name>/)")
    p.add_argument(
        "--workers",
        type=int,
        default=None,
        help="worker processes of the local cluster (default: one per core; 0: in this process)",
    )
    p.add_argument("--scheduler", default=None, help="address of a running Dask scheduler, tcp://host:port")
    p.add_argument("--connect-timeout", type=float, default=10.0, help="seconds to reach --scheduler (default 10)")
    p.add_argument("--no-logs", action="store_true", help="keep metrics only, no log.npz per case")
    p.add_argument(
        "--report-only",
        action="store_true",
        help="run nothing: rebuild summary, plots and analysis from the cases complete in --out",
    )
    p.add_argument(
        "--no-resume", action="store_true", help="recompute every case, even those already complete in --out"
    )
    p.set_defaults(func=cmd_sweep)

    p = sub.add_parser("reproduce", help="run every Section-4 scenario and write report.md/.html")
    p.add_argument("--out", default="results/reproduce")
    p.add_argument(
        "--jobs",
        type=int,
        default=None,
        help="worker processes of the local Dask cluster (default: one per core; 0: in this process)",
    )
    p.add_argument("--scheduler", default=None, help="run on an existing Dask scheduler, tcp://host:port")
    p.add_argument("--horizon", type=float, default=None)
    p.add_argument(
        "--set",
        action="append",
        metavar="KEY=VALUE",
        help="override one scenario field in every run, dotted key (repeatable)",
    )
    p.add_argument(
        "--check-accuracy",
        action="store_true",
        help="repeat every run at 10x tighter accuracy; bound verdicts need both to agree",
    )
    p.add_argument(
        "--study",
        default=None,
        help="output folder of `ffsm sweep barrier-margin`: the report adds the verdicts across the treatment",
    )
    p.add_argument(
        "--only",
        action="append",
        metavar="RUN",
        help="run only this run of the reproduction (repeatable; the report then has gaps)",
    )
    p.add_argument(
        "--no-run-plots",
        action="store_true",
        help="no PNGs in each run's folder (the report's figures are drawn from the logs anyway)",
    )
    p.add_argument(
        "--no-figures", action="store_true", help="no figures in the report (tables, verdicts and replays only; faster)"
    )
    p.add_argument(
        "--resume",
        action="store_true",
        help="keep the runs already complete in --out with the same scenario and code version "
        "(after an interruption, or to write the report again); run only the others",
    )
    p.set_defaults(func=cmd_reproduce)

    p = sub.add_parser("bench", help="time scenarios in fresh processes (a benchmark, not a test)")
    p.add_argument("scenarios", nargs="*")
    p.add_argument("--horizon", type=float, default=None)
    p.add_argument(
        "--set",
        action="append",
        metavar="KEY=VALUE",
        help="override one scenario field in every run, dotted key (repeatable)",
    )
    p.add_argument("--json", default=None, help="also write the table as JSON here")
    p.add_argument("--jobs", type=int, default=1, help="parallel processes (default 1: undisturbed timings)")
    p.add_argument(
        "--check-accuracy",
        action="store_true",
        help="compare each scenario against a 10x tighter-accuracy reference run",
    )
    p.add_argument(
        "--engine",
        action="store_true",
        help="instead: the Dask engine's overhead per task (empty tasks on 1 and 2 workers)",
    )
    p.set_defaults(func=cmd_bench)
    return parser


def main(argv=None) -> int:
    from ffsm.systems.params import ParameterError

    args = make_parser().parse_args(argv)
    try:
        from ffsm.models.jit import check_env

        check_env()
        return args.func(args)
    except ParameterError as err:
        print(f"ffsm: error: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except OSError as err:  # a path that cannot be read or written
        print(f"ffsm: error: {err.filename or ''}: {err.strerror or err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("ffsm: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED


if __name__ == "__main__":
    sys.exit(main())
