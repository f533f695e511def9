"""Command line: ``flexdyn run SCENE.toml [--model beam] [--out DIR] [--set KEY=VALUE]... [--vtk]``
and ``flexdyn view DIR [--screenshot FILE.png] [--field NAME] [--frame N] [--scale S]``.

Exit codes: 0 when the run finished (``ok``) or the solution grew past the
scene's bound (``diverged``); 2 for bad input; 3 when the solver failed; 130
when interrupted.  ``view``: 0 when shown or saved; 2 for bad input (no such
folder, no ``solution.pvd``, an unknown field or frame); 1 when it cannot
render here (pyvista missing, no display, no off-screen OpenGL).
"""

import argparse
import sys
from pathlib import Path

from .errors import SceneError, SolverError

EXIT_OK, EXIT_INPUT, EXIT_SOLVER, EXIT_INTERRUPTED = 0, 2, 3, 130


def _parser():
    parser = argparse.ArgumentParser(
        prog="flexdyn",
        description="Elastic bodies in large, non-steady rigid motion (Weng & Greenwood 1992).",
    )
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    run = commands.add_parser("run", help="simulate a scene and write its history, summary and plot")
    run.add_argument("scene", type=Path, help="scene file (TOML)")
    run.add_argument("--model", choices=("beam", "solid"), default="beam", help="which path (default: beam)")
    run.add_argument("--out", type=Path, help="output folder (default: flexdyn-out/<scene>-<model>)")
    run.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                     help="override a scene entry by its dotted path, the value read as TOML (repeatable)")
    run.add_argument("--vtk", action="store_true", help="write a VTK series (solution.pvd)")
    run.add_argument("--quiet", action="store_true", help="no progress line and no report")
    view = commands.add_parser("view", help="show a run's VTK series (needs pyvista: pip install flexdyn[viz])",
                               description="Show one frame of DIR/solution.pvd: the body deformed by its "
                               "displacement, coloured by a field.")
    view.add_argument("directory", type=Path, help="output folder of flexdyn run --vtk (or its solution.pvd)")
    view.add_argument("--screenshot", type=Path, metavar="FILE.png",
                      help="render off screen and save a PNG instead of opening a window")
    view.add_argument("--field", default="displacement",
                      help="point or cell array to colour by (default: displacement); vectors show their "
                           "magnitude, tensors their von Mises form; NAME.y or NAME.xy picks a component")
    view.add_argument("--frame", type=int, default=-1, help="frame index, negative from the end (default: -1)")
    view.add_argument("--scale", type=float, default=1.0, help="factor on the displacement (default: 1)")
    view.add_argument("--undeformed", action="store_true", help="draw the body undeformed")
    return parser


def _report(result):
    s = result.summary
    print(f"{s['status']}: {s['message']}")
    print(f"  model {s['model']}, {s['dofs']} dofs, {s['steps']} steps, {s['newton_iterations']} Newton "
          f"iterations, {s['step_reductions']} step reductions, {s['wall_s']:.3f} s "
          f"(set-up {s['setup_s']:.3f} s)")
    for name, d in result.probes.items():
        i = abs(d[:, 1]).argmax()
        print(f"  {name}: peak |v| {abs(d[i, 1]):.6g} m at t = {result.t[i]:.6g} s; "
              f"final u = {d[-1, 0]:.6g} m, v = {d[-1, 1]:.6g} m")
    if result.out is not None:
        print(f"  wrote {result.out}/")


def _run(args):
    from .scene import load_scene
    from .simulation import run

    scene = load_scene(args.scene, overrides=args.overrides)
    out = args.out or Path("flexdyn-out") / f"{args.scene.stem}-{args.model}"
    progress = False if args.quiet else None
    try:
        result = run(scene, model=args.model, out=out, vtk=args.vtk or None, progress=progress)
    except SolverError as exc:
        print(f"flexdyn: solver failed: {exc}\n  partial results in {out}/", file=sys.stderr)
        return EXIT_SOLVER
    except KeyboardInterrupt:
        print(f"\nflexdyn: interrupted; partial results in {out}/", file=sys.stderr)
        return EXIT_INTERRUPTED
    if not args.quiet:
        _report(result)
    return EXIT_OK


def _view(args):
    from .view import view

    try:
        path = view(args.directory, field=args.field, frame=args.frame, screenshot=args.screenshot,
                    scale=args.scale, warp=not args.undeformed)
    except (ImportError, RuntimeError) as exc:
        print(f"flexdyn: {exc}", file=sys.stderr)
        return 1
    if path is not None:
        print(f"wrote {path}")
    return EXIT_OK


def main(argv=None):
    """Entry point of the ``flexdyn`` command; returns the exit code."""
    args = _parser().parse_args(argv)
    try:
        return {"run": _run, "view": _view}[args.command](args)
    except SceneError as exc:
        print(f"flexdyn: {exc}", file=sys.stderr)
        return EXIT_INPUT


if __name__ == "__main__":
    sys.exit(main())
