"""Draws a `voxprm bench` runs.csv as a picture for papers and READMEs (matplotlib): per problem,
the time to solve of each configuration as box plots on a log axis (box: quartiles and median,
whiskers: min and max over all runs, as summary.md's), the unsolved runs marked at the time limit,
OMPL's rows beside voxprm's and coloured by family.

    python3 -m voxprm.plot OUT_DIR/runs.csv --out time_to_solve.png [--size 1100x900]

Needs only the standard library and matplotlib (Debian: python3-matplotlib), so it also runs as
a plain script from the source tree: python3 python/voxprm/plot.py runs.csv --out plot.svg.
Bad input (no such file, a CSV without bench's columns, an unknown picture format) prints one line
and exits with status 2.
"""
import argparse
import csv
import math
import os
import sys

# A colour per family, the same as report.html's (Okabe-Ito).
FAMILIES = (
    ("ompl", "OMPL (OMPL's own sampling)", "#0072b2"),
    ("ompl-voxel", "OMPL's PRM with voxprm's voxel sampler", "#cc79a7"),
    ("voxprm", "voxprm's planners", "#e69f00"),
)
UNSOLVED = "#d55e00"
COLUMNS = ("problem", "planner", "sampler", "threads", "solved", "time_s", "time_limit_s")
FORMATS = (".png", ".svg", ".pdf")


class BadInput(Exception):
    """Input the plot cannot be drawn from: its message is the one line printed."""


def family(planner, sampler):
    if not planner.startswith("ompl-"):
        return "voxprm"
    return "ompl-voxel" if sampler == "voxel" else "ompl"


def label(planner, sampler, threads):
    """The configuration's name, as summary.md and report.html write it."""
    return f"{planner} {sampler}" + ("" if planner.startswith("ompl-") else f" t{threads}")


def number(text, column, line):
    try:
        value = float(text)
    except ValueError:
        raise BadInput(f"line {line}: {column} '{text}' is not a number") from None
    if math.isnan(value) or value < 0:
        raise BadInput(f"line {line}: {column} '{text}' is not a number >= 0")
    return value


def read_runs(path):
    """The runs of runs.csv, grouped: {problem: {"limit": s, "configs": {label: group}}} in the
    order of first appearance, each group {"family", "times": [s], "solved": [bool]}."""
    try:
        with open(path, newline="", encoding="utf-8") as f:
            rows = list(csv.reader(f))
    except OSError as e:
        raise BadInput(f"cannot read '{path}': {e.strerror}") from None
    except (UnicodeDecodeError, csv.Error) as e:
        raise BadInput(f"'{path}' is not a CSV file: {e}") from None
    if not rows:
        raise BadInput(f"'{path}' is empty")
    header = rows[0]
    missing = [c for c in COLUMNS if c not in header]
    if missing:
        raise BadInput(f"'{path}' is not a voxprm bench runs.csv: no column {', '.join(missing)}")
    at = {c: header.index(c) for c in COLUMNS}
    problems = {}
    for line, row in enumerate(rows[1:], start=2):
        if not row:
            continue
        if len(row) != len(header):
            raise BadInput(f"line {line}: {len(row)} fields, the header has {len(header)}")
        get = {c: row[i] for c, i in at.items()}
        if get["solved"] not in ("0", "1"):
            raise BadInput(f"line {line}: solved '{get['solved']}' is not 0 or 1")
        pb = problems.setdefault(get["problem"], {"limit": 0.0, "configs": {}})
        pb["limit"] = max(pb["limit"], number(get["time_limit_s"], "time_limit_s", line))
        name = label(get["planner"], get["sampler"], get["threads"])
        group = pb["configs"].setdefault(
            name, {"family": family(get["planner"], get["sampler"]), "times": [], "solved": []})
        group["times"].append(number(get["time_s"], "time_s", line))
        group["solved"].append(get["solved"] == "1")
    if not problems:
        raise BadInput(f"'{path}' has no runs")
    return problems


def parse_size(text):
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise BadInput(f"--size '{text}': expected WIDTHxHEIGHT in pixels, e.g. 1100x450") from None
    if not (200 <= w <= 20000 and 200 <= h <= 20000):
        raise BadInput(f"--size '{text}': width and height must be in [200, 20000] pixels")
    return w, h


def draw(problems, out, size, title):
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from matplotlib.lines import Line2D
        from matplotlib.patches import Patch
        from matplotlib.ticker import FuncFormatter
    except ImportError:
        raise BadInput("matplotlib not found (Debian: apt-get install python3-matplotlib)") from None

    dpi = 100
    fig, axes = plt.subplots(len(problems), 1, figsize=(size[0] / dpi, size[1] / dpi), dpi=dpi,
                             squeeze=False, layout="constrained")
    colours = {key: colour for key, _, colour in FAMILIES}
    families_seen = set()
    any_unsolved = False
    for ax, (name, pb) in zip(axes[:, 0], problems.items()):
        labels = list(pb["configs"])
        groups = [pb["configs"][k] for k in labels]
        positions = list(range(1, len(groups) + 1))
        # whis=(0, 100): whiskers at the min and max, nothing drawn as an outlier.
        boxes = ax.boxplot([g["times"] for g in groups], positions=positions, whis=(0, 100),
                           widths=0.6, patch_artist=True, medianprops={"color": "black"})
        for box, g in zip(boxes["boxes"], groups):
            box.set_facecolor(colours[g["family"]])
            box.set_alpha(0.75)
            families_seen.add(g["family"])
        ax.axhline(pb["limit"], color="#555555", linestyle="--", linewidth=1)
        for x, g in zip(positions, groups):
            unsolved = g["solved"].count(False)
            if unsolved:
                any_unsolved = True
                ax.plot(x, pb["limit"], marker="x", markersize=10, markeredgewidth=2.5,
                        color=UNSOLVED, linestyle="none")
                ax.annotate(f"{unsolved}/{len(g['solved'])}", (x, pb["limit"]),
                            textcoords="offset points", xytext=(8, 4), color=UNSOLVED, fontsize=9)
        ax.set_yscale("log")
        # Room above the limit for its marks and counts, below the fastest run for its whisker.
        fastest = min(min(g["times"]) for g in groups)
        ax.set_ylim(max(fastest, 1e-6) / 1.5, max(pb["limit"], fastest) * 2.5)
        ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))  # 0.1, not 10^-1
        ax.set_xticks(positions)
        ax.set_xticklabels(labels, rotation=30, ha="right")
        ax.set_title(f"{name}: time to solve (time limit {pb['limit']:g} s)")
        ax.set_ylabel("time to solve (s, log scale)")
        ax.grid(axis="y", which="both", alpha=0.3)
    axes[-1, 0].set_xlabel("configuration (planner, sampler, threads)")
    handles = [Patch(facecolor=colour, alpha=0.75, label=text)
               for key, text, colour in FAMILIES if key in families_seen]
    handles.append(Line2D([], [], color="#555555", linestyle="--", label="time limit"))
    if any_unsolved:
        handles.append(Line2D([], [], color=UNSOLVED, marker="x", markeredgewidth=2.5,
                              linestyle="none", label="unsolved runs (unsolved/runs), at the limit"))
    # Above the first plot, clear of every box.
    axes[0, 0].legend(handles=handles, loc="lower center", bbox_to_anchor=(0.5, 1.1),
                      ncol=min(3, len(handles)), fontsize=10, frameon=False)
    if title:
        fig.suptitle(title)
    try:
        fig.savefig(out, dpi=dpi)
    except OSError as e:
        raise BadInput(f"cannot write '{out}': {e.strerror}") from None
    finally:
        plt.close(fig)


class _Parser(argparse.ArgumentParser):
    """argparse's errors as one line and status 2, as the other bad input."""

    def error(self, message):
        print(f"voxprm.plot: {message} (see --help)", file=sys.stderr)
        sys.exit(2)


def main(argv=None):
    parser = _Parser(
        prog="python3 -m voxprm.plot",
        description="Draw a voxprm bench runs.csv: time to solve per problem and configuration.")
    parser.add_argument("runs_csv", help="runs.csv written by voxprm bench")
    parser.add_argument("--out", default="time_to_solve.png",
                        help="picture to write: .png, .svg or .pdf (default: %(default)s)")
    parser.add_argument("--size", default=None,
                        help="WIDTHxHEIGHT in pixels (default: 1100 wide, 450 a problem)")
    parser.add_argument("--title", default="", help="a title above the plots")
    args = parser.parse_args(argv)
    try:
        if os.path.splitext(args.out)[1].lower() not in FORMATS:
            raise BadInput(f"--out '{args.out}': the name must end in {', '.join(FORMATS)}")
        problems = read_runs(args.runs_csv)
        size = parse_size(args.size) if args.size else (1100, 450 * len(problems))
        draw(problems, args.out, size, args.title)
    except BadInput as e:
        print(f"voxprm.plot: {e}", file=sys.stderr)
        return 2
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
