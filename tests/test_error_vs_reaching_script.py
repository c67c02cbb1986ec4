"""docs/scripts/error_vs_reaching.py reads results folders and retest files alike."""

import json

import pytest


def test_points_from_a_folder_and_a_retest_file_and_the_figure(doc_script, tmp_path, capsys):
    mod = doc_script("error_vs_reaching")
    folder = tmp_path / "run"
    folder.mkdir()
    finals = [{"gr": 100, "ae_deg": 10 + i, "jac_err": 0.3, "dir_err_deg": 20 + i} for i in range(3)]
    old = {"gr": 100, "ae_deg": 9.0, "jac_err": 0.3}                   # before dir_err: left out
    (folder / "summary.json").write_text(json.dumps(
        {"runs": [{"seed": i, "final": f} for i, f in enumerate(finals + [old])]}))
    retest = tmp_path / "rt.json"
    rows = [{"run": i, "test_seed": s, "ae_deg": 5.0 + s, "jac_err": 0.2, "dir_err_deg": 15.0}
            for i in range(2) for s in (7, 8)]
    retest.write_text(json.dumps({"rows": rows}))
    assert [p["ae_deg"] for p in mod.points(str(folder))] == [10, 11, 12]
    assert [p["ae_deg"] for p in mod.points(str(retest))] == [12.0, 12.0]   # first test seed only
    out = tmp_path / "f.png"
    mod.main([str(out), f"A={folder}", f"B={retest}"])
    assert out.stat().st_size > 1000
    assert "| A | 3 | 11.00 | 0.300 | 21.0 |" in capsys.readouterr().out
    with pytest.raises(SystemExit, match="expected LABEL=PATH"):
        mod.main([str(out), str(folder)])
