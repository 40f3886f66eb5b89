"""The package's type information: the native module's stub matches the built module, the package
passes `mypy --strict`, and a user's type checker sees the annotations (accepting typed use and
rejecting wrong arguments)."""

import pathlib
import re
import subprocess
import sys

import fishpolo

HERE = pathlib.Path(__file__).parent
PACKAGE_ROOT = HERE.parent
SHIPPED = PACKAGE_ROOT.parent / "strategies" / "policies" / "default-blocker.bin"


def mypy(*args):
    """Runs mypy with the package's configuration (pyproject.toml); returns (exit code, output)."""
    run = subprocess.run(
        [sys.executable, "-m", "mypy", "--config-file", str(PACKAGE_ROOT / "pyproject.toml"), "--no-incremental", *args],
        capture_output=True,
        text=True,
        cwd=PACKAGE_ROOT,
    )
    return run.returncode, run.stdout + run.stderr


def test_the_native_stub_matches_the_built_module():
    run = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "fishpolo._core"], capture_output=True, text=True, cwd=HERE
    )
    assert run.returncode == 0, run.stdout + run.stderr


def test_the_installed_package_is_typed():
    installed = pathlib.Path(fishpolo.__file__).parent
    assert (installed / "py.typed").is_file()
    assert (installed / "_core.pyi").is_file()


def test_the_package_passes_strict_mypy():
    code, out = mypy("python/fishpolo")
    assert code == 0, out


def test_typed_use_passes_and_runs():
    code, out = mypy(str(HERE / "typing" / "uses_the_api.py"))
    assert code == 0, out
    sys.path.insert(0, str(HERE / "typing"))
    try:
        import uses_the_api as use
    finally:
        sys.path.pop(0)
    steps, total = use.play_one_trial(3)
    assert 1 <= steps <= 50 and isinstance(total, float)
    assert use.vector_step(3).shape == (3,)
    assert use.teams() == ["blocker"]
    assert -1.0 <= use.compare_blockers(str(SHIPPED), 4) <= 1.0


def test_wrong_arguments_are_type_errors():
    source = HERE / "typing" / "misuses_the_api.py"
    expected = {
        number: marker.group(1)
        for number, line in enumerate(source.read_text().splitlines(), start=1)
        if (marker := re.search(r"# error: ([a-z-]+)$", line))
    }
    code, out = mypy(str(source))
    assert code == 1, out
    reported = {
        int(m.group(1)): m.group(2)
        for m in re.finditer(rf"{re.escape(source.name)}:(\d+): error: .*\[([a-z-]+)\]", out)
    }
    assert reported == expected, out
