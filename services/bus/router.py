"""The Zenoh router as a Python session in router mode (no zenohd binary is packaged for our
registries; a router-mode session routes pub/sub, queries and liveliness between its clients and
lets peers find each other). `python -m services.bus.router [--listen EP | --zenoh FILE]`."""
from __future__ import annotations

import argparse
import json
import os
import signal
import sys
import threading
from pathlib import Path


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="nao-getup router")
    ap.add_argument("--listen", default=None, help="listen endpoint (default tcp/127.0.0.1:7447, or the config's)")
    ap.add_argument("--zenoh", metavar="FILE", help="router config file (JSON5), e.g. deploy/zenoh-router.json5")
    ap.add_argument("--rt-priority", type=int, metavar="N", help="run under SCHED_FIFO at priority N (services/bus/session.py)")
    args = ap.parse_args(argv)
    import zenoh

    from .session import die_with_parent, open_session, realtime, set_endpoints

    die_with_parent()
    try:
        realtime(args.rt_priority)  # before the session: its threads inherit it
    except ValueError as e:
        print(f"router: {e}", file=sys.stderr)
        return 2

    zenoh.init_log_from_env_or("error")
    if args.zenoh:
        from .session import load_file

        try:
            cfg = load_file(args.zenoh)
        except ValueError as e:
            print(f"router: {e}", file=sys.stderr)
            return 2
        users = json.loads(cfg.get_json("transport/auth/usrpwd/dictionary_file") or "null")
        if users and not Path(users).is_absolute():  # relative to the config file, not to the cwd
            cfg.insert_json5("transport/auth/usrpwd/dictionary_file", json.dumps(str(Path(args.zenoh).parent / users)))
    else:
        cfg = zenoh.Config()
        cfg.insert_json5("mode", json.dumps("router"))
        cfg.insert_json5("scouting/multicast/enabled", "false")
        if os.environ.get("NAO_ZENOH_LOWLATENCY") == "1":
            cfg.insert_json5("transport/unicast/lowlatency", "true")
            cfg.insert_json5("transport/unicast/qos/enabled", "false")
    if args.listen or not args.zenoh:
        try:
            set_endpoints(cfg, "listen", [args.listen or "tcp/127.0.0.1:7447"])
        except ValueError as e:
            print(f"router: {e}", file=sys.stderr)
            return 2
    stop = threading.Event()
    for s in (signal.SIGINT, signal.SIGTERM):
        signal.signal(s, lambda *_: stop.set())
    try:
        session = open_session(cfg, attempts=1)
    except RuntimeError as e:
        print(f"router: {e}", file=sys.stderr)
        return 2
    print("router: up", flush=True)
    try:
        while not stop.wait(0.2):
            pass
    finally:
        session.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
