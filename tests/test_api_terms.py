"""Library errors speak API terms: the parameter is ``FoonError.field``, never a CLI flag in the
message; the CLI's :meth:`~foon.FoonError.flag_message` names the flag once (issue 21 §8)."""

from __future__ import annotations

from pathlib import Path

import pytest
from retrieval_helpers import kitchen, obj
from test_pddl import BOWLS

import executor
import foon
from executor.offline import regress as regress_mod
from foon import FoonError
from foon.examples import EXAMPLE_DIR, FOON
from foon.retrieval import Planner

GOLDEN = Path(__file__).resolve().parents[1] / "recordings" / "golden"


def no_flag(e: FoonError) -> None:
    assert "--" not in str(e), str(e)


@pytest.mark.slow
def test_resim_of_an_rrd_and_a_missing_inputs_dir_speak_api_terms(tmp_path: Path) -> None:
    with pytest.raises(FoonError, match="re-simulation needs the MCAP recording") as e:
        executor.resim(GOLDEN / "run.rrd")
    no_flag(e.value)
    with pytest.raises(FoonError, match="is not a directory") as e:
        executor.resim(GOLDEN / "run.mcap", inputs=tmp_path / "nowhere")
    no_flag(e.value)
    assert e.value.field == "inputs" and str(e.value).startswith("inputs: ")
    assert e.value.flag_message().startswith("--inputs: ") and str(tmp_path / "nowhere") in str(e.value)


def test_an_input_not_found_names_the_inputs_parameter(tmp_path: Path) -> None:
    from executor.offline.resim import resolve_input

    with pytest.raises(FoonError, match="give its directory as inputs") as e:
        resolve_input("kitchen", "/elsewhere/k.json", "0" * 64, inputs=tmp_path)
    no_flag(e.value)
    assert e.value.field == "inputs"


@pytest.mark.slow
def test_to_rrd_of_an_rrd_speaks_api_terms(tmp_path: Path) -> None:
    with pytest.raises(FoonError, match=r"conversion to \.rrd reads an MCAP") as e:
        executor.to_rrd(GOLDEN / "run.rrd", tmp_path / "out.rrd")
    no_flag(e.value)
    assert not (tmp_path / "out.rrd").exists()


def test_regress_errors_carry_the_field_and_the_cli_names_the_flag_once(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    no_goals = foon.load_problem([FOON], kitchen=EXAMPLE_DIR / "kitchen.json", goal="salad")
    with pytest.raises(FoonError) as e:
        executor.regress(no_goals)
    assert e.value.field == "goals" and str(e.value).startswith("goals: ")
    assert e.value.flag_message().startswith("--goals: ") and e.value.flag_message().count("--") == 1
    monkeypatch.setattr(regress_mod, "DEFAULT_BASELINES", tmp_path / "absent" / "baselines")
    with pytest.raises(FoonError) as e:
        executor.regress(foon.load_problem())
    no_flag(e.value)
    assert e.value.field == "baseline_dir"
    assert e.value.flag_message().startswith("--baseline: ") and e.value.flag_message().count("--") == 1


def test_pddl_count_error_names_the_kitchen() -> None:
    twice = Planner(BOWLS, kitchen("bowl:empty", "flour"), counts={obj("bowl:empty"): 2})
    with pytest.raises(FoonError, match="count above 1") as e:
        twice.ground_model(obj("g"))
    no_flag(e.value)
    assert e.value.field == "kitchen" and e.value.flag_message().startswith("--kitchen: ")
