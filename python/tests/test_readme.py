"""The README's first measurement (section "Python package") is python/examples/
first_measurement.py verbatim, and it runs: here at 4000 steps instead of 20000 on a copy of
the liquid scene made small (N = 200, the box scaled to the same phi = 0.5, lags every 10
steps), in a temporary folder. It prints T and D for both agitation strengths and a finite
Delta with a finite error."""
import contextlib
import io
import math
import os
import re

from conftest import REPO


def readme_block():
    text = open(os.path.join(REPO, "README.md")).read()
    section = text.split("\n## Python package\n", 1)[1].split("\n## ", 1)[0]
    return section.split("```python\n", 1)[1].split("```", 1)[0]


def test_readme_block_is_the_example_file():
    example = open(os.path.join(REPO, "python", "examples", "first_measurement.py")).read()
    assert example.endswith(readme_block())


def small_liquid():
    scene = open(os.path.join(REPO, "studies", "scenes", "liquid.toml")).read()
    for old, new in (("n = 1000\n", "n = 200\n"), ("box = [36.04, 64.50]", "box = [16.12, 28.85]")):
        assert old in scene
        scene = scene.replace(old, new)
    return scene + "\n[displacement]\nevery = 10\n"


def test_first_measurement_block_runs(tmp_path, monkeypatch, binary):
    block = readme_block()
    assert "steps = 20000\n" in block
    block = block.replace("steps = 20000\n", "steps = 4000\n")
    scene_dir = tmp_path / "studies" / "scenes"
    scene_dir.mkdir(parents=True)
    (scene_dir / "liquid.toml").write_text(small_liquid())
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("GRANUDIFF", binary)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(block, "README.md", "exec"), {})
    lines = out.getvalue().splitlines()
    assert len(lines) == 3 and lines[0].startswith("Gamma = 3.0: T = ")
    delta, error = map(float, re.fullmatch(r"Delta = (\S+) \+- (\S+)", lines[2]).groups())
    assert math.isfinite(delta) and math.isfinite(error) and error > 0
    runs = [p for p in tmp_path.glob("liquid-G*-s*.h5") if not p.name.endswith(".checkpoint.h5")]
    assert len(runs) == 4  # and beside each its continuation checkpoint (README "Extending a run")
    assert len(list(tmp_path.glob("liquid-G*-s*.checkpoint.h5"))) == 4
