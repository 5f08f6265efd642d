"""Threads and signals: concurrent queries, the GIL released, Ctrl-C stopping a long call."""
import os
import signal
import subprocess
import sys
import threading
import time

import numpy as np

import voxstore


def test_queries_from_several_threads_give_the_one_at_a_time_answers(sphere_store):
    store, _ = sphere_store
    work = [(t, iso) for t in (0, 3) for iso in (40, 90, 128, 200)] * 2
    expected = {(t, iso): store.query(t, iso) for t, iso in set(work)}
    results, errors = {}, []

    def run(i, t, iso):
        try:
            results[i] = (store.query(t, iso, normals=True), store.count(t, iso)[0])
        except Exception as e:  # reported below: a thread's exception would otherwise be lost
            errors.append(e)

    threads = [threading.Thread(target=run, args=(i, t, iso)) for i, (t, iso) in enumerate(work)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert not errors
    for i, (t, iso) in enumerate(work):
        mesh, counts = results[i]
        np.testing.assert_array_equal(mesh.vertices, expected[t, iso].vertices)
        np.testing.assert_array_equal(mesh.faces, expected[t, iso].faces)
        assert counts["triangles"] == expected[t, iso].triangle_count


def test_the_gil_is_released_while_a_query_runs(tmp):
    volume = voxstore.synth("noise", (64, 64, 64), "uint8")
    store = voxstore.Store.create(os.path.join(tmp, "s.vox"))
    store.ingest(volume)
    counter = [0]
    stop = threading.Event()

    def count():
        while not stop.is_set():
            counter[0] += 1
            time.sleep(0)  # hands the GIL back, so the main thread gets it whenever it waits for it

    # With a switch interval this long the interpreter never takes the GIL from the main thread:
    # the counter only advances while the main thread has released the GIL itself.
    old = sys.getswitchinterval()
    sys.setswitchinterval(1000)
    try:
        thread = threading.Thread(target=count)
        thread.start()
        before = counter[0]
        mesh = store.query(0, 128)
        during = counter[0] - before
        before = counter[0]
        store.count(0, 100)
        during_count = counter[0] - before
        stop.set()
        thread.join()
    finally:
        sys.setswitchinterval(old)
    assert mesh.triangle_count > 0
    assert during > 0 and during_count > 0


CHILD = r"""
import os, sys, numpy as np, voxstore
store = voxstore.Store.create(sys.argv[1])
volume = np.random.default_rng(1).integers(0, 256, (512, 512, 384), dtype=np.uint8)
def progress(done, total):
    if done > 0 and not os.environ.get("TOLD"):
        os.environ["TOLD"] = "1"
        print("started", flush=True)
try:
    store.ingest(volume, timestep=0, progress=progress, threads=1)
    print("finished", flush=True)
except KeyboardInterrupt:
    print("interrupted", store.timesteps, flush=True)
"""


def test_ctrl_c_stops_a_long_ingest_and_leaves_the_store_unchanged(tmp):
    path = os.path.join(tmp, "s.vox")
    child = subprocess.Popen([sys.executable, "-c", CHILD, path], stdout=subprocess.PIPE, text=True,
                             env=dict(os.environ))
    try:
        assert child.stdout.readline().strip() == "started"
        child.send_signal(signal.SIGINT)
        out, _ = child.communicate(timeout=120)
    finally:
        child.kill()
    assert out.strip() == "interrupted []"
    # The ingest removed its unfinished files: an empty catalog and its lock are all there is.
    assert sorted(os.listdir(path)) == ["catalog.json", "catalog.lock"]
    assert voxstore.Store.open(path).timesteps == []
