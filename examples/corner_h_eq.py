#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""h_eq around one corner of the curtain wall, for the three strategies.

h_eq is the per-cycle equivalent grinding depth, ΔA / |Δc|: the area a cycle
removes over the distance the wheel centre moved (docs/design.md, the depth
metrics). On a straight edge it is d_c = 0.13 mm; through the four arcs the
wheel leaves the material between A and D and takes the outgoing edge's stock
on DE, while the pivot keeps cutting around the tip.

Run from the source tree, after building (docs/python.md):

    PYTHONPATH=build/python /usr/bin/python3 examples/corner_h_eq.py -o corner_h_eq.png

The PNG is written under a temporary name and renamed into place; a file that
is not this script's own earlier output is never replaced (unless --force).
"""
import argparse
import os
import pathlib
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402 (after the backend is chosen)
import numpy as np  # noqa: E402

import glassgrind  # noqa: E402

#: What the PNG's Software text chunk says, to recognise this script's own output.
MARKER = "glassgrind examples/corner_h_eq.py"
SOURCE_DIR = pathlib.Path(__file__).resolve().parents[1]
#: The points of the four-arc transition, in path order.
POINT_NAMES = "ABCDE"
#: Line colour and style per strategy (the lines overlap where h_eq is 0).
STYLES = {"four-arc": ("tab:blue", "-"), "pivot": ("tab:orange", "--"), "extend": ("tab:green", "-.")}


def is_own_output(path):
    """Whether path is a PNG this script wrote (its Software text chunk)."""
    try:
        from PIL import Image

        with Image.open(path) as image:
            return image.format == "PNG" and image.text.get("Software") == MARKER
    except Exception:  # not an image, unreadable: not ours
        return False


def s_at_move_start(samples, move):
    """Path length (mm) at the first cycle of a move (within one cycle's step)."""
    k = int(np.argmax(samples["move"] >= move))
    return float(samples["s_mm"][k])


def plot(sim, corner_id, margin_mm):
    """The figure: h_eq against the path length from A, one line per strategy."""
    report = sim.report
    fig, ax = plt.subplots(figsize=(11, 6), dpi=110)
    marks = {}
    phi_deg = None
    for name in sim.strategies:
        samples = sim.samples(name)
        corner = report["runs"][name]["corners"][str(corner_id)]  # keyed by the 1-based number
        phi_deg = corner["phi_deg"]
        s_a = s_at_move_start(samples, corner["first_move"])
        s_end = s_at_move_start(samples, corner["last_move"] + 1)
        x = samples["s_mm"] - s_a
        window = (x >= -margin_mm) & (x <= s_end - s_a + margin_mm)
        cycle_time_s = report["runs"][name]["summary"]["cycle_time_s"]
        colour, style = STYLES.get(name, (None, "-"))
        ax.plot(x[window], samples["h_eq_mm"][window], color=colour, linestyle=style, linewidth=1.8,
                label=f"{name} (cycle time {cycle_time_s:.1f} s)")
        if name == "four-arc":
            # A-D start the four arcs AB, BC, CD, DE; E is where DE ends
            moves = list(range(corner["first_move"], corner["first_move"] + 4)) + [corner["last_move"] + 1]
            marks = {p: s_at_move_start(samples, m) - s_a for p, m in zip(POINT_NAMES, moves)}
    depth_mm = report["runs"][sim.strategies[0]]["path"]["params"]["process"]["depth_mm"]
    ax.axhline(depth_mm, color="grey", linestyle=":", linewidth=1.2, label=f"d_c = {depth_mm} mm (straight edge)")
    top = ax.get_ylim()[1]
    for p, x in marks.items():
        ax.axvline(x, color="tab:blue", linestyle="--", linewidth=0.8, alpha=0.6)
        ax.text(x, top, f" {p}", color="tab:blue", fontsize=12, fontweight="bold", va="top", ha="left")
    ax.set_xlabel("path length of the wheel centre from A (mm)", fontsize=12)
    ax.set_ylabel("h_eq = ΔA / |Δc| per cycle (mm)", fontsize=12)
    ax.set_title(f"{report['scenario']}: corner {corner_id} (φ = {phi_deg:.1f}°), equivalent grinding depth per "
                 f"cycle\nA–E: the four-arc points (dashed)", fontsize=13)
    ax.tick_params(labelsize=11)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=11, loc="center right")
    fig.tight_layout()
    return fig


def write_png(fig, out):
    """Saves fig to out through a temporary name in the same folder and a rename."""
    fd, tmp = tempfile.mkstemp(prefix=f".{out.name}.", suffix=".tmp", dir=out.parent)
    try:
        # mkstemp makes it 0600: give it the mode a new file gets under the umask
        umask = os.umask(0)
        os.umask(umask)
        os.fchmod(fd, 0o666 & ~umask)
        with os.fdopen(fd, "wb") as f:
            fig.savefig(f, format="png", metadata={"Software": MARKER})
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, out)
    except BaseException:
        os.unlink(tmp)
        raise


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("-o", "--output", type=pathlib.Path, default=pathlib.Path("corner_h_eq.png"),
                        help="the PNG to write (default: corner_h_eq.png)")
    parser.add_argument("--scenario", type=pathlib.Path,
                        default=SOURCE_DIR / "scenarios" / "curtain-wall" / "scenario.toml",
                        help="the scenario to simulate (default: the paper's curtain wall)")
    parser.add_argument("--corner", type=int, default=1, help="the corner's number, 1-based (default: 1)")
    parser.add_argument("--margin-mm", type=float, default=40.0,
                        help="path length shown before A and after the transition's end (mm, default 40)")
    parser.add_argument("--force", action="store_true",
                        help="replace the output even if it is not this script's earlier PNG")
    args = parser.parse_args(argv)
    # through a link, the link's target is replaced (as the command's outputs do)
    out = args.output.resolve() if args.output.is_symlink() else args.output
    if out.is_dir() or (os.path.lexists(out) and not out.is_file()):
        parser.exit(1, f"{out}: not a file: refusing to replace it\n")
    if out.exists() and not args.force and not is_own_output(out):
        parser.exit(1, f"{out}: exists and is not a PNG this script wrote: refusing to replace it (--force does)\n")
    if not args.margin_mm > 0:
        parser.exit(2, f"--margin-mm must be > 0, got {args.margin_mm}\n")
    try:
        sim = glassgrind.simulate(args.scenario)
        corners = sim.report["runs"][sim.strategies[0]]["corners"]  # keyed by the 1-based number
        if str(args.corner) not in corners:
            parser.exit(1, f"{args.scenario}: the part has no corner {args.corner}\n")
        if corners[str(args.corner)]["first_move"] < 0:
            parser.exit(1, f"{args.scenario}: corner {args.corner} is concave: it has no transition to plot\n")
        fig = plot(sim, args.corner, args.margin_mm)
    except glassgrind.Error as e:
        parser.exit(1, f"{e}\n")
    write_png(fig, out)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
