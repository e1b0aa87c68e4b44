"""uchosma's Python functions give the programs' results: for the same problem, options and
seed, the dicts equal the JSON files of uchosma-tune and uchosma-verify (timing keys aside), and
the folders they write hold the same files."""
import tomllib

import uchosma
from conftest import SOURCE, program, read_json, run_program, without_timing


def test_check_conditions_equals_the_programs_json(tmp_path):
    path = SOURCE / "problems" / "robot_arm.toml"
    out = tmp_path / "conditions.json"
    run_program([program("UCHOSMA_VERIFY"), str(path), "--conditions-only", "--json", str(out), "--quiet"],
                expect={0, 1, 3})
    expected = read_json(out)
    assert uchosma.check_conditions(uchosma.load_problem(path)) == expected
    # the paper's own gains fail sta_gain_1 (README.md): the comparison is not of two empty objects
    assert expected["verdict"] == "fails"


def test_a_dict_read_by_another_toml_parser_is_the_same_problem():
    # tomllib (Python's own TOML reader) turns the file into plain values; problem_from_dict reads
    # those with the library's reader: the conditions (every gain, bound and margin) must agree.
    for name in ["robot_arm.toml", "mass_spring_friction.toml", "helicopter.toml"]:
        path = SOURCE / "problems" / name
        with open(path, "rb") as f:
            values = tomllib.load(f)
        from_dict = uchosma.problem_from_dict(values)
        from_file = uchosma.load_problem(path)
        assert from_dict.name == from_file.name
        assert from_dict.file == "" and from_file.file == str(path)
        assert from_dict.loops == from_file.loops
        assert from_dict.initial_conditions == from_file.initial_conditions
        assert uchosma.check_conditions(from_dict) == uchosma.check_conditions(from_file)


def test_tune_equals_the_program(tmp_path, tiny):
    args = ["--budget", "12", "--seed", "7", "--threads", "2", "--verify", "conditions", "--quiet"]
    run_program([program("UCHOSMA_TUNE"), str(tiny), "--out", str(tmp_path / "program")] + args, expect={0})
    result = uchosma.tune(uchosma.load_problem(tiny), budget=12, seed=7, threads=1, verify="conditions",
                          out_dir=tmp_path / "module")
    expected = read_json(tmp_path / "program" / "summary.json")
    assert expected["evaluations"] == 12 and expected["verified"] is True  # a real run, compared below
    summary = {k: v for k, v in result.items() if k not in ("gains", "report")}
    assert without_timing(summary) == without_timing(expected)
    assert result["gains"] == read_json(tmp_path / "program" / "gains.json")
    assert result["report"] == read_json(tmp_path / "program" / "report" / "conditions.json")
    # the folders: the same files, byte for byte apart from summary.json's timing key
    for name in ["gains.json", "history.csv", "checkpoint.json", "report/conditions.json"]:
        assert (tmp_path / "module" / name).read_bytes() == (tmp_path / "program" / name).read_bytes(), name
    assert without_timing(read_json(tmp_path / "module" / "summary.json")) == without_timing(expected)


def test_verify_equals_the_program(tmp_path):
    # tests/cli/mpi_chain.toml: every stage runs, in seconds
    path = SOURCE / "tests" / "cli" / "mpi_chain.toml"
    run_program([program("UCHOSMA_VERIFY"), str(path), "--json", str(tmp_path / "program.json"), "--seed", "5",
                 "--threads", "2", "--uniformity-max", "2", "--out", str(tmp_path / "program"), "--quiet"],
                expect={0, 1, 3})
    expected = read_json(tmp_path / "program.json")
    report = uchosma.verify(path, seed=5, uniformity_max_exponent=2, out_dir=tmp_path / "module")
    assert len(expected["worst_case"]["settling_map"]) == 25, "the program's report has no grid"
    assert without_timing(report) == without_timing(expected)
    assert without_timing(read_json(tmp_path / "module" / "report.json")) == without_timing(expected)
    program_files = sorted(p.name for p in (tmp_path / "program").iterdir())
    assert sorted(p.name for p in (tmp_path / "module").iterdir()) == program_files
    for name in program_files:
        if name.endswith(".dat"):
            assert (tmp_path / "module" / name).read_bytes() == (tmp_path / "program" / name).read_bytes(), name


def test_search_budgets_are_the_programs_options(tmp_path):
    # lemma1_evaluations / adversarial_evaluations are --lemma1-evaluations / --adversarial-evaluations;
    # 0 leaves each search to its grid, and the default runs both searches (the comparison discriminates)
    path = SOURCE / "tests" / "cli" / "mpi_chain.toml"
    run_program([program("UCHOSMA_VERIFY"), str(path), "--json", str(tmp_path / "program.json"), "--uniformity-max", "0",
                 "--lemma1-evaluations", "0", "--adversarial-evaluations", "0", "--quiet"], expect={0, 1, 3})
    expected = read_json(tmp_path / "program.json")
    grid_only = uchosma.verify(path, uniformity_max_exponent=0, lemma1_evaluations=0, adversarial_evaluations=0)
    assert without_timing(grid_only) == without_timing(expected)
    assert grid_only["lemma1_test"]["search_runs"] == 0 and grid_only["lemma1_test"]["grid_runs"] > 0
    assert grid_only["worst_case"]["adversarial_evaluations"] == 0
    default = uchosma.verify(path, uniformity_max_exponent=0)
    assert default["lemma1_test"]["search_runs"] > 0 and default["worst_case"]["adversarial_evaluations"] > 0
    assert default["lemma1_test"]["grid_runs"] == grid_only["lemma1_test"]["grid_runs"]


def test_verify_with_tuned_gains_is_the_programs_verification_of_gains_json(tmp_path, tiny):
    tuned = uchosma.tune(tiny, budget=6, seed=2, threads=1)
    assert tuned["gains"] is not None and tuned["report"] is None and "verified" not in tuned
    gains_file = tmp_path / "gains.json"
    gains_file.write_text(__import__("json").dumps(tuned["gains"]))
    out = tmp_path / "conditions.json"
    run_program([program("UCHOSMA_VERIFY"), str(tiny), "--gains", str(gains_file), "--conditions-only", "--json",
                 str(out), "--quiet"], expect={0, 1, 3})
    assert uchosma.check_conditions(tiny, gains=tuned) == read_json(out)
    assert uchosma.verify(tiny, gains=gains_file, conditions_only=True) == read_json(out)
