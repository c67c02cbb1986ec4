"""Files the command line writes (--json, --figure, --out): never lost, checked before the work.

Two findings of the audit: a reader of stdout that goes away (``kinlearn ... --json f | head``)
cost the file, as it was written after the table; and an output path nothing can be written to
was reported after all the work, naming a temporary file and no option.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
from kinlearn.cli import main

FAST = ["--set", "protocol.train_steps=200", "--set", "protocol.test_every=200",
        "--set", "protocol.test_tasks=5", "--no-progress"]
BENCH = ["bench", "learner", "linear", "--samples", "200", "--warmup", "200", "--repeats", "1",
         "--quiet"]


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    out = tmp_path_factory.mktemp("outputs") / "lin"
    assert main(["run", "arm7-cartesian-linear", "--runs", "1", "--out", str(out), *FAST]) == 0
    return out


class _GoneReader:
    """A stdout whose reader has gone away (``| head``, ``| true``): every write breaks."""

    def write(self, text: str) -> int:
        raise BrokenPipeError(32, "Broken pipe")

    def flush(self) -> None:
        pass


def _commands(folder: Path, target: Path) -> list[tuple[str, list[str]]]:
    return [
        ("bench --json", [*BENCH, "--json", str(target.with_suffix(".json"))]),
        ("compare --json", ["compare", str(folder), str(folder), "--label", "a", "--label", "b",
                            "--json", str(target.with_suffix(".json"))]),
        ("compare --figure", ["compare", str(folder), str(folder), "--label", "a", "--label",
                              "b", "--figure", str(target.with_suffix(".png"))]),
        ("retest --json", ["retest", str(folder), "--no-progress", "--json",
                           str(target.with_suffix(".json"))]),
        ("retest --figure", ["retest", str(folder), "--no-progress", "--figure",
                             str(target.with_suffix(".png"))]),
    ]


@pytest.mark.parametrize("which", range(5), ids=[c for c, _ in _commands(Path(), Path("x"))])
def test_output_files_are_written_when_the_reader_of_stdout_goes_away(folder, tmp_path,
                                                                      monkeypatch, which):
    _, argv = _commands(folder, tmp_path / "out")[which]
    monkeypatch.setattr(sys, "stdout", _GoneReader())
    assert main(argv) == 0
    written = tmp_path / ("out.png" if argv[-1].endswith(".png") else "out.json")
    assert written.is_file() and written.stat().st_size > 0, argv


def _fail_if_called(*args, **kwargs):
    raise AssertionError("the work started before the output path was checked")


@pytest.mark.parametrize("kind", ["below a file", "/proc"])
def test_an_unwritable_output_path_is_refused_before_any_work(folder, tmp_path, monkeypatch,
                                                              capsys, kind):
    import kinlearn.bench.learner
    import kinlearn.experiment.compare
    import kinlearn.experiment.demo
    import kinlearn.experiment.retest
    import kinlearn.experiment.runner

    if kind == "/proc":
        if not Path("/proc/self").is_dir():
            pytest.skip("no /proc on this system")
        base, where = Path("/proc"), "cannot write in /proc"
    else:
        base = tmp_path / "afile"
        base.write_text("x")
        where = f"{base} is not a folder"
    for module, name in ((kinlearn.experiment.retest, "retest"),
                         (kinlearn.experiment.compare, "compare"),
                         (kinlearn.bench.learner, "run"),
                         (kinlearn.experiment.runner, "run_command"),
                         (kinlearn.experiment.demo, "demo_command")):
        monkeypatch.setattr(module, name, _fail_if_called)
    for argv, option, path in (
            (["retest", str(folder), "--json", str(base / "x.json")], "--json", base / "x.json"),
            (["retest", str(folder), "--figure", str(base / "x.png")], "--figure",
             base / "x.png"),
            (["compare", str(folder), str(folder), "--json", str(base / "x.json")], "--json",
             base / "x.json"),
            ([*BENCH, "--json", str(base / "x.json")], "--json", base / "x.json"),
            (["run", "arm7-cartesian-linear", "--out", str(base / "foo"), *FAST], "--out",
             base / "foo"),
            (["demo", "--out", str(base / "foo"), *FAST], "--out", base / "foo")):
        assert main(argv) == 2, argv
        err = capsys.readouterr().err
        assert err.startswith(f"kinlearn: error: {option} {path}: {where}"), (argv, err)
        assert ".tmp" not in err and "Traceback" not in err, err


def test_a_writable_output_folder_that_does_not_exist_yet_is_accepted(tmp_path):
    from kinlearn.output_paths import check_output_file, check_output_folder

    check_output_file("--json", tmp_path / "new" / "sub" / "x.json")   # folders are created
    check_output_folder("--out", tmp_path / "new" / "results")
    assert not (tmp_path / "new").exists()   # checked, not created
    assert list(tmp_path.iterdir()) == []     # and no probe file left behind
