"""``kinlearn compare``: results folders side by side."""

import json

import numpy as np
import pytest
from kinlearn.cli import main
from kinlearn.errors import ConfigError
from kinlearn.experiment.compare import compare

FAST = ["--runs", "2", "--set", "protocol.train_steps=600", "--set", "protocol.test_every=300",
        "--set", "protocol.test_tasks=8", "--no-progress"]


@pytest.fixture(scope="module")
def folders(tmp_path_factory):
    root = tmp_path_factory.mktemp("compare")
    for name in ("linear", "analytic"):
        assert main(["run", f"arm7-cartesian-{name}", "--out", str(root / name), *FAST]) == 0
    return root / "linear", root / "analytic"


def test_finals_and_paired_counts_follow_the_summaries(folders, tmp_path, capsys):
    lin, ana = folders
    out, fig = tmp_path / "cmp.json", tmp_path / "cmp.png"
    assert main(["compare", str(lin), str(ana), "--label", "lin", "--label", "J",
                 "--json", str(out), "--figure", str(fig)]) == 0
    text = capsys.readouterr().out
    assert "| lin | 2 |" in text and "| J | 2 |" in text and "J against lin" in text
    report = json.loads(out.read_text())
    runs = {k: json.loads((f / "summary.json").read_text())["runs"] for k, f in (("lin", lin),
                                                                                  ("J", ana))}
    ae = [r["final"]["ae_deg"] for r in runs["J"]]
    assert report["final"]["J"]["ae_deg"]["median"] == pytest.approx(float(np.median(ae)))
    wins = sum(b["final"]["ae_deg"] < a["final"]["ae_deg"] for a, b in zip(runs["lin"], runs["J"]))
    assert report["paired"]["J"]["ae_deg"] == wins == 2  # the true Jacobian reaches straighter
    assert report["paired"]["J"]["seeds"] == 2
    assert fig.stat().st_size > 10_000
    assert report["protocol_differences"] == [] and "protocols differ" not in text


def test_folders_of_different_protocols_are_flagged(folders, tmp_path, capsys):
    lin, _ = folders
    other = tmp_path / "other"
    assert main(["run", "arm7-cartesian-linear", "--out", str(other), *FAST,
                 "--set", "protocol.test_seed=7"]) == 0
    capsys.readouterr()
    assert main(["compare", str(lin), str(other)]) == 0
    text = capsys.readouterr().out
    assert "the protocols differ" in text and "protocol.test_seed = 7" in text
    assert compare([lin, other])["protocol_differences"] == [
        "other: protocol.test_seed = 7 (reference linear: 424242)"]


def test_bad_arguments_are_clear_errors(folders, tmp_path):
    lin, ana = folders
    with pytest.raises(ConfigError, match="two or more"):
        compare([lin])
    with pytest.raises(ConfigError, match="one distinct label per folder"):
        compare([lin, ana], ["a"])
    with pytest.raises(ConfigError, match="one distinct label per folder"):
        compare([lin, ana], ["a", "a"])
    with pytest.raises(ConfigError, match="not a results folder"):
        compare([lin, tmp_path])


@pytest.mark.parametrize("text", ["[]", '{"runs": 3}', '{"runs": [{"seed": 0}]}', "{no json"])
def test_a_malformed_summary_is_a_clear_error_in_compare_and_retest(folders, tmp_path, text):
    import shutil

    from kinlearn.experiment.retest import retest

    lin, _ = folders
    bad = tmp_path / "bad"
    shutil.copytree(lin, bad)
    (bad / "summary.json").write_text(text)
    with pytest.raises(ConfigError, match="summary"):
        compare([lin, bad])
    if text != '{"runs": [{"seed": 0}]}':  # retest needs only the summary's run indices
        with pytest.raises(ConfigError, match="summary"):
            retest(bad, [424242])


def _variant(folder, tmp_path, name, edit):
    """A copy of ``folder`` whose scenario.yaml ``edit`` changed (its runs kept as they are)."""
    import shutil

    import yaml

    out = tmp_path / name
    shutil.copytree(folder, out)
    data = yaml.safe_load((out / "scenario.yaml").read_text())
    edit(data)
    (out / "scenario.yaml").write_text(yaml.safe_dump(data, sort_keys=False))
    return out


def test_folders_of_other_task_spaces_or_robots_get_a_note(folders, tmp_path, capsys):
    lin, ana = folders
    ego = _variant(ana, tmp_path, "ego", lambda d: d["task_space"].update(kind="egocentric"))
    panda = _variant(ana, tmp_path, "panda", lambda d: d["robot"].update(name="panda"))
    assert main(["compare", str(lin), str(ego), str(panda)]) == 0
    text = capsys.readouterr().out
    assert "note: the robots or task spaces differ" in text
    report = compare([lin, ego, panda])
    assert report["setup_differences"] == [
        "ego: task space egocentric, viewpoint [-0.15, 0.1, 0.0] (reference linear: cartesian)",
        "panda: robot panda (reference linear: arm7)"]
    assert compare([lin, ana])["setup_differences"] == []


def test_folders_of_different_experiments_are_refused(folders, tmp_path, capsys):
    lin, ana = folders
    icub = _variant(ana, tmp_path, "icub", lambda d: d.update(experiment="icub-visual-servoing"))
    with pytest.raises(ConfigError, match=r"icub: results of 'icub-visual-servoing', but .*linear "
                                          r"holds 'the arm protocol'; compare pairs folders of "
                                          "one experiment"):
        compare([lin, icub])
    assert main(["compare", str(icub), str(lin)]) == 2
    assert "compare pairs folders of one experiment" in capsys.readouterr().err
