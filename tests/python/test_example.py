"""The README's example (python/examples/plan_and_plot.py) runs and writes a PNG."""
import os
import subprocess
import sys

from conftest import DATA, REPO


def test_plan_and_plot_example_writes_a_png(tmp_path):
    out = tmp_path / "easy.png"
    env = dict(os.environ, MPLBACKEND="Agg", MPLCONFIGDIR=str(tmp_path / "mpl"))
    run = subprocess.run(
        [sys.executable, str(REPO / "python" / "examples" / "plan_and_plot.py"),
         str(DATA / "Easy.cfg"), str(out)],
        env=env, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    assert "Easy: solved" in run.stdout and "valid at 10x finer resolution: True" in run.stdout
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert out.stat().st_size > 10_000


def test_readme_python_example_runs(tmp_path):
    readme = (REPO / "README.md").read_text()
    section = readme[readme.index("## Python\n"):]
    code = section[section.index("```python\n") + 10:]
    code = code[:code.index("```")]
    (tmp_path / "data").symlink_to(REPO / "data")  # the example's relative cfg path
    env = dict(os.environ, MPLBACKEND="Agg", MPLCONFIGDIR=str(tmp_path / "mpl"))
    run = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env,
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    assert run.stdout.startswith("solved (") and run.stdout.endswith("\nTrue\n")
    assert (tmp_path / "easy.png").read_bytes()[:4] == b"\x89PNG"
