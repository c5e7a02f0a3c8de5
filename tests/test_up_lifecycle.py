"""`up`'s services end with it, even when `up` itself is killed outright and cannot stop them."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from services import up

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="PR_SET_PDEATHSIG, /proc")
ROOT = Path(__file__).resolve().parents[1]


def _children(pid: int) -> list[int]:
    try:
        return [int(c) for c in Path(f"/proc/{pid}/task/{pid}/children").read_text().split()]
    except OSError:
        return []


def _alive(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().split()[2] != "Z"
    except OSError:
        return False


def test_services_die_with_a_killed_up_and_a_hand_started_one_lives_on(tmp_path):
    port = up.free_port()
    p = subprocess.Popen([sys.executable, "-m", "services.cli", "up", "--robots", "1", "--scenario", "back",
                          "--falls", "none", "--no-record", "--no-monitor", "--port", str(port),
                          "--out", str(tmp_path / "up")], cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 60
        kids: list[int] = []
        while time.monotonic() < deadline and len(kids) < 4:  # router, simulator, controller, supervisor
            time.sleep(0.5)
            kids = _children(p.pid)
        assert len(kids) >= 4, f"up started {len(kids)} services"
        time.sleep(3.0)  # each has set its death signal by now (it does so before opening its session)
        p.send_signal(signal.SIGKILL)
        p.wait(10)
        deadline = time.monotonic() + 20
        while time.monotonic() < deadline and any(_alive(k) for k in kids):
            time.sleep(0.2)
        assert not [k for k in kids if _alive(k)], "services outlived the killed up"
    finally:
        for k in _children(p.pid):
            os.kill(k, signal.SIGKILL)
        if p.poll() is None:
            p.kill()

    # without up's variable (a service started by hand, or by an init system) nothing changes
    env = {k: v for k, v in os.environ.items() if k != "NAO_PARENT_PID"}
    probe = ("import os, time\nfrom services.bus.session import die_with_parent\ndie_with_parent()\n"
             "print('alive', flush=True)")
    r = subprocess.run([sys.executable, "-c", probe], cwd=ROOT, env=env, capture_output=True, text=True, timeout=60)
    assert r.returncode == 0 and r.stdout.strip() == "alive"
    r = subprocess.run([sys.executable, "-c", probe], cwd=ROOT, env=dict(env, NAO_PARENT_PID="1"),
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == -signal.SIGTERM and "alive" not in r.stdout, "a parent already gone: it ends at once"
