"""Bad input raises uchosma.ProblemError (a ValueError) carrying the library's message: the
file, line and column, the key and the reason, or "<dict>" and the key for a dict."""
import pytest

import uchosma
from conftest import SOURCE


def test_a_bad_key_in_a_file_names_file_line_and_key(tmp_path):
    text = (SOURCE / "tests" / "tuner" / "tiny.toml").read_text().replace("horizon = 8.0", "horizon = -8.0")
    path = tmp_path / "bad.toml"
    path.write_text(text)
    line = text.splitlines().index("horizon = -8.0") + 1
    with pytest.raises(uchosma.ProblemError) as e:
        uchosma.load_problem(path)
    assert isinstance(e.value, ValueError)
    assert str(e.value).startswith(f"{path}:{line}:")
    assert "scenario.horizon" in str(e.value)
    # the same parts as attributes, for a caller that points at the key
    assert e.value.file == str(path)
    assert e.value.line == line
    assert e.value.column > 0
    assert e.value.key == "scenario.horizon"
    assert e.value.reason and e.value.reason in str(e.value)


def test_a_missing_file():
    with pytest.raises(uchosma.ProblemError, match="no_such.toml: cannot open the problem file"):
        uchosma.load_problem("no_such.toml")


def good_dict():
    return {"name": "p", "plant": {"kind": "chain", "order": 2}, "disturbance": {"d": "0", "Delta": 0.0},
            "controller": {"kind": "uchosma", "alpha": 0.5, "k": [2.0, 3.0], "eta": [0.5, 0.5],
                           "lambda": [2.0, 2.0], "mu": [1.0, 1.0]},
            "scenario": {"ic_box": [[-1.0, 1.0], [-1.0, 1.0]], "grid": [2, 2], "horizon": 2.0}}


def test_a_bad_dict_names_the_key():
    problem = good_dict()
    assert uchosma.problem_from_dict(problem).name == "p"  # the dict is good as it is
    problem["controller"]["k"] = [2.0]
    with pytest.raises(uchosma.ProblemError, match=r"^<dict>: controller\.k: ") as e:
        uchosma.problem_from_dict(problem)
    assert (e.value.file, e.value.line, e.value.column, e.value.key) == ("<dict>", 0, 0, "controller.k")
    problem = good_dict()
    problem["scenario"]["horizon"] = object()
    with pytest.raises(uchosma.ProblemError, match=r"^<dict>: scenario\.horizon: expected a number"):
        uchosma.problem_from_dict(problem)
    problem = good_dict()
    problem["scenario"]["horizn"] = 2.0
    with pytest.raises(uchosma.ProblemError, match=r"^<dict>: scenario\.horizn: "):
        uchosma.problem_from_dict(problem)


def test_an_expression_is_data_not_code():
    problem = good_dict()
    problem["plant"]["f"] = "__import__('os').system('true')"
    with pytest.raises(uchosma.ProblemError, match=r"^<dict>: plant\.f: "):
        uchosma.problem_from_dict(problem)


def test_bad_gains_and_options(tmp_path):
    problem = uchosma.load_problem(SOURCE / "tests" / "tuner" / "tiny.toml")
    with pytest.raises(uchosma.ProblemError, match=r"^<gains>: controller\.k: "):
        uchosma.with_gains(problem, {"controller": {"kind": "uchosma", "alpha": 0.5, "k": [1.0], "eta": [0.5, 0.5],
                                                    "lambda": [2.0, 2.0], "mu": [1.0, 1.0]}})
    with pytest.raises(TypeError, match="unexpected keyword argument 'budgte'"):
        uchosma.tune(problem, budgte=3)
    with pytest.raises(ValueError, match="budget"):
        uchosma.tune(problem, budget=0)
    with pytest.raises(TypeError, match=r"^tune\(\): budget: a str "):
        uchosma.tune(problem, budget="many")
    with pytest.raises(ValueError, match="lemma1_evaluations = -1 is negative"):
        uchosma.verify(SOURCE / "tests" / "cli" / "mpi_chain.toml", lemma1_evaluations=-1)
    with pytest.raises(TypeError, match=r"^verify\(\): seed: a float "):
        uchosma.verify(problem, seed=1.5)
