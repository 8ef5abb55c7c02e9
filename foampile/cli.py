"""The ``foampile`` command line: bootstrap, doctor, setup, run, post, and demo (all of them).

Expected failures (``FoampileError``) print one line and exit non-zero, without a traceback.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Callable, Sequence

from . import __version__
from .config import describe_keys, load_scene, preset_names
from .errors import FoampileError

EXIT_ERROR = 2
EXIT_INTERRUPTED = 130


def say(message: str) -> None:
    print(f"[foampile] {message}", flush=True)


def _load(args: argparse.Namespace):
    return load_scene(Path(args.config) if args.config else None, preset=args.preset, overrides=args.set)


def cmd_bootstrap(args: argparse.Namespace) -> int:
    from .bootstrap import bootstrap

    library = bootstrap(report=say)
    say(f"ready: viscosity library {library}")
    return 0


def cmd_doctor(args: argparse.Namespace) -> int:
    from .bootstrap import doctor, format_doctor

    checks = doctor()
    print(format_doctor(checks))
    return 0 if all(c.ok for c in checks) else 1


def cmd_setup(args: argparse.Namespace) -> int:
    from .case import write_case
    from .domain import mesh_for
    from .native import library_path

    scene = _load(args)
    case_dir = Path(args.case_dir)
    if case_dir.exists() and not args.force:
        raise FoampileError(f"{case_dir} exists: choose another folder or pass --force to replace it")
    library = library_path(build=True, report=say)
    write_case(scene, case_dir, library, force=args.force)
    mesh = mesh_for(scene)
    say(
        f"{case_dir}: interFoam case for '{scene.name}', {mesh.length:.3g} x {mesh.height:.3g} m box,"
        f" {mesh.nx} x {mesh.ny} = {mesh.cells} cells of {mesh.dx * 1000:.3g} mm"
    )
    say(f"next: foampile run {case_dir}   (or {case_dir}/Allrun with plain OpenFOAM)")
    return 0


def cmd_run(args: argparse.Namespace) -> int:
    from .runner import run_case

    run_case(Path(args.case_dir), report=say)
    return 0


def cmd_post(args: argparse.Namespace) -> int:
    from .post import post_process

    post_process(Path(args.case_dir), report=say)
    return 0


def cmd_demo(args: argparse.Namespace) -> int:
    """The main job: set up (unless already there), run to rest, post-process."""
    from .bootstrap import bootstrap
    from .case import SCENE_FILE, write_case
    from .post import post_process
    from .runner import run_case

    case_dir = Path(args.case_dir or f"runs/{args.preset}")
    library = bootstrap(report=say)
    if (case_dir / SCENE_FILE).is_file():
        say(f"{case_dir}: case exists; continuing it")
    else:
        write_case(load_scene(preset=args.preset, overrides=args.set), case_dir, library)
        say(f"{case_dir}: rendered preset {args.preset}")
    run_case(case_dir, report=say)
    post_process(case_dir, report=say)
    say(f"done: see {case_dir}/post/summary.json and {case_dir}/post/final_profile.png")
    return 0


def cmd_keys(args: argparse.Namespace) -> int:
    rows = describe_keys()
    width = max(len(r[0]) for r in rows)
    for key, default, unit, doc in rows:
        print(f"{key:<{width}}  {default:<22} {unit:<28} {doc}")
    return 0


def _add_scene_arguments(parser: argparse.ArgumentParser) -> None:
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("config", nargs="?", help="scene file (TOML)")
    source.add_argument("--preset", choices=preset_names(), help="a built-in scene")
    parser.add_argument(
        "--set", action="append", default=[], metavar="KEY=VALUE",
        help="override a scene key, e.g. grains.friction_angle=38.75 (repeatable; see `foampile keys`)",
    )


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="foampile", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"foampile {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)

    def add(name: str, func: Callable[[argparse.Namespace], int], help: str) -> argparse.ArgumentParser:
        p = sub.add_parser(name, help=help, description=help)
        p.set_defaults(func=func)
        return p

    add("bootstrap", cmd_bootstrap, "install OpenFOAM, fetch its headers, build the viscosity library (idempotent)")
    add("doctor", cmd_doctor, "say what is present, what is missing and the command that fixes it")

    p = add("setup", cmd_setup, "render an interFoam case from a scene")
    _add_scene_arguments(p)
    p.add_argument("case_dir", help="the case folder to create")
    p.add_argument("--force", action="store_true", help="replace an existing case folder")

    p = add("run", cmd_run, "mesh, fill and run a case to rest, with live progress")
    p.add_argument("case_dir")

    p = add("post", cmd_post, "write profiles, summary and plot of a run into CASE_DIR/post")
    p.add_argument("case_dir")

    p = add("demo", cmd_demo, "the main job: bootstrap, set up, run and post-process a preset (default case-i)")
    p.add_argument("case_dir", nargs="?", help="case folder (default runs/PRESET)")
    p.add_argument("--preset", default="case-i", choices=preset_names())
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")

    add("keys", cmd_keys, "list every scene key with its default, unit, range and meaning")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(list(sys.argv[1:] if argv is None else argv))
    try:
        return args.func(args)
    except FoampileError as error:
        print(f"foampile: error: {error}", file=sys.stderr)
        return EXIT_ERROR
    except KeyboardInterrupt:
        print("\nfoampile: interrupted; nothing finished was overwritten, rerun to continue", file=sys.stderr)
        return EXIT_INTERRUPTED


if __name__ == "__main__":
    sys.exit(main())
