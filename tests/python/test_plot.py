"""voxprm.plot (python/voxprm/plot.py): a bench's runs.csv as a matplotlib picture of the size
asked for, the unsolved runs marked in their colour exactly when there are some, and bad input
as one line on stderr with exit status 2 and no picture."""
import csv
import os
import shutil
import struct
import subprocess
import sys

import pytest

from conftest import DATA

matplotlib = pytest.importorskip("matplotlib")
from matplotlib import image  # noqa: E402

from voxprm import plot  # noqa: E402

# The columns voxprm bench writes that the plot reads, among others it ignores.
HEADER = ["problem", "planner", "sampler", "run", "seed", "solved", "time_s", "state_checks",
          "threads", "status", "time_limit_s", "path_file"]


def write_runs(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(HEADER)
        for problem, planner, sampler, threads, solved, time_s, limit in rows:
            w.writerow([problem, planner, sampler, 0, 1, int(solved), time_s, 10, threads,
                        "solved" if solved else "timeout", limit, ""])


def runs(unsolved):
    """Two problems, three configurations (one a family), three runs each; with `unsolved`, the
    last run of OMPL's uniform PRM on Easy times out."""
    rows = []
    for problem, limit in (("Easy", 20), ("cubicles", 5)):
        for planner, sampler, threads, base in (("ompl-prm", "uniform", 1, 0.5),
                                                ("ompl-prm", "voxel", 2, 0.2),
                                                ("voxprm-prm", "voxel:uniform=0.5,band=4", 2, 0.05)):
            for i in range(3):
                solved = not (unsolved and problem == "Easy" and sampler == "uniform" and i == 2)
                rows.append((problem, planner, sampler, threads, solved,
                             base * (i + 1) if solved else limit + 0.01, limit))
    return rows


def png_size(path):
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", data[16:24])


def unsolved_pixels(path):
    """Pixels of the unsolved marks' colour (#d55e00)."""
    rgb = (image.imread(str(path))[:, :, :3] * 255).round()
    target = [0xd5, 0x5e, 0x00]
    return int(((abs(rgb - target) <= 6).all(axis=2)).sum())


def run_module(*args, cwd=None):
    env = dict(os.environ, MPLBACKEND="Agg")
    return subprocess.run([sys.executable, "-m", "voxprm.plot", *map(str, args)], cwd=cwd,
                          env=env, capture_output=True, text=True, timeout=120)


def test_reads_the_runs_grouped_by_problem_and_configuration(tmp_path):
    csv_path = tmp_path / "runs.csv"
    write_runs(csv_path, runs(unsolved=True))
    problems = plot.read_runs(csv_path)
    assert list(problems) == ["Easy", "cubicles"]
    easy = problems["Easy"]
    assert easy["limit"] == 20
    assert list(easy["configs"]) == ["ompl-prm uniform", "ompl-prm voxel",
                                     "voxprm-prm voxel:uniform=0.5,band=4 t2"]
    assert [g["family"] for g in easy["configs"].values()] == ["ompl", "ompl-voxel", "voxprm"]
    uniform = easy["configs"]["ompl-prm uniform"]
    assert uniform["times"] == [0.5, 1.0, 20.01]
    assert uniform["solved"] == [True, True, False]


def test_writes_a_png_of_the_size_asked_for_with_unsolved_runs_marked(tmp_path):
    csv_path = tmp_path / "runs.csv"
    write_runs(csv_path, runs(unsolved=True))
    out = tmp_path / "t.png"
    r = run_module(csv_path, "--out", out, "--size", "900x700")
    assert r.returncode == 0, r.stderr
    assert r.stdout == f"wrote {out}\n"
    assert png_size(out) == (900, 700)
    marked = unsolved_pixels(out)
    assert marked > 30, marked

    # Without unsolved runs, no mark of that colour; the default size is 1100 x 450 a problem.
    write_runs(csv_path, runs(unsolved=False))
    out2 = tmp_path / "all_solved.png"
    r = run_module(csv_path, "--out", out2)
    assert r.returncode == 0, r.stderr
    assert png_size(out2) == (1100, 900)
    assert unsolved_pixels(out2) == 0


def test_writes_svg(tmp_path):
    csv_path = tmp_path / "runs.csv"
    write_runs(csv_path, runs(unsolved=True))
    out = tmp_path / "t.svg"
    assert plot.main([str(csv_path), "--out", str(out), "--title", "bench"]) == 0
    text = out.read_text()
    assert "<svg" in text and 'width="792pt"' in text  # 1100 px at 72 pt an inch / 100 dpi


@pytest.mark.parametrize("content,args,message", [
    (None, [], "voxprm.plot: cannot read '{csv}': No such file or directory"),
    ("", [], "voxprm.plot: '{csv}' is empty"),
    ("problem,planner\nEasy,x\n", [],
     "voxprm.plot: '{csv}' is not a voxprm bench runs.csv: no column sampler, threads, solved, "
     "time_s, time_limit_s"),
    (",".join(HEADER) + "\n", [], "voxprm.plot: '{csv}' has no runs"),
    (",".join(HEADER) + "\nEasy,ompl-prm,uniform,0,1,1,fast,1,1,solved,20,\n", [],
     "voxprm.plot: line 2: time_s 'fast' is not a number"),
    (",".join(HEADER) + "\nEasy,ompl-prm,uniform,0,1,yes,1,1,1,solved,20,\n", [],
     "voxprm.plot: line 2: solved 'yes' is not 0 or 1"),
    (",".join(HEADER) + "\nEasy,ompl-prm\n", [], "voxprm.plot: line 2: 2 fields, the header has 12"),
    ("ok", ["--out", "{tmp}/p.jpg"],
     "voxprm.plot: --out '{tmp}/p.jpg': the name must end in .png, .svg, .pdf"),
    ("ok", ["--size", "big"],
     "voxprm.plot: --size 'big': expected WIDTHxHEIGHT in pixels, e.g. 1100x450"),
    ("ok", ["--size", "10x10"],
     "voxprm.plot: --size '10x10': width and height must be in [200, 20000] pixels"),
    ("ok", ["--out", "{tmp}/nodir/p.png"],
     "voxprm.plot: cannot write '{tmp}/nodir/p.png': No such file or directory"),
    ("ok", ["--colour", "red"], "voxprm.plot: unrecognized arguments: --colour red (see --help)"),
])
def test_bad_input_is_one_line_and_exit_2(tmp_path, content, args, message):
    csv_path = tmp_path / "runs.csv"
    if content == "ok":
        write_runs(csv_path, runs(unsolved=False))
    elif content is not None:
        csv_path.write_text(content)
    args = [a.format(tmp=tmp_path) for a in args]
    r = run_module(csv_path, *args, cwd=tmp_path)
    assert r.returncode == 2, r.stdout + r.stderr
    assert r.stderr == message.format(csv=csv_path, tmp=tmp_path) + "\n"
    assert r.stdout == ""
    assert not list(tmp_path.glob("*.png")) and not list(tmp_path.glob("*.jpg"))


@pytest.mark.skipif(not os.environ.get("VOXPRM_CLI"), reason="VOXPRM_CLI (the voxprm binary) unset")
def test_draws_a_real_bench(tmp_path):
    out_dir = tmp_path / "bench"
    bench = subprocess.run(
        [os.environ["VOXPRM_CLI"], "bench", str(DATA / "Easy.cfg"), "--no-ompl", "--runs", "2",
         "--ours", "uniform", "voxel", "--out-dir", str(out_dir), "-q"],
        capture_output=True, text=True, timeout=600)
    assert bench.returncode == 0, bench.stderr
    out = tmp_path / "easy.png"
    r = run_module(out_dir / "runs.csv", "--out", out)
    assert r.returncode == 0, r.stderr
    assert png_size(out) == (1100, 450)
    groups = plot.read_runs(out_dir / "runs.csv")["Easy"]["configs"]
    assert list(groups) == ["voxprm-portfolio uniform t2", "voxprm-portfolio voxel t2"]
    assert all(len(g["times"]) == 2 for g in groups.values())
    shutil.rmtree(out_dir)
