"""Frames out: equal to the CLI's PNG and EXR pixel for pixel, warm caches, zero-copy, errors, GIL."""
import gc
import json
import math
import os
import sys
import threading
import time

import numpy as np
import pytest

import voxstore
from conftest import cli, write_raw

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "bench"))
import png_pixels  # noqa: E402

TF = {"type": "1d", "points": [[60, 0.2, 0.4, 1, 0], [140, 1, 0.8, 0.5, 0.08], [220, 1, 1, 1, 0.6]]}


def read_png_rgba(path):
    """The H x W x 4 uint8 pixels of the CLI's PNG, decoded by bench/png_pixels.py (zlib and the PNG
    row filters, independent of libpng)."""
    width, height, rows = png_pixels.read_rgba(path)
    return np.frombuffer(bytes(rows), np.uint8).reshape(height, width, 4)


@pytest.fixture
def stores(tmp):
    """The same uint8 volume in a store of the module's and one of the CLI's."""
    volume = np.asarray(voxstore.synth("marschner-lobb", (40, 36, 32), "uint8"))
    cli_path = os.path.join(tmp, "cli.vox")
    cli("ingest", "--store", cli_path, "--input", write_raw(tmp, "ml", volume), "--timestep", 2)
    store = voxstore.Store.create(os.path.join(tmp, "ours.vox"))
    store.ingest(volume, timestep=2)
    return store, cli_path


def cli_frame(tmp, cli_path, name, *args):
    """The CLI's PNG pixels and EXR bytes of one render."""
    png, exr = os.path.join(tmp, name + ".png"), os.path.join(tmp, name + ".exr")
    for out in (png, exr):
        cli("render", "--store", cli_path, "--timestep", 2, "--out", out, *args)
    with open(exr, "rb") as f:
        return read_png_rgba(png), f.read()


def exr_bytes(tmp, frame, name):
    path = os.path.join(tmp, name + ".exr")
    frame.save(path)
    with open(path, "rb") as f:
        return f.read()


@pytest.mark.parametrize("view", ["far", "close"])
def test_an_isosurface_frame_equals_the_cli_images(tmp, stores, view):
    store, cli_path = stores
    frame = store.render(2, iso=120, view=view, phi=60, theta=30, size=(48, 40))
    rgba, exr = cli_frame(tmp, cli_path, "iso", "--iso", 120, "--view", view, "--phi", 60, "--theta", 30,
                          "--size", "48x40")
    assert frame.rgba.shape == (40, 48, 4) and frame.rgba.dtype == np.uint8
    assert frame.depth.shape == (40, 48) and frame.depth.dtype == np.float32
    np.testing.assert_array_equal(frame.rgba, rgba)
    assert exr_bytes(tmp, frame, "ours") == exr  # linear RGBA and Z too
    hit = np.isfinite(frame.depth)
    assert hit.any() and (view == "close" or not hit.all())  # the close view is all surface
    assert (frame.rgba[..., 3][~hit] == 0).all()
    assert frame.stats["mode"] == "iso" and frame.stats["width"] == 48


@pytest.mark.parametrize("tf", ["preset:rmi", "dict", "file"])
def test_a_dvr_frame_equals_the_cli_images(tmp, stores, tf):
    store, cli_path = stores
    path = os.path.join(tmp, "tf.json")
    with open(path, "w") as f:
        json.dump(TF, f)
    ours = {"preset:rmi": "preset:rmi", "dict": TF, "file": path}[tf]
    theirs = "preset:rmi" if tf == "preset:rmi" else path
    frame = store.render(2, mode="dvr", tf=ours, size=(48, 40), step=0.7, shading=True)
    rgba, exr = cli_frame(tmp, cli_path, "dvr", "--mode", "dvr", "--tf", theirs, "--view", "far", "--size", "48x40",
                          "--step", 0.7, "--shading")
    np.testing.assert_array_equal(frame.rgba, rgba)
    assert exr_bytes(tmp, frame, "ours") == exr
    assert frame.stats["composition_steps"] > 0


def test_a_camera_dict_renders_as_the_cli_camera_file(tmp, stores):
    store, cli_path = stores
    camera = {"eye": [70, -40, 50], "center": [20, 18, 15], "up": [0, 0, 1], "fovy_deg": 25, "width": 40,
              "height": 30}
    path = os.path.join(tmp, "camera.json")
    with open(path, "w") as f:
        json.dump(camera, f)
    frame = store.render(2, iso=90, camera=camera)
    rgba, _ = cli_frame(tmp, cli_path, "cam", "--iso", 90, "--camera", path)
    np.testing.assert_array_equal(frame.rgba, rgba)
    assert store.render(2, iso=90, camera=camera, size=(20, 15)).rgba.shape == (15, 20, 4)


def test_a_renderer_keeps_its_blocks_between_frames(stores):
    store, _ = stores
    renderer = voxstore.Renderer(store, 2, memory_budget=64 << 20)
    first = renderer.render(iso=120, size=(48, 40))
    second = renderer.render(iso=120, size=(48, 40))
    assert first.stats["cache"]["misses"] + first.stats["cache"]["prefetched"] > 0
    # Every block the first frame's rays used stayed cached (the first frame's prefetch may still be
    # finishing its last batch, so only the rays' misses are certain to be zero).
    assert second.stats["cache"]["misses"] == 0 and second.stats["cache"]["hits"] > 0
    np.testing.assert_array_equal(first.rgba, second.rgba)
    dvr = renderer.render(mode="dvr", tf="preset:rmi", size=(48, 40))
    assert dvr.stats["cache"]["resident_bytes"] <= 64 << 20


def test_frame_arrays_are_views_that_outlive_the_renderer_and_store(stores):
    store, _ = stores
    renderer = voxstore.Renderer(store, 2)
    frame = renderer.render(iso=120, size=(48, 40))
    copy = frame.rgba.copy(), frame.depth.copy()
    assert not frame.rgba.flags.owndata and not frame.depth.flags.owndata
    del renderer
    store.close()
    gc.collect()
    np.testing.assert_array_equal(frame.rgba, copy[0])
    np.testing.assert_array_equal(frame.depth, copy[1])


def test_bad_arguments_raise(stores):
    store, _ = stores
    with pytest.raises(voxstore.InvalidArgumentError, match="isovalue 300: outside the range of uint8"):
        store.render(2, iso=300)
    with pytest.raises(voxstore.InvalidArgumentError):
        store.render(2, iso=math.nan)
    with pytest.raises(voxstore.InvalidArgumentError, match="iso: required"):
        store.render(2)
    with pytest.raises(voxstore.InvalidArgumentError, match="mode 'mip'"):
        store.render(2, mode="mip", iso=1)
    with pytest.raises(voxstore.InvalidArgumentError, match="tf: required"):
        store.render(2, mode="dvr")
    with pytest.raises(voxstore.InvalidArgumentError):
        store.render(2, mode="dvr", tf={"type": "1d", "points": "nope"})
    with pytest.raises(voxstore.NotFoundError):
        store.render(2, mode="dvr", tf="preset:nope")
    with pytest.raises(voxstore.InvalidArgumentError, match="view 'side'"):
        store.render(2, iso=1, view="side")
    with pytest.raises(voxstore.InvalidArgumentError, match=r"size \(0, 10\)"):
        store.render(2, iso=1, size=(0, 10))
    with pytest.raises(voxstore.InvalidArgumentError, match="block size 5"):
        store.render(2, iso=1, block=5)
    with pytest.raises(voxstore.NotFoundError, match="no time step 7"):
        voxstore.Renderer(store, 7)
    store.close()
    with pytest.raises(voxstore.InvalidArgumentError, match="closed"):
        store.render(2, iso=1)


def test_the_gil_is_released_while_a_frame_renders(stores):
    store, _ = stores
    renderer = voxstore.Renderer(store, 2)
    counter, stop = [0], threading.Event()

    def count():
        while not stop.is_set():
            counter[0] += 1
            time.sleep(0)

    old = sys.getswitchinterval()
    sys.setswitchinterval(1000)  # the counter advances only while the main thread released the GIL
    try:
        thread = threading.Thread(target=count)
        thread.start()
        before = counter[0]
        frame = renderer.render(mode="dvr", tf="preset:rmi", size=(256, 256), k=0)
        during = counter[0] - before
        stop.set()
        thread.join()
    finally:
        sys.setswitchinterval(old)
    assert frame.stats["rays"] > 0
    assert during > 0


def test_frames_from_several_threads_equal_one_at_a_time(stores):
    store, _ = stores
    renderer = voxstore.Renderer(store, 2)
    work = [dict(iso=120, size=(48, 40)), dict(mode="dvr", tf="preset:rmi", size=(48, 40), view="close")] * 3
    expected = [renderer.render(**w).rgba.copy() for w in work[:2]]
    results, errors = {}, []

    def run(i, w):
        try:
            results[i] = renderer.render(threads=1, **w).rgba
        except Exception as e:  # reported below
            errors.append(e)

    threads = [threading.Thread(target=run, args=(i, w)) for i, w in enumerate(work)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    for i in range(len(work)):
        np.testing.assert_array_equal(results[i], expected[i % 2])
