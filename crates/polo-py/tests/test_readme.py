"""The Python examples of the workspace README run as written, from the workspace root."""

import contextlib
import io
import pathlib
import re

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
README = ROOT / "README.md"


def python_blocks(text):
    return re.findall(r"^```python\n(.*?)^```", text, flags=re.DOTALL | re.MULTILINE)


def test_the_block_finder_reads_fenced_python_only():
    text = "x\n```python\na = 1\n```\n```sh\nls\n```\n```python\nb = 2\nc = 3\n```\n"
    assert python_blocks(text) == ["a = 1\n", "b = 2\nc = 3\n"]


@pytest.mark.parametrize("index", range(len(python_blocks(README.read_text()))))
def test_readme_python_example_runs(index, monkeypatch):
    block = python_blocks(README.read_text())[index]
    monkeypatch.chdir(ROOT)  # the examples name files relative to the workspace root
    out = io.StringIO()
    names = {"__name__": "__readme__"}
    with contextlib.redirect_stdout(out):
        exec(compile(block, f"README.md python block {index}", "exec"), names)
    if "print(" in block:
        assert out.getvalue().strip(), "the example prints nothing"
    # Every evaluation the example makes is a real one: a win rate in [0, 1] over its trials.
    for value in names.values():
        if isinstance(value, dict) and "win_rate" in value:
            assert 0.0 <= value["win_rate"] <= 1.0 and len(value["goals"]) > 0


def test_the_readme_has_a_python_example():
    assert README.is_file()
    assert python_blocks(README.read_text())
