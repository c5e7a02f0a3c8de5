"""Opening Zenoh sessions the same way in every service.

The embedded default (deploy/zenoh-peer-loopback.json5): a peer that listens on a loopback port
of its own, connects to the router at tcp/127.0.0.1:7447, and has multicast scouting off, so
nothing leaves the machine and no other Zenoh on the network is found by accident. `--zenoh FILE`
loads any other config (deploy/ has a router, per-host examples and an access-control setup);
`--connect` and `--listen` override the endpoints.

Pitfalls handled here (measured, see docs/services.md): a client's first `zenoh.open` fails
while the router is still starting, so opening is retried; sessions must be closed explicitly,
or the interpreter can hang at exit.

`--rt-priority N` runs a service under SCHED_FIFO at priority N, as a NAO runs its DCM and motion
threads: set before the session opens, so every thread Zenoh starts inherits it. A process that
may not (neither root, CAP_SYS_NICE nor an RLIMIT_RTPRIO) says so in one line and runs at normal
priority.
"""
from __future__ import annotations

import json
import logging
import os
import time
from pathlib import Path

DEFAULT_ROUTER = "tcp/127.0.0.1:7447"
RT_PRIORITIES = range(1, 98)  # SCHED_FIFO 1..97: `up` runs the controllers one above the simulator
log = logging.getLogger("nao.session")


def config(path: str | Path | None = None, mode: str | None = None, connect: list[str] | None = None,
           listen: list[str] | None = None, user: str | None = None, password: str | None = None):
    import zenoh

    if path is not None:
        cfg = load_file(path)
    else:
        cfg = zenoh.Config()
        cfg.insert_json5("mode", json.dumps(mode or "peer"))
        cfg.insert_json5("scouting/multicast/enabled", "false")
        set_endpoints(cfg, "listen", listen if listen is not None else ["tcp/127.0.0.1:0"])
        set_endpoints(cfg, "connect", connect if connect is not None else [DEFAULT_ROUTER])
        # reconnect within about half a second after a router restart (the default backs off to 4 s)
        cfg.insert_json5("connect/retry", json.dumps({"period_init_ms": 100, "period_max_ms": 500,
                                                      "period_increase_factor": 1.5}))
        if os.environ.get("NAO_ZENOH_LOWLATENCY") == "1":  # experiment: see docs/services.md
            cfg.insert_json5("transport/unicast/lowlatency", "true")
            cfg.insert_json5("transport/unicast/qos/enabled", "false")
        return _auth(cfg, user, password)
    if mode is not None:
        cfg.insert_json5("mode", json.dumps(mode))
    if connect is not None:
        set_endpoints(cfg, "connect", connect)
    if listen is not None:
        set_endpoints(cfg, "listen", listen)
    return _auth(cfg, user, password)


def set_endpoints(cfg, which: str, endpoints: list[str]) -> None:
    """`which` ("connect" or "listen") endpoints; ValueError naming the option and the endpoint
    that Zenoh rejects, instead of Zenoh's multi-line error with its source location."""
    for ep in endpoints:
        try:
            cfg.insert_json5(f"{which}/endpoints", json.dumps([ep]))
        except Exception:  # zenoh.ZError
            raise ValueError(f"--{which} {ep!r}: not a Zenoh endpoint (<protocol>/<address>, "
                             f"e.g. tcp/127.0.0.1:7447)") from None
    cfg.insert_json5(f"{which}/endpoints", json.dumps(endpoints))


def load_file(path: str | Path):
    """A Zenoh config file; ValueError naming the file when it cannot be read or parsed."""
    import zenoh

    try:
        return zenoh.Config.from_file(str(path))
    except Exception as e:  # zenoh.ZError
        raise ValueError(f"--zenoh {path}: {str(e).split(' at ')[0]}") from None


def _auth(cfg, user, password):
    if user is not None:
        cfg.insert_json5("transport/auth/usrpwd/user", json.dumps(user))
        cfg.insert_json5("transport/auth/usrpwd/password", json.dumps(password or ""))
    return cfg


def open_session(cfg, attempts: int = 40, wait_s: float = 0.25):
    """zenoh.open, retried while the router is not up yet (about 10 s in all)."""
    import zenoh

    zenoh.init_log_from_env_or("error")
    last = None
    for _ in range(attempts):
        try:
            return zenoh.open(cfg)
        except Exception as e:  # zenoh.ZError: unable to connect
            last = e
            time.sleep(wait_s)
    raise RuntimeError(f"cannot open a Zenoh session: {str(last).split(' at ')[0]}")  # without Zenoh's source location


PARENT_ENV = "NAO_PARENT_PID"  # set by `up` for the services it starts


def die_with_parent() -> None:
    """A service that `up` started ends with it, even when `up` is killed outright (SIGKILL, a
    test's timeout) and cannot stop its services: Linux sends it SIGTERM when its parent dies
    (PR_SET_PDEATHSIG), and a parent already gone by now is seen by the pid. A service started by
    hand or by an init system has no such variable and lives on its own."""
    parent = os.environ.get(PARENT_ENV)
    if not parent:
        return
    import signal
    import sys

    if sys.platform.startswith("linux"):
        import ctypes

        ctypes.CDLL(None, use_errno=True).prctl(1, int(signal.SIGTERM))  # 1: PR_SET_PDEATHSIG
    if str(os.getppid()) != parent:
        os.kill(os.getpid(), signal.SIGTERM)


def check_rt_priority(priority: int | None) -> None:
    if priority is not None and priority not in RT_PRIORITIES:
        raise ValueError(f"--rt-priority {priority}: choose {RT_PRIORITIES.start}..{RT_PRIORITIES.stop - 1}")


def realtime(priority: int | None) -> str:
    """SCHED_FIFO at `priority` for this process (and the threads it starts from now on); returns
    the scheduling it runs under, as `scheduling()`. Not permitted: one logged line, normal priority.
    Why: on a busy machine the 100 Hz loop's processes then take a core as soon as a frame or a
    request is due, before observers and anything else of normal priority (docs/services.md)."""
    check_rt_priority(priority)
    if priority is not None:
        try:
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(priority))
        except PermissionError:
            log.warning("--rt-priority %d: not permitted (needs root, CAP_SYS_NICE or an RLIMIT_RTPRIO of %d); "
                        "running at normal priority", priority, priority)
    return scheduling()


def scheduling(pid: int = 0) -> str:
    """"fifo N" or "normal": what a process (this one by default) runs under; "gone" if it ended."""
    try:
        if hasattr(os, "sched_getscheduler") and os.sched_getscheduler(pid) == os.SCHED_FIFO:
            return f"fifo {os.sched_getparam(pid).sched_priority}"
    except OSError:
        return "gone"
    return "normal"


def add_arguments(ap) -> None:
    ap.add_argument("--zenoh", metavar="FILE", help="Zenoh config file (JSON5); default: peer on loopback")
    ap.add_argument("--connect", action="append", metavar="ENDPOINT", help=f"connect endpoint (default {DEFAULT_ROUTER})")
    ap.add_argument("--listen", action="append", metavar="ENDPOINT", help="listen endpoint (default tcp/127.0.0.1:0)")
    ap.add_argument("--prefix", default="", help="key prefix of this deployment (default: none)")
    ap.add_argument("--user", help="Zenoh user name (access control)")
    ap.add_argument("--password", help="Zenoh password (access control)")
    ap.add_argument("--rt-priority", type=int, metavar="N",
                    help=f"run under SCHED_FIFO at priority N ({RT_PRIORITIES.start}..{RT_PRIORITIES.stop - 1}; "
                         "needs root, CAP_SYS_NICE or RLIMIT_RTPRIO, else normal priority)")


def from_args(args):
    """The session the arguments describe, opened after the process's scheduling is set (so
    Zenoh's threads inherit it); ValueError for a bad --rt-priority."""
    die_with_parent()
    realtime(getattr(args, "rt_priority", None))
    return open_session(config(args.zenoh, connect=args.connect, listen=args.listen, user=args.user,
                               password=args.password))


def serve(svc, session, every: float = 0.2, tick=None, duration: float | None = None, on_exit=None) -> int:
    """A service's main loop: SIGINT and SIGTERM stop it; `svc.start()`, then `tick()` every
    `every` seconds until stopped (or `duration` passed), then `svc.close()`, `on_exit()` (write
    the counters) and the session's close, which must come last or the interpreter can hang."""
    import signal
    import time

    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: svc.stop.set())
    svc.start()
    t0 = time.monotonic()
    try:
        while not svc.stop.wait(every):
            if tick is not None:
                tick()
            if duration is not None and time.monotonic() - t0 >= duration:
                break
    finally:
        svc.close()
        if on_exit is not None:
            on_exit()
        session.close()
    return 0


def direct(fn):
    """Run a subscriber's callback on Zenoh's receiving thread instead of a Python relay thread
    (one thread hop less per message; for the 100 Hz loop's hot callbacks, which only decode, step
    and publish or store and signal). NAO_ZENOH_INDIRECT=1 restores Zenoh's default for comparison."""
    import zenoh

    if os.environ.get("NAO_ZENOH_INDIRECT") == "1":
        return fn
    return zenoh.handlers.Callback(fn, indirect=False)


def loop_publisher(session, key: str):
    """A publisher for the 100 Hz loop: sent at once (express, no batching), real-time priority."""
    import zenoh

    if os.environ.get("NAO_ZENOH_EXPRESS") == "0":  # Zenoh's defaults, for comparison
        return session.declare_publisher(key)
    return session.declare_publisher(key, express=True, priority=zenoh.Priority.REAL_TIME)
