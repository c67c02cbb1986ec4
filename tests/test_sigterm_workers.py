"""Commands with worker processes stop their workers when they are terminated (SIGTERM).

Spawned pool workers do not die with their parent; before kinlearn.interrupt, a terminated
`kinlearn run --workers 2` or `kinlearn bench fa --workers 2` left them computing.
"""

import os
import signal
import subprocess
import sys
import time

import pytest

pytestmark = pytest.mark.skipif(not os.path.isdir("/proc"), reason="needs /proc")


def _children(pid):
    out = []
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                with open(f"/proc/{d}/stat") as f:
                    if int(f.read().rsplit(")", 1)[1].split()[1]) == pid:
                        out.append(int(d))
            except (OSError, IndexError, ValueError):
                pass
    return out


def _alive(pid):
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def _terminate_and_check(cmd, n_children, cwd):
    proc = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    kids = []
    try:
        deadline = time.time() + 90
        while time.time() < deadline and len(kids) < n_children:
            time.sleep(0.2)
            kids = _children(proc.pid)
        assert len(kids) >= n_children, f"only {kids} started"
        time.sleep(1.0)  # let the workers take their jobs
        proc.send_signal(signal.SIGTERM)
        proc.wait(timeout=60)
        deadline = time.time() + 30
        while time.time() < deadline and any(_alive(k) for k in kids):
            time.sleep(0.2)
        assert not [k for k in kids if _alive(k)], "workers outlived the command"
        assert proc.returncode != 0 and b"interrupted" in proc.stderr.read()
    finally:
        if proc.poll() is None:
            proc.kill()
        for k in set(kids) | set(_children(proc.pid)):  # orphans are no longer its children
            if _alive(k):
                os.kill(k, signal.SIGKILL)


def test_terminated_bench_fa_stops_its_workers(tmp_path):
    cmd = [sys.executable, "-m", "kinlearn.cli", "bench", "fa", "--learner", "rbfn",
           "--function", "sine", "--dims", "6", "--iterations", "2000000", "--runs", "4",
           "--workers", "2", "--quiet", "--json", str(tmp_path / "t.json")]
    _terminate_and_check(cmd, 3, tmp_path)  # the resource tracker and two workers


def test_terminated_run_stops_its_workers(tmp_path):
    cmd = [sys.executable, "-m", "kinlearn.cli", "run", "arm7-cartesian-rbfn", "--runs", "2",
           "--workers", "2", "--no-progress", "--out", str(tmp_path / "out")]
    _terminate_and_check(cmd, 4, tmp_path)  # the manager, the tracker and two workers
