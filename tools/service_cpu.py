"""What one service costs the machine under the loop's traffic: CPU and context switches, from
/proc, while a replayed stream of real messages plays at 100 Hz per robot.

    .venv/bin/python tools/service_cpu.py --service monitor --robots 2 [--seconds 15] [--json F]
    .venv/bin/python tools/service_cpu.py --service supervisor --robots 2
    .venv/bin/python tools/service_cpu.py --service controller          # answers robot r1's frames

The stream: 400 frames of a lab back get-up (seed 1), simulated and encoded in-process once, then
published on every robot's sensors, truth, getup/status and joint_request keys at 100 Hz by a
router session in this process, looping (the controller sees a new life at each loop and resets).
The service runs as its own process, connected to that router, as `nao-getup up` starts it, and
the router session subscribes to everything (so the service's publications are sent). Its
CPU is read over `--seconds` after `--warmup`. Linux only. docs/services.md names the figures.
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
import threading
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

SERVICE_ARGS = {"monitor": ["services.monitor_service", "--every", "1"],
                "supervisor": ["services.supervisor_service"],
                "controller": ["services.controller_service", "--robot", "r1"]}
TOPICS = ("sensors", "truth", "getup/status", "joint_request")


def payloads(frames: int = 400) -> list[tuple[bytes, bytes, bytes, bytes]]:
    """Encoded (sensors, truth, status, request) of each frame of one get-up."""
    from services.bus import wire
    from services.engine_setup import load_engine
    from services.robot import SimRobot
    from services.sim.factory import TrialSpec

    robot, engine = SimRobot(), load_engine()
    frame = robot.reset(TrialSpec(scenario="back", seed=1, profile="lab"))
    out = []
    try:
        for _ in range(frames):
            req, st = engine.step(frame)
            out.append((wire.encode("sensor_frame", frame), wire.encode("ground_truth", robot.truth()),
                        wire.encode("getup_status", st), wire.encode("joint_request", req)))
            frame = robot.step(req)
    finally:
        robot.close()
    return out


def context_switches(pid: int) -> int:
    """Voluntary and involuntary context switches of all of a process's threads so far."""
    total = 0
    for task in Path(f"/proc/{pid}/task").iterdir():
        try:
            total += sum(int(line.split()[-1]) for line in (task / "status").read_text().splitlines()
                         if "ctxt_switches:" in line)
        except OSError:  # a thread that ended meanwhile
            pass
    return total


def play(session, data, robots: int, stop: threading.Event) -> None:
    from services.bus import wire
    from services.bus.keys import Keys

    keys = Keys()
    pubs = [[session.declare_publisher(keys.robot(f"r{i}", t)) for t in TOPICS] for i in range(1, robots + 1)]
    t0, k = time.monotonic(), 0
    while not stop.is_set():
        msgs = data[k % len(data)]
        for row in pubs:
            for pub, payload in zip(row, msgs):
                pub.put(payload, attachment=wire.attachment(k))
        k += 1
        delay = t0 + k * 0.01 - time.monotonic()
        if delay > 0:
            time.sleep(delay)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--service", required=True, choices=sorted(SERVICE_ARGS))
    ap.add_argument("--robots", type=int, default=2, help="robots in the stream (the controller answers r1 only)")
    ap.add_argument("--seconds", type=float, default=15.0)
    ap.add_argument("--warmup", type=float, default=5.0)
    ap.add_argument("--json", metavar="FILE")
    ap.add_argument("extra", nargs="*", help="more arguments for the service (after --), e.g. --record x.mcap")
    args = ap.parse_args(argv)
    if not 1 <= args.robots <= 64:
        print(f"service_cpu: --robots {args.robots}: choose 1..64", file=sys.stderr)
        return 2
    from services.bus import session as zs
    from services.up import cpu_seconds, free_port

    data = payloads()
    ep = f"tcp/127.0.0.1:{free_port()}"
    router = zs.open_session(zs.config(mode="router", connect=[], listen=[ep]))
    # a subscriber for everything the service publishes, as the simulator and the monitor are in a
    # real system: without one, Zenoh does not send a publication at all
    heard = [0]
    sink = router.declare_subscriber("**", lambda sample: heard.__setitem__(0, heard[0] + 1))
    stop = threading.Event()
    player = threading.Thread(target=play, args=(router, data, args.robots, stop), daemon=True)
    player.start()
    module, *svc_args = SERVICE_ARGS[args.service]
    proc = subprocess.Popen([sys.executable, "-m", module, "--connect", ep, *svc_args, *args.extra],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        time.sleep(args.warmup)
        c0, n0, w0 = cpu_seconds(proc.pid), context_switches(proc.pid), time.monotonic()
        time.sleep(args.seconds)
        c1, n1 = cpu_seconds(proc.pid), context_switches(proc.pid)
        window = time.monotonic() - w0
    finally:
        proc.terminate()
        try:
            proc.wait(10)
        except subprocess.TimeoutExpired:
            proc.kill()
        stop.set()
        player.join(2)
        sink.undeclare()
        router.close()
    out = {"service": args.service, "robots": args.robots, "extra": args.extra, "window_s": round(window, 1),
           "cpu_share": round((c1 - c0) / window, 3), "context_switches_per_s": round((n1 - n0) / window)}
    print(f"{args.service} ({args.robots} robots' stream{', ' + ' '.join(args.extra) if args.extra else ''}): "
          f"{out['cpu_share']} of a core, {out['context_switches_per_s']} context switches a second")
    if args.json:
        Path(args.json).write_text(json.dumps(out, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
