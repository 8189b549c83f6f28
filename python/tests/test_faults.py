"""nepso.biped.evaluate_many with its sandbox workers disturbed from outside
while the call runs (the promise is in docs/running.md, "Sandbox workers
under faults"):

* worker children SIGKILLed: every result equals an undisturbed call's;
* a worker SIGSTOPped past the time limit (set low here): the sandbox kills
  it, the candidate it held gets the failure fitness and the branch
  ``failed:crashed`` ("timed out after N ms and was killed"), and every
  other result equals the undisturbed one.

Each test checks that its fault landed (the killed pids are gone and new
workers replaced them; the stopped worker showed as stopped and is gone
after the call). Workers are told from the one-off children that re-run a
vector by their command socket (tests/support/procs.rs does the same).
"""

import os
import pathlib
import signal
import threading
import time

import numpy as np

from nepso import biped

CONFIG = {"isolate": True, "sim": {"t_pre": 2.0}}
DEFAULT_TIMEOUT_MS = 600_000


def _stat(pid):
    try:
        s = pathlib.Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    rest = s[s.rfind(")") + 1 :].split()
    return int(rest[1]), rest[0]


def children():
    me = os.getpid()
    out = set()
    for e in os.listdir("/proc"):
        if e.isdigit():
            st = _stat(int(e))
            if st and st[0] == me and st[1] != "Z":
                out.add(int(e))
    return out


def holds_socket(pid):
    try:
        fds = os.listdir(f"/proc/{pid}/fd")
    except OSError:
        return False
    for fd in fds:
        try:
            if os.readlink(f"/proc/{pid}/fd/{fd}").startswith("socket:"):
                return True
        except OSError:
            pass
    return False


def workers():
    return {p for p in children() if holds_socket(p)}


def live_child(pid):
    st = _stat(pid)
    return bool(st) and st[0] == os.getpid() and st[1] != "Z"


def signal_worker(pid, sig):
    """Send ``sig`` to ``pid`` only while it is still one of this process's
    live workers; False when it has gone. A worker can exit (the call ends,
    or the pool retires it) between being seen and being signalled, and its
    pid can then be reused; the pidfd pins the process, so the check made
    after opening it is about the process the signal reaches."""
    try:
        fd = os.pidfd_open(pid)
    except ProcessLookupError:
        return False
    try:
        if not (live_child(pid) and holds_socket(pid)):
            return False
        signal.pidfd_send_signal(fd, sig)
        return True
    except ProcessLookupError:
        return False
    finally:
        os.close(fd)


def stable_worker(skip=()):
    first = workers()
    time.sleep(0.005)
    both = first & workers()
    return next((p for p in sorted(both) if p not in skip), None)


def candidates(n, seed):
    names = biped.parameter_names(CONFIG)
    bounds = biped.parameter_bounds(CONFIG)
    rng = np.random.default_rng(seed)
    return [{k: float(rng.uniform(lo, hi)) for k, (lo, hi) in zip(names, bounds)} for _ in range(n)]


def exact(results):
    """Each result with its floats as hex: equal text, equal bits."""
    return [
        {k: (v.hex() if isinstance(v, float) else v) for k, v in sorted(r.items())} for r in results
    ]


def in_thread(params, **kw):
    box = {}

    def go():
        t = time.monotonic()
        box["result"] = biped.evaluate_many(params, CONFIG, **kw)
        box["elapsed"] = time.monotonic() - t

    th = threading.Thread(target=go)
    th.start()
    return th, box


def test_sigkilled_workers_change_no_result():
    biped.set_timeout(DEFAULT_TIMEOUT_MS)
    params = candidates(600, 33)
    want = exact(biped.evaluate_many(params, CONFIG))
    assert any(r["branch"].startswith("eq") for r in want)
    assert not workers(), "the undisturbed call's workers ended with it"

    th, box = in_thread(params)
    killed, seen = [], set()
    while th.is_alive() and len(killed) < 6:
        pid = stable_worker(killed)
        if pid is None:
            continue
        seen |= workers()
        if not signal_worker(pid, signal.SIGKILL):
            continue
        killed.append(pid)
        # A new worker before the next kill, so that no kill hits the
        # one-off child that re-runs the vector the worker died on.
        before = workers()
        t = time.monotonic()
        while th.is_alive() and time.monotonic() - t < 30:
            now = workers()
            seen |= now
            if any(w not in before and w not in killed for w in now):
                break
            time.sleep(0.002)
        time.sleep(0.02)
    th.join()
    assert len(killed) >= 3, f"only {len(killed)} kills landed while the call ran"
    assert not any(live_child(p) for p in killed)
    assert len(seen) > len(killed), f"no replacement workers: {seen}"
    assert exact(box["result"]) == want


def test_a_sigstopped_worker_costs_its_candidate_only():
    limit_ms = 1500
    params = candidates(400, 34)
    biped.set_timeout(limit_ms)
    try:
        want = exact(biped.evaluate_many(params, CONFIG, on_crash="worst"))
        assert not any(r["branch"] == "failed:crashed" for r in want)
        th, box = in_thread(params, on_crash="worst")
        pid, sent = None, False
        t = time.monotonic()
        while not sent and th.is_alive() and time.monotonic() - t < 30:
            pid = stable_worker()
            sent = pid is not None and signal_worker(pid, signal.SIGSTOP)
        assert sent, "no worker could be stopped while the call ran"
        stopped = False
        t = time.monotonic()
        while th.is_alive() and time.monotonic() - t < 5:
            st = _stat(pid)
            if st and st[1] == "T":
                stopped = True
                break
            time.sleep(0.002)
        th.join()
    finally:
        biped.set_timeout(DEFAULT_TIMEOUT_MS)
    assert stopped, f"worker {pid} never showed as stopped"
    assert not live_child(pid), f"the stopped worker {pid} is still there"
    assert box["elapsed"] >= limit_ms / 1000
    got = box["result"]
    differ = [k for k, (g, w) in enumerate(zip(exact(got), want)) if g != w]
    assert len(differ) == 1, differ
    r = got[differ[0]]
    assert r["branch"] == "failed:crashed" and r["fitness"] == -100.0
    assert r["torso_x"] is None
    assert f"timed out after {limit_ms} ms and was killed" in r["error"]
