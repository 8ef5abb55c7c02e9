"""foampile: granular column collapse with OpenFOAM, from a scene to a deposit and a report.

Expected failures (``FoampileError``) print one line and exit non-zero, without a traceback.
"""

from __future__ import annotations

import argparse
import errno
import math
import os
import signal
import sys
import warnings
from pathlib import Path
from typing import Callable, NoReturn, Sequence

from ._version import __version__
from .errors import ConfigError, FoampileError, FoampileWarning
from .scene import load_scene, preset_names

EXIT_ERROR = 2
EXIT_INTERRUPTED = 130


def say(message: str) -> None:
    print(f"[foampile] {message}", flush=True)


def _load(args: argparse.Namespace):
    return load_scene(Path(args.config) if args.config else None, preset=args.preset, overrides=args.set)


def cmd_bootstrap(args: argparse.Namespace) -> int:
    from .openfoam.bootstrap import bootstrap

    library = bootstrap(report=say)
    say(f"ready: viscosity library {library}")
    return 0


def cmd_doctor(args: argparse.Namespace) -> int:
    from .openfoam.bootstrap import doctor, format_doctor

    checks = doctor()
    print(format_doctor(checks))
    return 0 if all(c.ok for c in checks) else 1


def cmd_setup(args: argparse.Namespace) -> int:
    from .case import read_case, write_case
    from .case.folder import check_target
    from .openfoam.build import library_path

    scene = _load(args)
    case_dir = Path(args.case_dir)
    check_target(case_dir, args.force)  # before building the library, which can take a while
    library = library_path(build=True, report=say)
    write_case(scene, case_dir, library, force=args.force)
    mesh = read_case(case_dir).mesh
    kind = scene.geometry.kind
    if mesh.is_wedge:
        box = f"a {mesh.wedge_angle:g} deg wedge of {mesh.length:.3g} m radius x {mesh.height:.3g} m (axisymmetric),"
    elif mesh.nz > 1:
        box = f"{mesh.length:.3g} x {mesh.height:.3g} x {mesh.thickness:.3g} m box (half of a {kind}),"
    else:
        box = f"{mesh.length:.3g} x {mesh.height:.3g} m box" + (f" ({kind}, wall_friction)," if kind == "slot" else ",")
    across = f" x {mesh.nz}" if mesh.nz > 1 else ""
    say(
        f"{case_dir}: interFoam case for '{scene.name}', {box}"
        f" {mesh.nx} x {mesh.ny}{across} = {mesh.cells} cells of {mesh.dx * 1000:.3g} mm"
    )
    say(f"next: foampile run {case_dir}   (or {case_dir}/Allrun with plain OpenFOAM)")
    return 0


def cmd_run(args: argparse.Namespace) -> int:
    from .run import run_case

    run_case(Path(args.case_dir), ranks=args.np, retry=args.retry, report=say)
    return 0


def cmd_post(args: argparse.Namespace) -> int:
    from .results import post_process

    post_process(Path(args.case_dir), experiment=args.experiment, citation=args.citation, report=say)
    return 0


def cmd_demo(args: argparse.Namespace) -> int:
    """The main job: set up (unless already there), run to rest, post-process."""
    from .case import is_case, write_case
    from .openfoam.bootstrap import bootstrap
    from .results import post_process
    from .run import run_case

    case_dir = Path(args.case_dir or f"runs/{args.preset}")
    library = bootstrap(report=say)
    if is_case(case_dir):
        say(f"{case_dir}: case exists; continuing it")
    else:
        write_case(load_scene(preset=args.preset, overrides=args.set), case_dir, library)
        say(f"{case_dir}: rendered preset {args.preset}")
    run_case(case_dir, report=say)
    post_process(case_dir, report=say)
    say(f"done: see {case_dir}/post/summary.json and {case_dir}/post/final_profile.png")
    return 0


# Option types: argparse names the option ("argument --np: ..."), the message says what is allowed.


def _whole(low: int, high: int | None = None) -> Callable[[str], int]:
    allowed = f"a whole number from {low} to {high}" if high is not None else f"a whole number >= {low}"

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            value = None
        if value is None or value < low or (high is not None and value > high):
            raise argparse.ArgumentTypeError(f"{text!r} is not allowed: give {allowed}")
        return value

    return parse


def _number(allowed: str, check: Callable[[float], bool]) -> Callable[[str], float]:
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            value = math.nan
        if not (math.isfinite(value) and check(value)):
            raise argparse.ArgumentTypeError(f"{text!r} is not allowed: give a number {allowed}")
        return value

    return parse


_ranks = _whole(1, 256)
_positive = _number("> 0", lambda v: v > 0)
_fraction = _number("> 0 and <= 1", lambda v: 0 < v <= 1)


def _numbers(text: str) -> list[float]:
    try:
        values = [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a comma-separated list of numbers") from None
    if not values or not all(math.isfinite(v) and v > 0 for v in values):
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed: give numbers > 0, e.g. 0.005,0.004")
    return values


def cmd_study(args: argparse.Namespace) -> int:
    from .studies import ASPECT_RATIO, Base, parse_vary, run_study, settings_grid

    base = Base(Path(args.config) if args.config else None, args.preset, tuple(args.set))
    variants = [parse_vary(v) for v in args.vary]
    for axis in variants:
        if axis.key in (ASPECT_RATIO, "numerics.cell_size", "numerics.max_courant", "numerics.max_alpha_courant"):
            raise ConfigError(f"--vary {axis.key}: not in a study (its cell sizes and Courant numbers have options"
                              " of their own, and it compares one scene); use `foampile sweep`")
    if len({axis.key for axis in variants}) != len(variants):
        raise ConfigError("--vary: the same key is given twice")
    # Without --max-courant a study keeps the scene's own Courant number, so its cases are the scene's.
    courants = args.max_courant or [base.load().numerics.max_courant]
    run_study(base, settings_grid(args.cell_sizes, courants, variants), Path(args.out_dir),
              tolerance=args.tolerance, report=say)
    return 0


def cmd_keys(args: argparse.Namespace) -> int:
    from .cli_keys import as_json, as_table, select

    infos = select(args.section)
    print(as_json(infos) if args.json else as_table(infos))
    return 0


def cmd_sweep(args: argparse.Namespace) -> int:
    """A grid of cases from a base scene and --vary KEY=V1,V2,...; results in OUT_DIR/sweep.csv."""
    from .run import Status
    from .studies import Base, build_grid, parse_vary, run_sweep, sweep_exit_code

    base = Base(Path(args.config) if args.config else None, args.preset, tuple(args.set))
    axes = [parse_vary(v) for v in args.vary]
    if args.dry_run:
        for point in build_grid(axes, base.load(), args.keep):
            try:
                base.load(point.overrides)
                note = ""
            except ConfigError as error:
                note = f"  (invalid: {error})"
            say(f"{Path(args.out_dir) / point.name}: --set {' --set '.join(point.overrides)}{note}")
        return 0
    if args.slurm:
        return _submit_sweep(args, base, axes)
    results = run_sweep(
        base, axes, Path(args.out_dir), keep=args.keep, jobs=args.jobs, ranks=args.np, force=args.force,
        retry=args.retry, report=lambda m: say(f"sweep: {m}"),
    )
    failed = [r for r in results if r.status != Status.AT_REST]
    say(f"sweep: {len(results) - len(failed)}/{len(results)} cases at rest -> {Path(args.out_dir) / 'sweep.csv'}"
        + (f"; not at rest: {', '.join(f'{r.name} ({r.status})' for r in failed)}" if failed else ""))
    say(f"next: foampile report {args.out_dir} -o {Path(args.out_dir) / 'report'}")
    return sweep_exit_code(results)


def _submit_sweep(args: argparse.Namespace, base, axes) -> int:
    """--slurm: render the cases here, then one array task per case on the cluster."""
    from .studies import plan_sweep
    from .studies.slurm import submit, write_array_job

    out_dir = Path(args.out_dir)
    _, ready, invalid = plan_sweep(base, axes, out_dir, keep=args.keep, ranks=args.np, force=args.force,
                                   report=lambda m: say(f"sweep: {m}"))
    script = write_array_job(out_dir, ranks=args.np, retry=args.retry, partition=args.partition,
                             time_limit=args.time_limit)
    say(f"sweep: {len(ready)} case(s) rendered" + (f", {len(invalid)} invalid" if invalid else "") + f"; {script}")
    if args.no_submit:
        say(f"next: sbatch {script}   then: foampile gather {out_dir}")
        return 0
    job = submit(script)
    say(f"sweep: submitted Slurm array job {job}; when it is done: foampile gather {out_dir}")
    return 0


def cmd_sweep_task(args: argparse.Namespace) -> int:
    """One array task of a Slurm sweep: run and post-process case INDEX of OUT_DIR/sweep.json."""
    from .run import Status
    from .studies.slurm import run_array_task

    status = run_array_task(Path(args.out_dir), args.index, ranks=args.np, retry=args.retry)
    say(f"sweep-task {args.index}: {status['status']}" + (f" ({status['reason']})" if status.get("reason") else ""))
    return 0 if status["status"] == Status.AT_REST else 1


def cmd_gather(args: argparse.Namespace) -> int:
    """The results of a Slurm sweep (or any sweep folder) into OUT_DIR/sweep.csv."""
    from .run import Status
    from .studies import RESULTS_FILE, format_result, sweep_exit_code
    from .studies.slurm import gather

    results = gather(Path(args.out_dir))
    for result in results:
        say(format_result(result))
    say(f"gather: {sum(r.status == Status.AT_REST for r in results)}/{len(results)} cases at rest"
        f" -> {Path(args.out_dir) / RESULTS_FILE}")
    return sweep_exit_code(results)


def cmd_fit(args: argparse.Namespace) -> int:
    """The scene keys whose runs best reproduce measured deposits; fit.json, fit.csv, fit.png in OUT_DIR."""
    from .studies import CommandLine, Execution, SlurmOptions, format_fit, request_from, run_fit

    options = CommandLine(
        config=Path(args.config) if args.config else None, preset=args.preset, sets=tuple(args.set),
        experiment=args.experiment, citation=args.citation, targets=tuple(args.target), uncertainty=args.uncertainty,
        vary=tuple(args.vary), tolerances=tuple(args.tolerance), measure=args.measure, max_runs=args.max_runs,
        coarse=args.coarse, predict=tuple(args.predict),
    )
    execution = Execution(args.jobs, args.np, args.retry, args.force,
                          SlurmOptions(args.partition, args.time_limit) if args.slurm else None)
    record = run_fit(request_from(options), Path(args.out_dir), execution, report=lambda m: say(f"fit: {m}"))
    say(format_fit(record, Path(args.out_dir)))
    say(f"next: foampile report {args.out_dir} -o {Path(args.out_dir) / 'report'}")
    return 0


def cmd_report(args: argparse.Namespace) -> int:
    """An HTML report with PNG figures of one or more cases or sweeps."""
    from .report import write_report

    index = write_report([Path(d) for d in args.dirs], Path(args.output), title=args.title,
                         dead_zone_speed=args.dead_zone_speed, experiment=args.experiment, citation=args.citation,
                         report=say)
    say(f"report: {index}")
    return 0


def _add_experiment_arguments(parser: argparse.ArgumentParser, what: str) -> None:
    parser.add_argument("--experiment", type=Path, default=None, metavar="CSV",
                        help=f"{what}: x_m,h_m in metres (docs/reports.md)")
    parser.add_argument("--citation", default="", help="where the measurement comes from (else the CSV's # citation line)")


def _add_scene_arguments(parser: argparse.ArgumentParser) -> None:
    # Not an argparse mutually exclusive group: one holding a positional cannot be parsed
    # intermixed (see _Parser); main checks that exactly one of the two is given.
    parser.add_argument("config", nargs="?", help="scene file (TOML), or give --preset NAME instead")
    parser.add_argument("--preset", choices=preset_names(), help="a built-in scene, instead of a scene file")
    parser.set_defaults(scene_source=True)
    parser.add_argument(
        "--set", action="append", default=[], metavar="KEY=VALUE",
        help="override a scene key, e.g. grains.friction_angle=38.75 (repeatable; see `foampile keys`)",
    )


# Shown by `foampile COMMAND --help`, and when a command that needs arguments is given none.
EXAMPLES = {
    "setup": ["foampile setup --preset case-i runs/case-i",
              "foampile setup my-pile.toml --set grains.friction_angle=38.75 runs/phi38"],
    "run": ["foampile run runs/case-i", "foampile run --np 2 runs/case-i"],
    "post": ["foampile post runs/case-i"],
    "study": ["foampile study --preset case-ii --cell-sizes 0.005,0.004,0.0033 runs/cells",
              "foampile study --preset mui-slot --cell-sizes 0.005 --vary geometry.slot_model=resolved,wall_friction runs/slot"],
    "sweep": ["foampile sweep --preset case-i --vary grains.friction_angle=30,34,38 runs/phi",
              "foampile sweep --preset case-i --vary pile.aspect_ratio=0.5,1,2 --dry-run runs/aspect"],
    "fit": ["foampile fit --preset case-ii --experiment deposit.csv --vary grains.friction_angle=28:42 runs/fit",
            "foampile fit --preset case-i --target runout_m=0.315 --vary grains.friction_angle=25:45 runs/fit-i",
            "foampile fit fit.toml runs/fit-joint   (several experiments, each with its scene: docs/fit.md)"],
    "report": ["foampile report runs/case-i -o runs/case-i/report", "foampile report runs/phi -o runs/phi/report"],
    "sweep-task": ["foampile sweep-task runs/phi 0   (what OUT_DIR/sweep.sbatch runs)"],
    "gather": ["foampile gather runs/phi"],
    "keys": ["foampile keys", "foampile keys grains", "foampile keys --json"],
}
NEEDS_ARGUMENTS = ("setup", "run", "post", "study", "sweep", "fit", "report", "sweep-task", "gather")


class _Parser(argparse.ArgumentParser):
    """argparse, with its usage errors in one line like every other error of foampile, and a
    command's positionals allowed before, between and after its options."""

    commands: dict[str, argparse.ArgumentParser] = {}
    _intermixing = False

    def parse_known_args(self, args=None, namespace=None):  # type: ignore[no-untyped-def, override]
        # Plain argparse takes a command's positionals in one run only: `foampile setup scene.toml
        # --force runs/x` would leave runs/x over. A command (no subcommands of its own) is parsed
        # intermixed, which calls this method again for each of its two passes.
        if self._subparsers is None and not self._intermixing:
            self._intermixing = True
            try:
                return self.parse_known_intermixed_args(args, namespace)
            finally:
                self._intermixing = False
        return super().parse_known_args(args, namespace)

    def error(self, message: str) -> NoReturn:
        message = message.replace("\n", "\\n")  # a value quoted in the message may hold a newline
        self.exit(EXIT_ERROR, f"foampile: error: {message} (see `{self.prog} --help`)\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="foampile", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"foampile {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    parser.commands = sub.choices

    def add(name: str, func: Callable[[argparse.Namespace], int], help: str) -> argparse.ArgumentParser:
        epilog = "examples:\n" + "\n".join(f"  {e}" for e in EXAMPLES[name]) if name in EXAMPLES else None
        p = sub.add_parser(name, help=help, description=help, epilog=epilog,
                           formatter_class=argparse.RawDescriptionHelpFormatter)
        p.set_defaults(func=func)
        return p

    add("bootstrap", cmd_bootstrap, "install OpenFOAM, fetch its headers, build the viscosity library (idempotent)")
    add("doctor", cmd_doctor, "say what is present, what is missing and the command that fixes it")

    p = add("setup", cmd_setup, "render an interFoam case from a scene")
    _add_scene_arguments(p)
    p.add_argument("case_dir", help="the case folder to create")
    p.add_argument("--force", action="store_true", help="replace an existing case folder")

    p = add("run", cmd_run, "mesh, fill and run a case to rest, with live progress")
    p.add_argument("case_dir", help="the case folder (made by `foampile setup`)")
    p.add_argument("--retry", action="store_true", help="run a case whose earlier run failed again, from its last written time")
    p.add_argument("--np", type=_ranks, default=1, metavar="N", help="MPI ranks (decomposePar + mpirun), default 1")

    p = add("post", cmd_post, "write profiles, summary and plot of a run into CASE_DIR/post")
    p.add_argument("case_dir", help="the case folder (run by `foampile run`)")
    _add_experiment_arguments(p, "attach a measured deposit to the case (a copy is kept in it), replacing any earlier one")

    p = add("demo", cmd_demo, "the main job: bootstrap, set up, run and post-process a preset (default case-i)")
    p.add_argument("case_dir", nargs="?", help="case folder (default runs/PRESET)")
    p.add_argument("--preset", default="case-i", choices=preset_names())
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")

    p = add("study", cmd_study, "speed against accuracy: run a scene at several cell sizes and Courant numbers")
    _add_scene_arguments(p)
    p.add_argument("--cell-sizes", type=_numbers, required=True, metavar="DX,DX,...", help="cell sizes [m]")
    p.add_argument("--max-courant", type=_numbers, default=None, metavar="CO,CO,...",
                   help="maximum Courant numbers (default: the scene's numerics.max_courant)")
    p.add_argument("--tolerance", type=_fraction, default=0.03,
                   help="accepted relative error, > 0 and <= 1 (default 0.03)")
    p.add_argument("--vary", action="append", default=[], metavar="KEY=V1,V2,...",
                   help="another key to compare, e.g. geometry.slot_model=resolved,wall_friction (repeatable);"
                        " its first value is the reference's")
    p.add_argument("out_dir", help="the study's folder: one case per setting, study.csv, study.json, study.png")

    p = add("sweep", cmd_sweep, "run a grid of cases, --vary KEY=V1,V2,..., concurrently; results in OUT_DIR/sweep.csv")
    _add_scene_arguments(p)
    p.add_argument("--vary", action="append", required=True, metavar="KEY=V1,V2,...",
                   help="a scene key and its values (repeatable: the grid is every combination);"
                        " pile.aspect_ratio=A1,A2,... sets pile.length and pile.height (see --keep)")
    p.add_argument("--keep", choices=["area", "length", "height"], default="area",
                   help="what pile.aspect_ratio keeps of the base pile: its area L*H (default), L or H")
    p.add_argument("--jobs", type=_whole(1), default=None, metavar="N",
                   help="cases run at a time, each serial (default: one per core)")
    p.add_argument("--force", action="store_true", help="re-render case folders that exist")
    p.add_argument("--retry", "--retry-failed", action="store_true", help="run cases whose earlier run failed again")
    p.add_argument("--np", type=_ranks, default=1, metavar="N",
                   help="MPI ranks per case (default 1); --jobs x --np never exceeds the cores")
    p.add_argument("--slurm", action="store_true",
                   help="render the cases, then submit one Slurm array task per case (see `foampile gather`)")
    p.add_argument("--no-submit", action="store_true", help="with --slurm: write OUT_DIR/sweep.sbatch only")
    p.add_argument("--partition", default=None, help="with --slurm: the Slurm partition")
    p.add_argument("--time-limit", default="02:00:00", help="with --slurm: each task's time limit (default 02:00:00)")
    p.add_argument("--dry-run", action="store_true", help="list the cases and their overrides, run nothing")
    p.add_argument("out_dir", help="the sweep folder: one case folder per point, sweep.csv, sweep.json")

    p = add("fit", cmd_fit, "search one or two scene keys for the values that best reproduce measured deposits")
    _add_scene_arguments(p)
    p.add_argument("--vary", action="append", default=[], metavar="KEY=LOW:HIGH",
                   help="a key to fit and its bounds, e.g. grains.friction_angle=28:42 (once or twice)")
    p.add_argument("--experiment", type=Path, default=None, metavar="CSV",
                   help="the measured deposit: x_m,h_m in metres (docs/reports.md)")
    p.add_argument("--citation", default="", help="where the measurement comes from (else the CSV's # citation line)")
    p.add_argument("--target", action="append", default=[], metavar="KEY=VALUE",
                   help="a measured summary quantity, e.g. runout_m=0.315 (repeatable)")
    p.add_argument("--uncertainty", type=_positive, default=None, metavar="FRACTION",
                   help="the measurement's uncertainty, in the misfit's units (e.g. 0.02): the intervals' threshold")
    p.add_argument("--measure", choices=["profile", "runout", "height", "runout+height", "targets"], default=None,
                   help="what to match (default: the profile if there is one, else the targets)")
    p.add_argument("--tolerance", action="append", default=[], metavar="KEY=VALUE",
                   help="stop when the key is known to this (default 0.25 deg for an angle, else 1 %% of the bounds' middle)")
    p.add_argument("--max-runs", type=_whole(1), default=None, metavar="N", help="the run budget (default 12)")
    p.add_argument("--coarse", type=_whole(2, 20), default=None, metavar="N",
                   help="one key: points of the first, concurrent sweep (default 4; two keys start from 5)")
    p.add_argument("--predict", action="append", default=[], metavar="SCENE",
                   help="a scene file or preset to run with the fitted values (repeatable)")
    p.add_argument("--jobs", type=_whole(1), default=None, metavar="N",
                   help="cases run at a time, each serial (default: one per core)")
    p.add_argument("--np", type=_ranks, default=1, metavar="N", help="MPI ranks per case (default 1)")
    p.add_argument("--retry", action="store_true", help="run values whose earlier run failed again")
    p.add_argument("--force", action="store_true", help="re-render case folders that hold another scene")
    p.add_argument("--slurm", action="store_true",
                   help="run each batch of values as a Slurm array job, and wait for it")
    p.add_argument("--partition", default=None, help="with --slurm: the Slurm partition")
    p.add_argument("--time-limit", default="02:00:00", help="with --slurm: each task's time limit (default 02:00:00)")
    p.add_argument("out_dir", help="the fit's folder (a sweep folder): a case per value, fit.json, fit.csv, fit.png")

    p = add("report", cmd_report, "write an HTML report (PNG figures beside it) of cases or sweeps")
    p.add_argument("dirs", nargs="+", metavar="DIR", help="a case folder or a sweep folder (several are overlaid)")
    p.add_argument("-o", "--output", required=True, metavar="REPORT_DIR", help="folder for index.html and the figures")
    p.add_argument("--title", default=None, help="the report's title (default: from the cases)")
    p.add_argument("--dead-zone-speed", type=_positive, default=None, metavar="M_PER_S",
                   help="grains slower than this are outlined as the dead zone (default: each scene's rest.speed)")
    _add_experiment_arguments(p, "compare every run with this measured deposit, in place of what the cases have attached")

    p = add("sweep-task", cmd_sweep_task, "one Slurm array task of a sweep: run and post-process case INDEX")
    p.add_argument("out_dir", help="the sweep folder (with its sweep.json)")
    p.add_argument("index", type=_whole(0), help="the case's index in sweep.json, from 0 (SLURM_ARRAY_TASK_ID)")
    p.add_argument("--np", type=_ranks, default=1, metavar="N", help="MPI ranks (default 1)")
    p.add_argument("--retry", action="store_true", help="run the case again if its earlier run failed")

    p = add("gather", cmd_gather, "gather a (Slurm) sweep's results into OUT_DIR/sweep.csv")
    p.add_argument("out_dir", help="the sweep folder (with its sweep.json)")

    p = add("keys", cmd_keys, "list every scene key with its default, unit, range and meaning")
    p.add_argument("section", nargs="?", metavar="TABLE",
                   help="only one table's keys (grains, numerics, ...) or one key (grains.friction_angle)")
    p.add_argument("--json", action="store_true", help="a JSON list of {key, default, unit, allowed, doc}, for scripts")
    return parser


def _interrupt(signum: int, frame: object) -> None:
    raise KeyboardInterrupt  # a kill (SIGTERM) cleans up as Ctrl-C does: solvers stopped, nothing marked done


# What to do about the common ones, beside the system's own words.
_OS_HINTS = {
    errno.EACCES: "check the permissions of the file and its folders",
    errno.EPERM: "check the permissions of the file and its folders",
    errno.EROFS: "choose a folder on a writable disk",
    errno.ENOSPC: "the disk is full: free some space or choose another disk",
    errno.EDQUOT: "your disk quota is used up",
    errno.ENOTDIR: "a part of the path is a file, not a folder",
    errno.EISDIR: "a folder is where a file was expected",
    errno.EEXIST: "something is already there: a file where a folder was expected?",
}


def _os_error(error: OSError) -> str:
    """``path: reason (hint)`` for a file that could not be read or written."""
    names = [str(n) for n in (error.filename, error.filename2) if n is not None]
    names = [n if n.isprintable() else repr(n) for n in names]
    reason = error.strerror or " ".join(str(error).split()) or type(error).__name__
    hint = f" ({_OS_HINTS[error.errno]})" if error.errno in _OS_HINTS else ""
    return (f"{' -> '.join(names)}: {reason}" if names else reason) + hint


def _usage(parser: _Parser, command: str) -> int:
    """A command that needs arguments, given none: its usage and examples, as a mistake (exit 2)."""
    sub = parser.commands[command]
    examples = "".join(f"  {e}\n" for e in EXAMPLES.get(command, ()))
    print(f"{sub.format_usage()}{sub.description}\nexamples:\n{examples}see `{sub.prog} --help` for every option",
          file=sys.stderr)
    return EXIT_ERROR


def main(argv: Sequence[str] | None = None) -> int:
    signal.signal(signal.SIGTERM, _interrupt)
    parser = build_parser()
    argv = list(sys.argv[1:] if argv is None else argv)
    if len(argv) == 1 and argv[0] in NEEDS_ARGUMENTS:
        return _usage(parser, argv[0])
    try:
        args = parser.parse_args(argv)
        if getattr(args, "scene_source", False) and (args.config is None) == (args.preset is None):
            parser.commands[args.command].error("give a scene file or --preset NAME, one of the two")
    except SystemExit as stop:  # --help, --version, or a usage error (printed in one line)
        return stop.code if isinstance(stop.code, int) else EXIT_ERROR

    shown = warnings.showwarning

    def show(message, category, filename, lineno, file=None, line=None):  # type: ignore[no-untyped-def]
        # One line, as every message of foampile; another library's warning says where it came from.
        text = " ".join(str(message).split())
        if not issubclass(category, FoampileWarning):
            text = f"{category.__name__} from {Path(filename).name}:{lineno}: {text}"
        print(f"foampile: warning: {text}", file=sys.stderr, flush=True)

    warnings.showwarning = show
    try:
        return args.func(args)
    except FoampileError as error:
        print(f"foampile: error: {error}", file=sys.stderr)
        return EXIT_ERROR
    except BrokenPipeError:
        _quiet_stdout()  # `foampile keys | head`: the reader left, nothing is wrong
        return EXIT_ERROR
    except OSError as error:
        # A file the command cannot read or write is the user's to fix, not a bug: no traceback.
        print(f"foampile: error: {_os_error(error)}", file=sys.stderr)
        return EXIT_ERROR
    except KeyboardInterrupt:
        print("\nfoampile: interrupted; nothing finished was overwritten, rerun to continue", file=sys.stderr)
        return EXIT_INTERRUPTED
    finally:
        warnings.showwarning = shown


def _quiet_stdout() -> None:
    """Point stdout at /dev/null, so that Python's flush at exit does not complain of the closed pipe."""
    try:
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):
        pass


if __name__ == "__main__":
    sys.exit(main())
