"""Arrays in: every sample type read in place, the arrays ingest refuses, paths, memmaps."""
import os

import numpy as np
import pytest

import voxstore
from conftest import cli, cli_json, read_ply, sphere, write_raw

DTYPES = [np.uint8, np.uint16, np.int16, np.float32]


@pytest.mark.parametrize("dtype", DTYPES)
def test_every_dtype_gives_the_store_and_mesh_the_cli_makes_of_the_same_samples(tmp, dtype):
    volume = sphere((17, 14, 12), dtype)
    ours = voxstore.Store.create(os.path.join(tmp, "ours.vox"))
    result = ours.ingest(volume, timestep=2)
    assert result["timestep"] == 2 and result["input_bytes"] == volume.nbytes
    raw = write_raw(tmp, "sphere", volume)
    cli("ingest", "--store", os.path.join(tmp, "cli.vox"), "--input", raw, "--timestep", 2)

    info = ours.info()
    theirs = cli_json("info", "--store", os.path.join(tmp, "cli.vox"), "--json")
    assert info["dims"] == [12, 14, 17] and info["type"] == np.dtype(dtype).name
    for key in ("dims", "type", "spacing", "metacell_size", "compression"):
        assert info[key] == theirs[key]
    for key in ("metacells", "distinct_intervals", "distinct_endpoints", "raw_bytes", "record_bytes"):
        assert info["timesteps"][0][key] == theirs["timesteps"][0][key]

    iso = float(volume.mean())
    mesh = ours.query(2, iso)
    ply = os.path.join(tmp, "cli.ply")
    cli("query", "--store", os.path.join(tmp, "cli.vox"), "--timestep", 2, "--iso", repr(iso), "--out", ply)
    vertices, faces, _ = read_ply(ply)
    assert len(faces) > 0
    np.testing.assert_array_equal(mesh.vertices, vertices)
    np.testing.assert_array_equal(mesh.faces, faces)


def test_the_array_is_read_in_place_and_left_unchanged(tmp):
    volume = sphere((10, 10, 10), np.int16)
    before = volume.copy()
    volume.setflags(write=False)  # a read-only array (a np.memmap opened 'r') is fine
    voxstore.Store.create(os.path.join(tmp, "s.vox")).ingest(volume)
    np.testing.assert_array_equal(volume, before)


@pytest.mark.parametrize(
    "make, message",
    [
        (lambda v: v[:, :, ::2], "array is not C-contiguous: ingest reads it in place (pass np.ascontiguousarray(a) to copy it)"),
        (lambda v: np.asfortranarray(v), "array is not C-contiguous"),
        (lambda v: v[0], "array of 2 dimensions: expected 3, indexed (z, y, x)"),
        (lambda v: v[None], "array of 4 dimensions: expected 3, indexed (z, y, x)"),
        (lambda v: v.astype(np.int32), "array of dtype int32: expected uint8, uint16, int16 or float32 (native byte order)"),
        (lambda v: v.astype(np.float64), "array of dtype float64"),
        (lambda v: v.astype(">u2"), "array of dtype >u2"),
        (lambda v: v[:1], "array (x, y, z): dimensions 10x10x1 must each be at least 2"),
    ],
)
def test_arrays_it_cannot_read_in_place_are_refused_with_one_line(tmp, make, message):
    store = voxstore.Store.create(os.path.join(tmp, "s.vox"))
    with pytest.raises(voxstore.InvalidArgumentError) as error:
        store.ingest(make(sphere((10, 10, 10), np.uint8)))
    assert str(error.value).startswith(message) and "\n" not in str(error.value)
    assert isinstance(error.value, ValueError) and isinstance(error.value, voxstore.Error)
    assert not os.path.exists(os.path.join(tmp, "s.vox", "catalog.json"))


def test_other_sources_and_arguments_are_refused(tmp):
    store = voxstore.Store.create(os.path.join(tmp, "s.vox"))
    with pytest.raises(TypeError, match="source must be a numpy array"):
        store.ingest([[[1, 2], [3, 4]], [[5, 6], [7, 8]]])
    volume = sphere((10, 10, 10), np.uint8)
    with pytest.raises(voxstore.InvalidArgumentError, match="compress 'lz4': expected none or zstd"):
        store.ingest(volume, compress="lz4")
    with pytest.raises(voxstore.InvalidArgumentError, match="timestep -1"):
        store.ingest(volume, timestep=-1)
    with pytest.raises(voxstore.NotFoundError):
        store.ingest(os.path.join(tmp, "missing_4x4x4_uint8.raw"))
    with pytest.raises(TypeError):
        store.ingest(volume, timestep="zero")
    assert store.timesteps == []


def test_a_path_is_read_as_the_cli_reads_it(tmp):
    volume = sphere((12, 11, 10), np.uint16)
    raw = write_raw(tmp, "v", volume)
    store = voxstore.Store.create(os.path.join(tmp, "s.vox"))
    store.ingest(raw, timestep=1, compress="zstd", metacell_size=4)
    info = store.info()
    assert info["compression"] == "zstd" and info["metacell_size"] == 4 and store.timesteps == [1]
    assert store.count(1, 30000.0)[0]["triangles"] == store.query(1, 30000.0).triangle_count > 0


def test_progress_is_reported_and_raising_from_it_cancels_leaving_the_store_unchanged(tmp):
    store = voxstore.Store.create(os.path.join(tmp, "s.vox"))
    # Large enough that the ingest is still running when the first progress call comes.
    volume = np.random.default_rng(2).integers(0, 256, (128, 256, 256), dtype=np.uint8)
    seen = []
    store.ingest(volume, timestep=0, progress=lambda done, total: seen.append((done, total)))
    assert seen and seen[-1][0] == seen[-1][1] > 0

    class Stop(Exception):
        pass

    def stop(done, total):
        raise Stop()

    with pytest.raises(Stop):
        store.ingest(volume[::-1].copy(), timestep=1, progress=stop, threads=1)
    assert store.timesteps == [0]
    store.verify()


def rss_anon_bytes():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("RssAnon:"):
                return int(line.split()[1]) * 1024
    raise AssertionError("no RssAnon in /proc/self/status")


def test_a_memmap_larger_than_the_budget_is_ingested_within_the_budget(tmp):
    shape = (384, 256, 256)  # 48 MiB of uint16: twice the budget
    budget = 24 << 20
    path = os.path.join(tmp, "big.u16")
    out = np.memmap(path, dtype=np.uint16, mode="w+", shape=shape)
    ramp = np.arange(shape[2], dtype=np.uint16) * 200
    for z in range(shape[0]):
        out[z] = ramp[None, :] + np.uint16(z * 3)
    out.flush()
    del out
    volume = np.memmap(path, dtype=np.uint16, mode="r", shape=shape)
    base = rss_anon_bytes()
    peak = [base]
    store = voxstore.Store.create(os.path.join(tmp, "s.vox"))
    result = store.ingest(volume, memory_budget=budget,
                          progress=lambda done, total: peak.append(rss_anon_bytes()))
    assert result["external"]  # the records did not fit the budget: sorted through bucket files
    assert len(peak) > 2
    # A copy of the array would add 48 MiB of anonymous memory; the ingest stays within its budget.
    assert max(peak) - base < budget, (max(peak) - base) >> 20
    assert store.count(0, 20000.0)[0]["triangles"] > 0


def test_spacing_is_recorded_and_checked(tmp):
    store = voxstore.Store.create(os.path.join(tmp, "s.vox"))
    store.ingest(sphere((6, 5, 4), np.uint8), spacing=(0.5, 1, 2.25))
    assert store.info()["spacing"] == [0.5, 1.0, 2.25]
    with pytest.raises(voxstore.InvalidArgumentError, match=r"spacing: expected \(x, y, z\)"):
        store.ingest(sphere((6, 5, 4), np.uint8), spacing=(1, 2))
    with pytest.raises(TypeError, match="spacing: expected numbers"):
        store.ingest(sphere((6, 5, 4), np.uint8), spacing=("a", 1, 1))


@pytest.mark.parametrize("dtype", ["uint8", "int16", "float32"])
def test_the_histogram_recorded_at_ingest_counts_every_voxel_as_numpy_does(tmp, dtype):
    volume = np.asarray(voxstore.synth("marschner-lobb", (20, 18, 17), dtype))
    store = voxstore.Store.create(os.path.join(tmp, "h.vox"))
    store.ingest(volume, timestep=3)
    h = store.histogram(3)
    assert h["counts"].dtype == np.uint64 and h["bins"] == len(h["counts"])
    assert h["min"] == volume.min() and h["max"] == volume.max()
    # Bin i holds min(bins - 1, floor((v - bin_lo) / bin_width)) (voxstore/store.h), by numpy.
    v = volume.astype(np.float64).ravel()
    bins = np.zeros_like(v, dtype=np.int64) if h["bin_width"] == 0 else np.minimum(
        h["bins"] - 1, np.floor((v - h["bin_lo"]) / h["bin_width"]).astype(np.int64))
    np.testing.assert_array_equal(h["counts"], np.bincount(bins, minlength=h["bins"]))
    cli_h = cli_json("info", "--store", store.path, "--histogram", "--json")["timesteps"][0]["histogram"]
    assert cli_h["counts"] == h["counts"].tolist() and cli_h["bin_width"] == h["bin_width"]
    with pytest.raises(voxstore.NotFoundError):
        store.histogram(4)
