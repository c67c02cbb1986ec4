"""The iCub benchmark runs and reports steps per second (a very short timing)."""

from __future__ import annotations

import argparse

import pytest

pytest.importorskip("pydrake")


def test_bench_icub_reports_steps_per_second():
    from kinlearn.bench import icub

    parser = argparse.ArgumentParser()
    icub.add_arguments(parser)
    args = parser.parse_args(["--modes", "ideal", "--ticks", "10", "--repeats", "1",
                              "--renders", "2"])
    out = icub.run(args)
    ideal = out["modes"]["ideal"]
    assert ideal["steps_per_s"] > 0 and ideal["diagram_steps_per_s"] > 0
    assert out["steps_per_s"] == ideal["steps_per_s"]
    assert out["ms_per_color_image"] > 0 and out["ms_per_depth_image"] > 0
    assert out["ms_per_physics_step"] > 0
    assert out["cpu_model"] and "drake" in out["versions"] and "kinlearn" in out["versions"]
    assert out["n_rfs"] == 0   # the analytic source


def test_bench_icub_names_a_learner_s_n_rfs_and_its_distribution_version():
    from kinlearn.bench import icub

    parser = argparse.ArgumentParser()
    icub.add_arguments(parser)
    args = parser.parse_args(["--scenario", "icub-visual-servoing-xcsf", "--modes", "ideal",
                              "--ticks", "10", "--repeats", "1", "--renders", "1"])
    out = icub.run(args)
    assert out["n_rfs"] > 0 and "kinlearn-xcsf" in out["versions"]
