"""The README's first measurement (section "Python package") runs as printed, at 2000 steps
instead of its 20000, in a temporary folder: it prints T and D for both agitation strengths and
a finite Delta with a finite error."""
import contextlib
import io
import math
import os
import re

from conftest import REPO


def test_first_measurement_block_runs(tmp_path, monkeypatch, binary):
    text = open(os.path.join(REPO, "README.md")).read()
    section = text.split("\n## Python package\n", 1)[1].split("\n## ", 1)[0]
    block = section.split("```python\n", 1)[1].split("```", 1)[0]
    assert "steps = 20000\n" in block
    block = block.replace("steps = 20000\n", "steps = 2000\n")
    scene_dir = tmp_path / "studies" / "scenes"
    scene_dir.mkdir(parents=True)
    (scene_dir / "liquid.toml").write_text(
        open(os.path.join(REPO, "studies", "scenes", "liquid.toml")).read())
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("GRANUDIFF", binary)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(block, "README.md", "exec"), {})
    lines = out.getvalue().splitlines()
    assert len(lines) == 3 and lines[0].startswith("Gamma = 3.0: T = ")
    delta, error = map(float, re.fullmatch(r"Delta = (\S+) \+- (\S+)", lines[2]).groups())
    assert math.isfinite(delta) and math.isfinite(error) and error > 0
    assert len(list(tmp_path.glob("liquid-G*-s*.h5"))) == 4
