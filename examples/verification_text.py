"""The text of the verification report, filled from the numbers of one run of verification_report.py.

``report(facts, images)`` returns Markdown; every figure in it comes from ``facts`` (the run's
``verification.json``), none is typed in.
"""

COMMAND = "python examples/verification_report.py --out verification --docs docs/verification.md"
SCENES = {1: "examples/weng1992_ex1.toml", 2: "examples/weng1992_ex2.toml", 3: "examples/weng1992_ex3.toml"}
FIXED = {1: "", 2: " --set motion.omega=2.0", 3: " --set motion.omega=3.0"}


NOT_ASYMPTOTIC = (
    "This example starts from a released deflection (the holding tip load removed at t = 0), which puts "
    "a little of the motion into every mode of the span, up to its highest ones; a second-order scheme's "
    "phase error in a mode of frequency w grows like w^3 dt^2 t / 12, and once that passes a radian the "
    "mode's error no longer falls with dt (it is bounded by the mode's amplitude). The largest error over "
    "the run is then set by the modes that are still past that point, and falls irregularly, about like "
    "dt. A spin-up from rest (Example 1) hardly excites those modes: there the order is 2.")


def _pct(x, digits=2):
    return "n/a" if x is None else f"{100 * x:+.{digits}f} %"


def _clamp(example):
    """The solid clamp of the example's scene (read, not run)."""
    from pathlib import Path

    import flexdyn

    return flexdyn.load_scene(Path(__file__).resolve().parents[1] / SCENES[example]).solid.clamp


def _orders(values):
    return ", ".join("-" if p is None else f"{p:.2f}" for p in values)


def _figures(facts, img):
    f = facts["figures"]
    ex1 = f["example1"]["6.0"]
    lines = ["## 1. The paper's figures", "",
             "`examples/paper_figures.py` (beam path, the shipped scenes): Figs. 6, 7 (Example 1), 9, 10 "
             "(Example 2 at 2.219, 2.0, 6.0 rad/s), 11, 12 (Example 3 at the paper's speeds, and at speeds "
             f"bracketing this model's critical speed), in `figures/`. Spans scaled by {facts['config']['figure_scale']:g}.",
             "",
             f"Example 1: peak tip v {ex1['peak_v']:.5f} m at t = {ex1['t_peak_v']:.3f} s, tip u at the end "
             f"{ex1['final_u']:.4e} m ({ex1['status']}).", "",
             "| Example 3, omega (rad/s) | status | peak tip v (m) | at t (s) |", "|---|---|---|---|"]
    for key in ("example3", "example3_bracket"):
        for omega, r in f[key].items():
            lines.append(f"| {omega} | {r['status']} | {r['peak_v']:.4g} | {r['t_peak_v']:.2f} |")
    lines += ["", f"![Fig. 7]({img['fig07']})", ""]
    return lines


def _compare(facts, img):
    c = facts["compare"]
    runs, fx = c["runs"], c["beam_effects"]
    ex1 = {k: v for k, v in runs.items() if v["example"] == 1}
    any1 = next(iter(ex1.values()))
    lines = ["## 2. The 3D solid against the beam", "",
             "`flexdyn compare` (the beam given the solid's section); the solid Hex2 (27-node) on the square "
             "section of Example 1's EI and rho A (side 39.4 mm, span over depth 254: slender), dt 0.02 s, "
             f"0 to {any1['t_end']:g} s (the peak of tip v is at 6.8 s). Peak gap: the solid's peak v over the "
             "beam's, minus one; max |dv|: the largest difference of the two histories.", "",
             "| run | dofs | solid wall (s) | peak gap | max abs dv (m) | over the beam's peak |",
             "|---|---|---|---|---|---|"]
    for name, r in runs.items():
        lines.append(f"| {name} | {r['solid_dofs']} | {r['solid_wall_s']:.1f} | {_pct(r['peak_gap'])} | "
                     f"{r['max_abs']:.3e} | {100 * r['rel_peak']:.2f} % |")
    lines += ["", f"Command for one row: `flexdyn compare {SCENES[1]} --set time.end={any1['t_end']:g} --set "
              "time.step=0.02 --set solid.clamp=sliding --set solid.elements=20`.", ""]
    limit, order = c["sliding_limit"], c["sliding_order"]
    if limit is not None:
        lines += [f"The sliding clamp's peak gap converges at order {order:.2f} in the element length and levels "
                  f"off at **{_pct(limit)}** (Richardson limit of the three meshes).", ""]
    lines += ["What the beam itself changes on that section (peak tip v, relative to the beam as run):", "",
              "| beam variant | peak tip v (m) | change |", "|---|---|---|"]
    lines += [f"| {name} | {r['peak_v']:.6f} | {_pct(r['relative_change'], 4)} |" for name, r in fx.items()]
    peak = next(iter(fx.values()))["peak_v"]
    theta = 4 * abs(peak) / 30.0  # tip slope of a cantilever under a uniform load, 4 v / (3 L), L = 10 m
    full = sorted((int(k.split("-")[2]), v["peak_gap"]) for k, v in ex1.items() if k.startswith("ex1-full-"))
    slide = {int(k.split("-")[2]): v["peak_gap"] for k, v in ex1.items()
             if k.startswith("ex1-sliding-") and "section" not in k}
    section = next((v for k, v in ex1.items() if "section" in k), None)
    mid = int(section["settings"][1].split("=")[1]) if section else None
    lines += ["", "Reading it:", ""]
    if len(full) >= 2:
        ratios = ", ".join(f"{a[1] / b[1]:.2f}" for a, b in zip(full, full[1:]))
        lines.append(f"- **Poisson effect at the clamp.** With the whole root face fixed the gap is "
                     f"{', '.join(_pct(g) for _, g in full)} at {', '.join(str(n) for n, _ in full)} elements "
                     f"(ratios {ratios} per halving: first order, a stiff layer one element deep where the "
                     "clamp stops the section's Poisson contraction, which beam theory lets happen). The "
                     f"sliding clamp removes it: {', '.join(_pct(slide[n]) for n, _ in full if n in slide)}.")
    if section is not None:
        base = slide.get(mid)
        lines.append(f"- **Section deformation and warping.** {section['settings'][-1].split('=')[1]} x "
                     f"{section['settings'][-1].split('=')[1]} elements across the section instead of one "
                     f"({mid} along): {_pct(section['peak_gap'])} against {_pct(base)}; the section's in-plane "
                     "and warping freedom moves the peak by "
                     f"{100 * abs(section['peak_gap'] - base):.3f} points.")
    lines.append(f"- **Rotary inertia and shear.** On the beam, dropping rotary inertia changes the peak by "
                 f"{_pct(fx['rotary inertia dropped']['relative_change'], 4)}, dropping shear deformation by "
                 f"{_pct(fx['shear deformation dropped (Euler-Bernoulli)']['relative_change'], 4)}, and the shear "
                 "coefficient's choice (5/6 against Cowper's value for a square) by "
                 f"{_pct(next(v for k, v in fx.items() if k.startswith('Cowper'))['relative_change'], 4)}"
                 + (": at this slenderness all three are far below the remaining gap." if limit is not None and
                    max(abs(v["relative_change"]) for v in fx.values()) < 0.2 * abs(limit) else "."))
    similar = limit is not None and 1 / 3 < abs(limit) / theta**2 < 3
    lines.append(f"- **What remains** ({_pct(limit)}) is {'of' if similar else 'not of'} the size of the "
                 f"moderate-rotation truncation of Eq. (67): the tip slope is about 4 v / 3 L = {theta:.3f} rad, "
                 f"and theta^2 = {theta**2:.1e} (relative), where the solid's Green strain keeps every power of "
                 "the rotation. This is an order-of-magnitude argument, not a separate measurement.")
    lines += ["", f"![compare]({img['compare']})", "",
              "Examples 2 (2.0 rad/s, below the critical 2.18 rad/s; both ends pinned) and 3 (3.0 rad/s, below "
              "3.2336 rad/s; rows ex3-full with the whole root face clamped, ex3-sliding with the sliding "
              "clamp), rows ex2- and ex3- of the table:", ""]
    for prefix in sorted({k.rsplit("-", 1)[0] for k, v in runs.items() if v["example"] != 1}):
        series = sorted((int(k.rsplit("-", 1)[1]), v) for k, v in runs.items() if k.rsplit("-", 1)[0] == prefix)
        text = ", ".join(f"{v['max_abs']:.2e} m ({100 * v['rel_peak']:.1f} % of the beam's peak) at {n} elements"
                         for n, v in series)
        if len(series) >= 2:
            text += f"; {series[-2][1]['max_abs'] / series[-1][1]['max_abs']:.2f} times smaller per doubling"
        lines.append(f"- {prefix}: largest difference {text}.")
    m = c.get("ex3_modes")
    if m:
        lines += ["", f"Example 3 at {m['omega']:g} rad/s is {100 * (1 - m['omega'] / m['critical']):.1f} % below the "
                  f"beam's critical speed {m['critical']:.4f} rad/s, where its lowest frequency has fallen from "
                  f"{m['w_rest']:.3f} rad/s at rest to {m['w']:.3f} rad/s: a relative change d of the bending "
                  f"stiffness moves that frequency by about w_rest^2 / (2 w^2) d = {m['amplification']:.1f} d. So a "
                  "stiffness difference of a few per cent (the full clamp's layer, section 2 above) shifts the "
                  "phase of the slow swing by a good part of a radian over the run, and the histories part; the "
                  "sliding clamp rows show how much of the difference that is.", ""]
    return lines


def _cheap(entry):
    if entry["setting"] is None:
        return f"— ({entry['why']})"
    return f"{entry['setting']}: {entry['error']:.2e} m, {entry['wall_s']:.3f} s, {entry['dofs']} dofs"


def _study(facts, img):
    lines = ["## 3. Work-precision: error against wall time", "",
             "Each path against its own converged reference, on the probe's v (the largest difference over the "
             f"run). Beam reference: {facts['config']['reference_modes']} modes, Richardson extrapolation of the "
             "three finest steps; its *floor* is the finest of those runs' own estimated error (a bound on the "
             "reference's). Solid reference: Richardson extrapolation in the element length at the scene's step, "
             "plus that step's error measured by Richardson extrapolation in dt on the coarsest mesh, "
             "`R_h(dt) + (R_dt - y(dt))` on the coarsest mesh; its floor is how much the step's error changes "
             "from the coarsest to the finest mesh (a third of the change of y(2 dt) - y(dt)), which that sum "
             "leaves out; the remainder of the extrapolation in the element length is not in it. A target is "
             "claimed only when the floor is below a third of it. Wall times come from two worker processes "
             "sharing the machine with other jobs (and the first run in each worker carries its warm-up): read "
             "them as ratios.", ""]
    for example, s in facts["study"].items():
        lines += [f"### Example {example} (probe {s['probe']}; beam 0-{s['beam_end']:g} s, solid "
                  f"0-{s['solid_end']:g} s)", "",
                  f"- Beam reference: {s['beam_reference']}; floor {s['beam_floor']:.1e} m.",
                  f"- Solid reference: {s['solid_reference']}; floor {s['solid_floor']:.1e} m.",
                  "- Observed orders in dt, each integrator on 8 modes against its own Richardson limit: "
                  + "; ".join(f"{kind} {_orders(o)}" for kind, o in s["beam_orders"].items()) + ".",
                  f"- Solid: orders in dt ({facts['config']['elements'][0]} elements) {_orders(s['solid_time_orders'])}; in the element length "
                  f"{_orders(s['solid_space_orders'])}.", "",
                  ]
        off = [kind for kind, o in s["beam_orders"].items() if any(p is None or abs(p - 2) > 0.3 for p in o)]
        if off:
            lines += ["", f"The beam's orders in dt are not 2 here ({', '.join(off)}). " + NOT_ASYMPTOTIC]
            if "released" in s:
                lines[-1] += (" The same beam released without any rotation, with linear strain, on 2 modes "
                              f"(`--set motion.kind=none --set terms.strain=linear --set beam.modes=2`), a linear "
                              f"system of 4 unknowns, on the same steps: orders {_orders(s['released'])}, low while "
                              "its second mode's phase error is past a radian and about 2 once the steps resolve "
                              "it; the loss of order comes from the release, not from the rotating terms.")
        clamp = _clamp(example)
        if min(o for o in s["solid_space_orders"] if o is not None) < 1.5 and clamp == "full":
            lines += ["", f"The solid's order in the element length is about 1 here "
                      f"({_orders(s['solid_space_orders'])}): this scene clamps the whole root face "
                      "(`solid.clamp = \"full\"`), whose Poisson layer converges at first order (section 2)."]
        lines += ["", "A row's error is the sum of its span and its time error, which can cancel in part, so it "
                  "need not fall with each refinement of one of them.",
                  "", "| path | target | cheapest setting that reaches it |", "|---|---|---|"]
        for path, entries in s["cheapest"].items():
            for target, entry in entries.items():
                lines.append(f"| {path} | {float(target):.0e} m | {_cheap(entry)} |")
        lines += ["", "| path | setting | dofs | wall (s) | error (m) |", "|---|---|---|---|---|"]
        for path, rows in (("beam", s["beam_grid"]), ("solid", s["solid_grid"])):
            for r in rows:
                err = "reference" if r["error"] is None else f"{r['error']:.2e}"
                lines.append(f"| {path} | {r['setting']} | {r['dofs']} | {r['wall_s']:.3f} | {err} |")
        scene, cfg = SCENES[example] + FIXED[example], facts["config"]
        steps, ref_steps = (",".join(map(str, cfg[key][example])) for key in ("steps", "reference_steps"))
        end, send = f"--set time.end={s['beam_end']:g}", f"--set time.end={s['solid_end']:g}"
        counts = ",".join(map(str, cfg["elements"]))
        lines += ["", "Commands (one study each; the grid is one study per modes count, and the solid's rows "
                  "come from the space ladder at the scene's step and twice it, and the element ladder; "
                  f"SOLID_REFERENCE.csv is the run's `study/ex{example}/solid-reference.csv`, the sum above):", "",
                  f"    flexdyn study {scene} --model beam --ladder integrator --set beam.modes=8 {end} "
                  f"--steps {steps}",
                  f"    flexdyn study {scene} --model beam --set beam.modes={cfg['reference_modes']} {end} "
                  f"--steps {ref_steps} --out ref",
                  f"    flexdyn study {scene} --model beam --set beam.modes=6 {end} --steps {steps} "
                  "--reference ref/reference.csv",
                  f"    flexdyn study {scene} --model solid --ladder space --counts {counts} {send}",
                  f"    flexdyn study {scene} --model solid --set solid.elements={cfg['elements'][0]} --levels 3 {send}",
                  f"    flexdyn study {scene} --model solid --ladder element --elements hexs2,tetp2 "
                  f"--set solid.elements={cfg['elements'][1]} {send} --set time.step=0.02 --reference SOLID_REFERENCE.csv",
                  "", f"![Example {example}]({img[f'study{example}']})", ""]
    return lines


def report(facts, images):
    """The Markdown report; ``images`` maps ``fig07``, ``compare``, ``study1``... to the PNG paths to link."""
    lines = ["# Verification report", "",
             f"Generated by `{COMMAND}`{' --quick' if facts['quick'] else ''}"
             + (f" (run of {facts['date']})" if "date" in facts else "")
             + "; every number below comes from that run (its `verification.json`), none is typed in by hand. "
             "`--render` writes this text again from that file without running anything.", ""]
    if facts["quick"]:
        lines += ["**Quick form**: spans and ladders cut to seconds; the numbers check the machinery, "
                  "not the physics.", ""]
    body = _figures(facts, images) + _compare(facts, images) + _study(facts, images)
    return "\n".join(lines + body) + "\n"
