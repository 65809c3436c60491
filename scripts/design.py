"""The "design over a box" part of the demo (scripts/demo.sh writes OUTDIR/design_*.json with
posicast design --front 17 --json): each family's trade-off of duration against the worst residual
over the box (its Pareto front), the candidate each family chose, and the report's section. Reads
only what the posicast CLI wrote."""
import html
import json
import os

from outdir import parameters_text

RUNS = {"crane": "design_crane.json", "crane_compensated": "design_crane_compensated.json",
        "printer": "design_printer.json"}


def _load(outdir, run):
    path = os.path.join(outdir, RUNS[run])
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)


def _styles(plt, families):
    """One colour per family (tab20, in the CLI's order); UM and SNA families dashed."""
    colors = plt.get_cmap("tab20").colors
    return {n: dict(color=colors[i % len(colors)], ls="--" if n.startswith(("um_", "sna_")) else "-")
            for i, n in enumerate(families)}


def _front_panel(ax, j, styles, scale=1.0):
    """Each family's front (line), its chosen candidate (circle: feasible filled), the overall
    choice (star), the vtol line. scale: the duration's unit (1000: ms)."""
    for c in j["candidates"]:
        st = styles[c["type"]]
        pts = sorted(c.get("front", []), key=lambda p: p["duration"])
        if pts:
            ax.plot([p["duration"] * scale for p in pts], [max(p["worst_residual"], 1e-4) for p in pts],
                    lw=1.2, marker=".", ms=3, **st)
        ax.plot(c["duration"] * scale, c["worst_residual"], "o", ms=6, color=st["color"],
                mfc=st["color"] if c["feasible"] else "white", mew=1.3)
    ax.plot(j["duration"] * scale, j["worst_residual"], "*", ms=16, color="k", mfc="gold", zorder=5)
    ax.axhline(j["vtol"], color="0.3", lw=1.0, ls=":")
    ax.text(0.99, j["vtol"] * 1.06, f"vtol {j['vtol']:g}", transform=ax.get_yaxis_transform(), ha="right",
            va="bottom", fontsize=8, color="0.3")
    ax.set_yscale("log")
    ax.grid(True, which="both", alpha=0.3)


def _legend(fig, plt, styles, ncol):
    """One legend for the figure: the families, then what the markers mean."""
    h = [plt.Line2D([], [], lw=1.4, **st, label=n) for n, st in styles.items()]
    h += [plt.Line2D([], [], ls="none", marker="o", color="0.3", label="family's choice: meets vtol"),
          plt.Line2D([], [], ls="none", marker="o", color="0.3", mfc="white", label="family's choice: does not"),
          plt.Line2D([], [], ls="none", marker="*", ms=12, color="k", mfc="gold", label="chosen")]
    fig.legend(handles=h, loc="lower center", ncol=ncol, fontsize=8, frameon=False)


def _box_text(j):
    lr = j.get("length_range")
    where = (f"cable {lr[0]:g}–{lr[1]:g} m" if lr else f"{j['freq_range'][0]:g}–{j['freq_range'][1]:g} Hz")
    z = j["zeta_range"]
    where += f", ζ {z[0]:g}" + (f"–{z[1]:g}" if z[1] != z[0] else "")
    d = j["deadzone_range"]
    if d[1] > 0:
        where += f", dead-zone {d[0]:g}–{d[1]:g} of a {j['H']:g} step"
    if j.get("rate_limit"):
        where += f", rate limit {j['rate_limit']:g}/s"
    return where


def figures(outdir, plt):
    """[(name, figure)]: design_pareto (the crane box, without and with compensation) and
    design_printer (a printer axis: the front, and each family's duration against its smoothing)."""
    out = []
    plain, comp = _load(outdir, "crane"), _load(outdir, "crane_compensated")
    if plain and comp:
        styles = _styles(plt, [c["type"] for c in plain["candidates"]])
        fig, axes = plt.subplots(1, 2, figsize=(12, 7), sharey=True)
        for ax, j, title in zip(axes, (plain, comp), ("(a) no inverse dead-zone", "(b) --compensate: d_m chosen with each design")):
            _front_panel(ax, j, styles)
            ax.set_title(title, fontsize=10)
            ax.set_xlabel("shaper duration (s)")
        axes[0].set_ylabel("worst |R|/H over the box, through the drive (normalized)")
        axes[0].set_ylim(top=1.2)
        fig.suptitle("Design over a box — the paper's crane: " + _box_text(comp))
        _legend(fig, plt, styles, 7)
        fig.tight_layout(rect=(0, 0.12, 1, 1))
        out.append(("design_pareto", fig, {"box": _box_text(comp), "vtol": f"{comp['vtol']:g}"}))
    pr = _load(outdir, "printer")
    if pr:
        styles = _styles(plt, [c["type"] for c in pr["candidates"]])
        fig, (a, b) = plt.subplots(1, 2, figsize=(12, 7))
        _front_panel(a, pr, styles, scale=1000.0)
        a.set_ylim(top=1.2)
        a.set_xlabel("shaper duration (ms)")
        a.set_ylabel("worst V over the box (normalized)")
        a.set_title("(a) duration against the worst vibration", fontsize=10)
        for c in pr["candidates"]:
            st = styles[c["type"]]
            b.plot(c["duration"] * 1000, c["smoothing"], "o", ms=7, color=st["color"],
                   mfc=st["color"] if c["feasible"] else "white", mew=1.3)
            b.annotate(c["type"], (c["duration"] * 1000, c["smoothing"]), (4, 3), textcoords="offset points",
                       fontsize=7, color=st["color"])
        b.plot(pr["duration"] * 1000, pr["smoothing"], "*", ms=16, color="k", mfc="gold", zorder=5)
        b.set_xlabel("shaper duration (ms)")
        b.set_ylabel(f"Klipper smoothing at accel {pr.get('accel', 5000):g}, scv {pr.get('scv', 5):g} (mm)")
        b.set_title("(b) each family's choice: duration against smoothing", fontsize=10)
        b.grid(True, alpha=0.3)
        fig.suptitle("Design over a box — a printer axis: " + _box_text(pr))
        _legend(fig, plt, styles, 7)
        fig.tight_layout(rect=(0, 0.12, 1, 1))
        out.append(("design_printer", fig, {"box": _box_text(pr), "vtol": f"{pr['vtol']:g}"}))
    return out


def _num(v, f="{:.4f}"):
    return "—" if v is None else f.format(v)


def _table(j):
    rows = []
    for i, c in enumerate(j["candidates"]):
        chosen = c["type"] == j["type"] and c["duration"] == j["duration"]
        rows.append("<tr>" + "".join([
            f"<td>{'<b>' if chosen else ''}{html.escape(c['type'])}{' (chosen)</b>' if chosen else ''}</td>",
            f"<td class=n>{c['design_freq']:.4f}</td><td class=n>{c['duration']:.3f}</td>",
            f"<td class=n>{c['d_m']:.4f}</td><td class=n>{c['worst_vibration']:.4f}</td>",
            f"<td class=n>{c['worst_residual']:.4f}</td><td class=n>{_num(c.get('worst_residual_bound'))}</td>",
            f"<td>{'yes' if c['feasible'] else 'no'}</td><td>{'yes' if c['certified'] else 'no'}</td>"]) + "</tr>")
    return ("<table><tr><th>family</th><th>design freq, Hz</th><th>duration, s</th><th>d<sub>m</sub></th>"
            "<th>worst V</th><th>worst |R|/H</th><th>verified ≤</th><th>meets vtol</th>"
            "<th>certified (bound ≤ vtol)</th></tr>"
            + "".join(rows) + "</table>")


def _img(outdir, name, caption):
    if not os.path.exists(os.path.join(outdir, name + ".png")):
        return ""
    return (f"<figure><img src='{name}.png' alt='{html.escape(name)}'><div class=small><a href='{name}.svg'>SVG</a>"
            f"</div><figcaption>{caption}{parameters_text(outdir, name)}</figcaption></figure>")


def _least_smoothing(pr, feasible):
    """"; the least smoothing among them is …", or "" when none meets vtol."""
    if not feasible:
        return ""
    m = min(feasible, key=lambda c: c["smoothing"])
    same = "chooses the same" if m["type"] == pr["type"] else "chooses it"
    return (f"; the least smoothing among them is {html.escape(m['type'])}'s ({m['smoothing']:.3f} mm, "
            f"{1000 * m['duration']:.2f} ms: <code>--objective smoothing</code> {same})")


def section_html(outdir):
    """The report's "Design over a box" section, or "" when the demo did not run it."""
    plain, comp, pr = (_load(outdir, r) for r in ("crane", "crane_compensated", "printer"))
    if not (plain and comp):
        return ""
    feas = [c for c in comp["candidates"] if c["feasible"]]
    um = [c for c in comp["candidates"] if c["type"].startswith(("um_", "sna_"))]
    um_best = min(um, key=lambda c: c["worst_residual"]) if um else None
    before = {c["type"]: c for c in plain["candidates"]}[comp["type"]]
    parts = [
        "<h2>Design over a box</h2>",
        "<p>What is uncertain, all at once: a box of natural frequencies (here cable lengths), damping ratios and "
        "dead-zone widths, through a drive with its fixed blocks (here the paper's 0.4 m/s² acceleration limit). "
        "<code>posicast design</code> gives each shaper family its shortest design whose worst over the whole box "
        "— the worst V of the shaper and the worst |R|/H of the drive's exact output — meets vtol, the inverse "
        "dead-zone d<sub>m</sub> chosen jointly with <code>--compensate</code>; the worst |R|/H comes with a verified "
        "upper bound (docs/theory.md, \"Design over a box\"). The box: " + html.escape(_box_text(comp)) + ", vtol "
        f"{comp['vtol']:g}. With <code>--compensate</code>:</p>",
        _table(comp),
        _img(outdir, "design_pareto",
             "Each family's front: the worst |R|/H over the box against the shaper's duration for 17 design "
             "frequencies (the design's scan range, log-spaced); circles each family's choice (filled: meets vtol), "
             "the star the chosen shaper; SI and UM-SI (banded: one design) only a circle. (a) without an inverse "
             "dead-zone, (b) with d<sub>m</sub> chosen for each design."),
        f"<p>Without the inverse no family meets vtol {plain['vtol']:g} through the rate limit "
        f"(the lowest worst is {html.escape(plain['type'])}'s {plain['worst_residual']:.3f}); with it "
        + ", ".join(f"{html.escape(c['type'])} ({c['duration']:.2f} s)" for c in feas)
        + f" do, and {html.escape(comp['type'])} is the shortest"
        + f" (without the inverse its worst was {before['worst_residual']:.3f} at {before['duration']:.2f} s; with "
        f"d<sub>m</sub> = {comp['d_m']:.4f}, {comp['worst_residual']:.3f}, verified ≤ {comp['worst_residual_bound']:.3f})"
        + ". The unity-magnitude and negative-impulse families stay far above vtol"
        + (f" (at best {html.escape(um_best['type'])}, {um_best['worst_residual']:.3f})" if um_best else "")
        + " although they are short"
        + (", and the inverse does not help the UM families (d<sub>m</sub> = 0 chosen for each)"
           if all(c["d_m"] == 0 for c in um if c["type"].startswith("um_")) else "")
        + ": their staircase returns to 0 between its levels (UM-ZV: H, 0, H), which a dead-zone only scales "
        "(H − d, 0, H − d: the shaper still cancels) but a rate limit turns into ramps that no longer cancel.</p>"]
    if pr:
        feas_p = [c for c in pr["candidates"] if c["feasible"]]
        parts += [
            "<p>A printer axis (" + html.escape(_box_text(pr)) + ", Klipper's damping range, no drive blocks: "
            f"<code>posicast design --freq-range … --zeta-range … --printer</code>): {len(feas_p)} of "
            f"{len(pr['candidates'])} families meet vtol {pr['vtol']:g}; the shortest is "
            f"{html.escape(pr['type'])} ({1000 * pr['duration']:.2f} ms, smoothing {pr['smoothing']:.3f} mm, "
            f"max_accel {pr['max_accel']:.0f} mm/s²)"
            + _least_smoothing(pr, feas_p) + ".</p>",
            _img(outdir, "design_printer",
                 "(a) The same fronts for the printer box (worst V: no drive blocks). (b) Each family's choice, "
                 "its duration against Klipper's smoothing at the printer's accel and square-corner velocity: "
                 "smoothing follows the duration, so the two objectives mostly agree; negative impulses shorten "
                 "a shaper more than they lower its smoothing.")]
    return "".join(parts)
