"""`cmake --install` puts an importable package into the interpreter's site/dist-packages under
the prefix (UCHOSMA_PYTHON_INSTALL_DIR): a fresh interpreter, with only that folder on its path,
imports it from there and runs it."""
import os
import pathlib
import subprocess
import sys


def test_the_installed_package_imports_from_the_prefix(tmp_path):
    for name in ["CMAKE_COMMAND", "UCHOSMA_BUILD_DIR", "UCHOSMA_PYTHON_INSTALL_DIR"]:
        assert os.environ.get(name), name + " is not set (ctest sets it)"
    prefix = tmp_path / "prefix"
    subprocess.run([os.environ["CMAKE_COMMAND"], "--install", os.environ["UCHOSMA_BUILD_DIR"], "--prefix",
                    str(prefix)], check=True, capture_output=True)
    site = prefix / os.environ["UCHOSMA_PYTHON_INSTALL_DIR"]
    problem = pathlib.Path(os.environ["UCHOSMA_SOURCE_DIR"]) / "problems" / "robot_arm.toml"
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(site)
    done = subprocess.run(
        [sys.executable, "-c",
         "import uchosma, sys; print(uchosma.__file__); print(uchosma.check_conditions(sys.argv[1])['verdict'])",
         str(problem)],
        env=env, cwd=tmp_path, capture_output=True, text=True, check=True)
    where, verdict = done.stdout.split()
    assert pathlib.Path(where) == site / "uchosma" / "__init__.py"
    assert verdict == "fails"  # the paper's robot-arm gains (README.md)
