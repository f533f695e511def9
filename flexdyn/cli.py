"""Command line: ``flexdyn run SCENE.toml [--model beam] [--out DIR] [--set KEY=VALUE]... [--vtk]``,
``flexdyn compare SCENE.toml [--body NAME] [--out DIR] [--set ...]``,
``flexdyn study SCENE.toml --model beam|solid [--ladder time|space|element|integrator|section] [--levels N]
[--steps DT,...] [--counts N,...] [--elements NAME,...] [--integrators KIND,...] [--probe NAME]
[--component u|v|w] [--reference FILE.csv] [--workers N] [--out DIR]``,
``flexdyn modes SCENE.toml [--model beam|solid|reduced] [--omega A:B:N] [--count N] [--chunks N] [--vtk] [--out DIR]
[--set ...]``,
``flexdyn static SCENE.toml [--model M] [--out DIR] [--set ...]``,
``flexdyn stress [--out DIR] [--quick] [--case NAME]...``,
``flexdyn reduce SCENE.toml [--modes N] [--out FILE] [--set ...]``
and ``flexdyn view DIR [--screenshot FILE.png] [--movie FILE.mp4|FILE.gif] [--field NAME] [--frame N] [--scale S]``.

Exit codes: 0 when the run finished (``ok``) or the solution grew past the
scene's bound (``diverged``); 2 for bad input; 3 when the solver failed; 130
when interrupted (``compare`` and ``study`` likewise).  ``view``: 0 when shown or saved; 2 for bad input (no such
folder, no ``solution.pvd``, an unknown field or frame); 1 when it cannot
render here (pyvista missing, no display, no off-screen OpenGL).  ``modes``: 0 when
the sweep finished (a critical speed found or not); 2 for bad input (a malformed
``--omega``); 3 when a steady state or an eigen solve failed (after its fallbacks, naming the speed);
it writes a line per finished speed on stderr unless ``--quiet``.  Every command that writes checks
``--out`` (a folder; for ``reduce`` a file) before any work: an existing file, or a folder that cannot
be made, is bad input (2).  ``stress``: 0 when
every case ran (its rows carry the statuses, failed ones included); 2 for an unknown ``--case``.

``study``, ``modes``, ``stress`` and ``compare`` take ``--scheduler ADDRESS`` (default: the
environment variable ``FLEXDYN_SCHEDULER``): their independent runs go to that dask.distributed
scheduler (:mod:`flexdyn.analysis.executors`); a scheduler that does not answer is bad input (2).

``reduce``: 0 when written; 2 for bad input (more modes than the mesh has, no solid); 3 when the steady
state about ``reduced.speed`` failed.
"""

import argparse
import signal
import sys
from pathlib import Path

from .errors import SceneError, SolverError
from .analysis.executors import SCHEDULER_ENV, executor_for
from .analysis.ladders import LADDERS
from .analysis.peaks import peaks_line
from .io.paths import output_file, output_folder

EXIT_OK, EXIT_INPUT, EXIT_SOLVER, EXIT_INTERRUPTED = 0, 2, 3, 130


def _parser():
    parser = argparse.ArgumentParser(
        prog="flexdyn",
        description="Elastic bodies in large, non-steady rigid motion (Weng & Greenwood 1992).",
    )
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    run = commands.add_parser("run", help="simulate a scene and write its history, summary and plot")
    run.add_argument("scene", type=Path, help="scene file (TOML)")
    run.add_argument("--model", choices=("beam", "solid", "reduced", "beam3d", "rigid"), default=None,
                     help="which path (default: beam); reduced: the solid on a few modes ([reduced]); "
                          "rigid: the scene's body as a rigid body (Eq. 59); none for a scene of several "
                          "bodies ([[bodies]], each names its model)")
    run.add_argument("--out", type=Path, help="output folder (default: flexdyn-out/<scene>-<model>)")
    run.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                     help="override a scene entry by its dotted path, the value read as TOML (repeatable)")
    run.add_argument("--vtk", action="store_true", help="write a VTK series (solution.pvd)")
    run.add_argument("--quiet", action="store_true", help="no progress line and no report (warnings still go to stderr)")
    modes = commands.add_parser("modes", help="natural frequencies about the steady spinning state against spin "
                                "speed (Campbell diagram) and the critical speed",
                                description="Linearize about the steady state at constant spin, solve the "
                                "gyroscopic eigenproblem at each speed and locate the critical speed (brentq).")
    modes.add_argument("scene", type=Path, help="scene file (TOML)")
    modes.add_argument("--model", choices=("beam", "solid", "reduced", "beam3d"), default=None,
                       help="which path (default: beam; none for a scene of several bodies)")
    modes.add_argument("--omega", metavar="A:B:N",
                       help="N evenly spaced speeds from A to B rad/s, both included "
                            "(default: 0 to 1.5 motion.omega, 16 speeds)")
    modes.add_argument("--count", type=int, default=6, help="frequencies per speed (default: 6)")
    modes.add_argument("--chunks", type=int, default=1,
                       help="cut the sweep into N runs of neighbouring speeds, each continued on its own, run "
                            "side by side (default: 1, one continuation)")
    modes.add_argument("--vtk", action="store_true",
                       help="write the mode shapes as a VTK series, one frame per speed (DIR/shapes/solution.pvd; "
                            "look at it with: flexdyn view DIR/shapes --field mode1)")
    modes.add_argument("--out", type=Path, help="output folder (default: flexdyn-out/<scene>-<model>-modes)")
    modes.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                       help="override a scene entry by its dotted path, the value read as TOML (repeatable)")
    modes.add_argument("--quiet", action="store_true", help="no report and no progress lines")
    static = commands.add_parser("static", help="the static (or steady spinning) equilibrium of a scene, in load steps",
                                 description="Solve R(0, q, 0, 0) = 0 in static.steps load steps; write "
                                 "static.json (probes' u, v, w and section rotations) and summary.json.")
    static.add_argument("scene", type=Path, help="scene file (TOML)")
    static.add_argument("--model", choices=("beam", "solid", "reduced", "beam3d", "rigid"), default=None,
                        help="which path (default: beam)")
    static.add_argument("--out", type=Path, help="output folder (default: flexdyn-out/<scene>-<model>-static)")
    static.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                        help="override a scene entry by its dotted path, the value read as TOML (repeatable)")
    static.add_argument("--quiet", action="store_true", help="no report")
    compare = commands.add_parser("compare",
                                  help="run two paths on one scene (the beam and the solid) and compare them")
    compare.add_argument("scene", type=Path, help="scene file (TOML)")
    compare.add_argument("--models", default="beam,solid", metavar="A,B",
                         help="the two paths, the reference first (default: beam,solid)")
    compare.add_argument("--out", type=Path, help="output folder (default: flexdyn-out/<scene>-compare)")
    compare.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                         help="override a scene entry by its dotted path, the value read as TOML (repeatable)")
    compare.add_argument("--body", help="a scene of several bodies: the body run as a beam and as a solid, the "
                         "others as declared")
    compare.add_argument("--quiet", action="store_true", help="no progress line and no report")
    study = commands.add_parser("study", help="error against run time over a ladder of refinements")
    study.add_argument("scene", type=Path, help="scene file (TOML)")
    study.add_argument("--model", choices=("beam", "solid"), required=True, help="which path")
    study.add_argument("--ladder", choices=LADDERS,
                       help="what to refine (default: the scene's study.ladder, else time)")
    for flag, key, what in (("--levels", "levels", "N"), ("--steps", "steps", "DT,DT,..."),
                            ("--counts", "counts", "N,N,..."), ("--elements", "elements", "NAME,NAME,..."),
                            ("--integrators", "integrators", "KIND,KIND,..."), ("--probe", "probe", "NAME"),
                            ("--component", "component", "u|v|w")):
        study.add_argument(flag, dest=f"study_{key}", metavar=what, help=f"overrides study.{key} (docs/scenes.md)")
    study.add_argument("--reference", type=Path, metavar="FILE.csv",
                       help="reference history (t and PROBE.COMPONENT columns; overrides study.reference)")
    study.add_argument("--workers", type=int, help="worker processes (default: the cores)")
    study.add_argument("--out", type=Path, help="output folder (default: flexdyn-out/<scene>-<model>-study)")
    study.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                       help="override a scene entry by its dotted path, the value read as TOML (repeatable)")
    study.add_argument("--quiet", action="store_true", help="no progress line and no report")
    stress = commands.add_parser("stress", help="run the suite of stiff and extreme cases and tabulate them",
                                 description="Run the named stress cases (flexdyn.analysis.stress.CASES) on each path "
                                 "and integrator; write stress.csv and stress.json and print the table.")
    stress.add_argument("--out", type=Path, help="output folder (default: flexdyn-out/stress)")
    stress.add_argument("--quick", action="store_true", help="the cases with a short variant only (under a minute)")
    stress.add_argument("--case", dest="cases", action="append", default=[], metavar="NAME",
                        help="run only this case (repeatable)")
    stress.add_argument("--quiet", action="store_true", help="no table")
    reduce = commands.add_parser("reduce", help="build and save a reduced model of the scene's solid",
                                 description="Build the reduced basis, inertia operators and elastic tensors of "
                                 "the scene's solid mesh ([reduced] keys) and save them for --model reduced.")
    reduce.add_argument("scene", type=Path, help="scene file (TOML)")
    reduce.add_argument("--modes", type=int, help="vibration modes (overrides reduced.modes)")
    reduce.add_argument("--out", type=Path, help="file to write (default: SCENE-HASH.reduced.npz in the user cache, $XDG_CACHE_HOME/flexdyn or ~/.cache/flexdyn)")
    reduce.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                        help="override a scene entry by its dotted path, the value read as TOML (repeatable)")
    reduce.add_argument("--quiet", action="store_true", help="no report and no progress lines")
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
    view.add_argument("--scale", type=float, default=None,
                      help="factor on the displacement (default: the largest displacement drawn as a tenth of "
                           "the body's size, written on the picture)")
    view.add_argument("--movie", type=Path, metavar="FILE",
                      help="render every frame into a movie, FILE.mp4 (imageio-ffmpeg) or FILE.gif")
    view.add_argument("--undeformed", action="store_true", help="draw the body undeformed")
    for command in (modes, compare, study, stress):
        command.add_argument("--scheduler", metavar="ADDRESS",
                             help="run the independent runs on this dask.distributed scheduler (tcp://HOST:8786; "
                                  f"default: ${SCHEDULER_ENV}, else local processes; needs flexdyn[dask])")
    return parser


def _report(result):
    s = result.summary
    print(f"{s['status']}: {s['message']}")
    print(f"  model {s['model']}, {s['dofs']} dofs, {s['steps']} steps, {s['newton_iterations']} Newton "
          f"iterations, {s['step_reductions']} step reductions, {s['wall_s']:.3f} s "
          f"(set-up {s['setup_s']:.3f} s)")
    for name, d in result.probes.items():
        print(f"  {name}: {peaks_line(result.t, d)}")
    if result.out is not None:
        print(f"  wrote {result.out}/")


def _guarded(work, out, partial=True):
    """``(work(), 0)``, or ``(None, code)`` with a message: 3 for a solver failure, 130 for Ctrl-C.
    ``partial``: the work writes into ``out`` as it goes (a run's history), so a failure leaves partial
    results there; else it writes its files only at the end, and a failure leaves nothing."""
    where = f"; partial results in {out}/" if partial else f"; nothing was written to {out}/"
    try:
        return work(), EXIT_OK
    except SolverError as exc:
        print(f"flexdyn: solver failed: {exc}{where}", file=sys.stderr)
        return None, EXIT_SOLVER
    except KeyboardInterrupt:
        print(f"\nflexdyn: interrupted{where}", file=sys.stderr)
        return None, EXIT_INTERRUPTED


def _scene(args, needs_time=True, system=False):
    """The command's scene; a scene of several bodies only where ``system`` (``flexdyn run``, ``modes``,
    ``static`` and ``compare``)."""
    from .scene.scene import load_scene
    from .scene.system import SystemScene

    scene = load_scene(args.scene, overrides=args.overrides, needs_time=needs_time)
    if isinstance(scene, SystemScene) and not system:
        raise SceneError(f"a scene of several bodies ([[bodies]], [[joints]]) takes flexdyn run, modes, static and "
                         f"compare (--body) only, for now (not {args.command})", source=scene.source, key="bodies")
    return scene


def _run(args):
    from .analysis.simulate import run

    scene = _scene(args, system=True)
    args.model = _run_model(scene, args.model)
    out = output_folder(args.out or Path("flexdyn-out") / f"{args.scene.stem}-{args.model}")
    progress = False if args.quiet else None
    result, code = _guarded(lambda: run(scene, model=args.model, out=out, vtk=args.vtk or None,
                                        progress=progress), out)
    if result is not None and not args.quiet:
        _report(result)
    elif result is not None:  # --quiet hides the report, never a warning
        for warning in result.summary["warnings"]:
            print(f"flexdyn: warning: {warning}", file=sys.stderr)
    return code


def _run_model(scene, model):
    """The run's path: ``model`` (default beam), or ``"system"`` for a scene of several bodies."""
    from .scene.system import SystemScene

    if not isinstance(scene, SystemScene):
        return model or "beam"
    if model is not None:
        raise SceneError(f"a scene of several bodies names each body's model ([[bodies]] model); drop --model {model}",
                         source=scene.source, key="--model")
    return "system"


def _static(args):
    from .analysis.static import static
    from .io.progress import Counter

    scene = _scene(args, needs_time=False, system=True)  # a static run needs no time span
    args.model = _run_model(scene, args.model)
    out = output_folder(args.out or Path("flexdyn-out") / f"{args.scene.stem}-{args.model}-static")
    counter = Counter(scene.static.steps, "static", "load steps", enabled=False if args.quiet else None)
    result, code = _guarded(lambda: static(scene, model=args.model, out=out,
                                           progress=lambda k, steps: counter.done(f"load {k / steps:.0%}")),
                            out, partial=False)
    if result is not None and not args.quiet:
        s = result.summary
        print(f"ok: static equilibrium in {s['steps']} load steps\n  model {s['model']}, {s['dofs']} dofs, "
              f"{s['wall_s']:.3f} s")
        for name, (u, v, w) in result.probes.items():
            turned = ("" if result.rotations is None else
                      ", rotation [" + ", ".join(f"{x:.6g}" for x in result.rotations[name]) + "] rad")
            print(f"  {name}: u = {u:.6g} m, v = {v:.6g} m, w = {w:.6g} m{turned}")
        print(f"  wrote {out}/")
    return code


def _modes(args):
    from .analysis.modes import modes, parse_omegas

    omegas = None
    if args.omega is not None:
        try:
            omegas = parse_omegas(args.omega)
        except ValueError as exc:
            print(f"flexdyn: --omega: {exc}", file=sys.stderr)
            return EXIT_INPUT
    if args.count < 1:
        print(f"flexdyn: --count: expected a positive integer, got {args.count}", file=sys.stderr)
        return EXIT_INPUT
    scene = _scene(args, needs_time=False, system=True)  # the modes need no time span
    args.model = _run_model(scene, args.model)
    out = output_folder(args.out or Path("flexdyn-out") / f"{args.scene.stem}-{args.model}-modes")
    with executor_for(args.scheduler) as executor:
        result, code = _guarded(lambda: modes(scene, model=args.model, omegas=omegas, count=args.count, out=out,
                                              shapes=args.vtk, chunks=args.chunks, executor=executor,
                                              progress=not args.quiet),  # a line per speed, on stderr
                                out, partial=False)  # the files are written once the sweep ends
    if result is not None and not args.quiet:
        c = result.critical
        wc = c["critical_omega"]
        print(f"model {result.model}, {result.dofs} dofs, {result.omegas.size} speeds from "
              f"{result.omegas[0]:g} to {result.omegas[-1]:g} rad/s, {result.timings['total_s']:.3f} s")
        found = "none in the range" if wc is None else f"{wc:.9g} rad/s (xtol {c['tolerance']:g} rad/s)"
        print(f"  critical speed: {found}")
        if c["flutter"]["first_omega"] is not None:
            print(f"  flutter from {c['flutter']['first_omega']:g} rad/s on the grid "
                  f"(largest growth rate {c['flutter']['max_growth']:.4g} 1/s)")
        print(f"  wrote {out}/")
    return code


def _compare(args):
    from .analysis.compare import compare, headline, parse_models

    try:
        models = parse_models(args.models)
    except ValueError as exc:
        print(f"flexdyn: --models: {exc}", file=sys.stderr)
        return EXIT_INPUT
    scene = _scene(args, system=True)
    out = output_folder(args.out or Path("flexdyn-out") / f"{args.scene.stem}-compare")
    with executor_for(args.scheduler) as executor:
        result, code = _guarded(lambda: compare(scene, out=out, progress=False if args.quiet else None,
                                                executor=executor, models=models, body=args.body), out)
    if result is not None and not args.quiet:
        s = result.summary
        for path in models:
            unused = f"; did not read {', '.join(s[path]['unused'])}" if s[path]["unused"] else ""
            print(f"{path}: {s[path]['status']}, {s[path]['dofs']} dofs, {s[path]['wall_s']:.2f} s{unused}")
        for name, c in s["components"].items():
            if c["rel_peak"] is not None:  # the reference's peak is a response, not round-off
                print(headline(name, c, s["free_from"], models))
        print(f"  wrote {out}/")
    return code


def _study(args):
    from .analysis.study import study

    args.overrides += _study_overrides(args)
    scene = _scene(args)
    out = output_folder(args.out or Path("flexdyn-out") / f"{args.scene.stem}-{args.model}-study")
    with executor_for(args.scheduler) as executor:
        result, code = _guarded(lambda: study(scene, args.model, args.ladder, workers=args.workers, out=out,
                                              progress=False if args.quiet else None, executor=executor), out)
    if result is not None and not args.quiet:
        for series, label in result.reference.items():
            rows = [r for r in result.rows if r["series"] == series]
            print(f"{series}: reference {label}")
            for row, order in zip(rows, [None, *result.orders[series]]):
                shown = f", order {order:.2f}" if order else ""
                error = "reference" if row["error"] is None else f"{row['error']:.3e} m"
                print(f"  {row['level']}: {row['dofs']} dofs, dt {row['dt']:g} s, {row['wall_s']:.3f} s, "
                      f"{row['status']}, error {error}{shown}")
        print(f"  wrote {out}/")
    return code


def _study_overrides(args):
    """The study flags as ``study.KEY=VALUE`` overrides (validated with the scene)."""
    pairs = []
    for key in ("levels", "probe", "component"):
        value = getattr(args, f"study_{key}")
        if value is not None:
            pairs.append(f"study.{key}={value}")
    for key, quote in (("steps", False), ("counts", False), ("elements", True), ("integrators", True)):
        value = getattr(args, f"study_{key}")
        if value is not None:
            entries = [f'"{x.strip()}"' if quote else x.strip() for x in value.split(",")]
            pairs.append(f"study.{key}=[{', '.join(entries)}]")
    if args.reference is not None:
        pairs.append(f'study.reference="{args.reference.resolve().as_posix()}"')
    return pairs


def _stress(args):
    from .analysis.stress import COLUMNS, stress, table_line

    out = output_folder(args.out or Path("flexdyn-out") / "stress")
    if not args.quiet:
        print(table_line({c: c for c in COLUMNS}))

    def report(row):
        if not args.quiet:
            print(table_line(row))
            print(f"    {row['message']}", *(f"\n    warning: {w}" for w in row["warnings"]), sep="")

    with executor_for(args.scheduler) as executor:
        result, code = _guarded(lambda: stress(out, quick=args.quick, cases=args.cases, report=report,
                                               executor=executor), out)
    if result is not None and not args.quiet:
        print(f"wrote {out}/stress.csv")
    return code


def _reduce(args):
    from .analysis.reduce import reduce
    from .models.reduced.store import default_file

    if args.modes is not None:
        args.overrides.append(f"reduced.modes={args.modes}")
    scene = _scene(args)
    out = output_file(args.out or default_file(scene))
    progress = None if args.quiet else (lambda line: print(line, file=sys.stderr, flush=True))
    result, code = _guarded(lambda: reduce(scene, out, progress), out)
    if result is not None and not args.quiet:
        kinds = ", ".join(f"{kind} {n}" for kind, n in result["kinds"].items())
        print(f"wrote {result['file']}: {result['coordinates']} coordinates ({kinds}) from {result['dofs']} dofs, "
              f"{result['wall_s']:.3f} s")
    return code


def _view(args):
    from .io.view import view

    for flag, path in (("--screenshot", args.screenshot), ("--movie", args.movie)):
        if path is not None:
            output_file(path, flag)
    try:
        path = view(args.directory, field=args.field, frame=args.frame, screenshot=args.screenshot,
                    scale=args.scale, warp=not args.undeformed, movie=args.movie)
    except (ImportError, RuntimeError) as exc:
        print(f"flexdyn: {exc}", file=sys.stderr)
        return 1
    if path is not None:
        print(f"wrote {path}")
    return EXIT_OK


def _terminated(signum, frame):
    """SIGTERM (``kill``, a batch system's time limit) ends a command as Ctrl-C does: the outputs so
    far are written, the status is ``interrupted`` and the exit code 130."""
    raise KeyboardInterrupt


def main(argv=None):
    """Entry point of the ``flexdyn`` command; returns the exit code."""
    args = _parser().parse_args(argv)
    previous = signal.signal(signal.SIGTERM, _terminated)
    try:
        return {"run": _run, "compare": _compare, "study": _study, "modes": _modes, "static": _static,
                "view": _view, "stress": _stress, "reduce": _reduce}[args.command](args)
    except SceneError as exc:
        print(f"flexdyn: {exc}", file=sys.stderr)
        return EXIT_INPUT
    finally:
        signal.signal(signal.SIGTERM, previous)


if __name__ == "__main__":
    sys.exit(main())
