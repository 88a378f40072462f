# Long calls release the GIL (another Python thread runs meanwhile; two threads computing
# windows at once get the serial answers) and stop on Ctrl-C with KeyboardInterrupt.
import os
import signal
import subprocess
import sys
import textwrap
import threading

import numpy as np

import syncseg

# A window map long enough (tens of window searches) to be inside C++ while the other
# thread counts; a count of this size cannot happen while the GIL is held by the call,
# when the counting thread gets at most a switch interval or two.
MAP_VALUES = list(np.linspace(40.0, 60.0, 6))
COUNT_WITH_THE_GIL_FREE = 1000


def test_a_long_call_lets_other_threads_run():
    started = threading.Event()
    result = {}

    def compute():
        started.set()
        result["map"] = syncseg.window_map(MAP_VALUES, axis="f")

    worker = threading.Thread(target=compute)
    worker.start()
    started.wait()
    count = 0
    while worker.is_alive():
        count += 1
    worker.join()
    assert "map" in result
    assert count > COUNT_WITH_THE_GIL_FREE


def test_two_threads_computing_windows_get_the_serial_answers():
    cases = [(0.5, 50.0), (0.8, 50.0), (0.5, 70.0), (0.8, 30.0)]
    serial = [syncseg.window(eps=e, f=f, attractor=False).stable.low.gamma for e, f in cases]
    parallel = [None] * len(cases)

    def compute(indices):
        for k in indices:
            e, f = cases[k]
            parallel[k] = syncseg.window(eps=e, f=f, attractor=False).stable.low.gamma

    threads = [threading.Thread(target=compute, args=([0, 2],)), threading.Thread(target=compute, args=([1, 3],))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert parallel == serial


def interrupted(code):
    """Runs `code` in a child python3, sends SIGINT once it prints 'started'; returns (returncode, stderr)."""
    child = subprocess.Popen([sys.executable, "-c", textwrap.dedent(code)], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True, env=dict(os.environ))
    assert child.stdout.readline().strip() == "started"
    child.send_signal(signal.SIGINT)
    # A generous bound, not a timing: without the signal checks the call runs for minutes.
    _, err = child.communicate(timeout=60)
    return child.returncode, err


def test_ctrl_c_stops_a_window_map():
    code, err = interrupted("""
        import syncseg, numpy
        print("started", flush=True)
        syncseg.window_map(list(numpy.linspace(20.0, 200.0, 5000)), axis="f")
        print("finished")
        """)
    assert code != 0
    assert "KeyboardInterrupt" in err


def test_ctrl_c_stops_a_window_during_its_attractor_level():
    # A probe step this fine makes the attractor level ~20000 basin checks, minutes of work: only
    # stopping between two checks ends it within the timeout. The signal comes once levels 1 and
    # 2 (~0.1 s) are done: the child says so from a thread, as the level starts.
    code, err = interrupted("""
        import threading, time, syncseg
        def announce():
            time.sleep(1.0)
            print("started", flush=True)
        threading.Thread(target=announce, daemon=True).start()
        syncseg.window(probe_step=1e-6, resolution=1e-6)
        print("finished")
        """)
    assert code != 0
    assert "KeyboardInterrupt" in err


def test_ctrl_c_stops_a_simulation_and_leaves_it_usable():
    code, err = interrupted("""
        import syncseg
        sim = syncseg.Simulation(beads=[200, 200], box=24.0)
        print("started", flush=True)
        try:
            sim.run_until(1e6)
        except KeyboardInterrupt:
            t = sim.time
            assert 0 < t < 1e6
            sim.run_until(t + 0.01)  # the state is consistent: it goes on
            raise
        """)
    assert code != 0
    assert "KeyboardInterrupt" in err
    assert "AssertionError" not in err
