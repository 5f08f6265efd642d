"""Checks that docs/store_format.md is enough to read a store: store_reader.py (written from the
document alone) must find the same active metacells, with the same samples, as a brute-force scan
of the raw volume, and as many as `voxstore query --json` reports; the step's metacell map must
describe the volume's metacells (ranges, held records, sub-block ranges, BONO nodes); and its
histogram and gradient ranges must be numpy's count and np.gradient's magnitudes over the volume.

usage: docs_reader_test.py VOXSTORE_BINARY WORK_DIR   (exit 77: skipped, saying why)
"""
import glob
import json
import os
import shutil
import subprocess
import sys

try:
    import numpy as np
except ImportError:
    print("skipped: python3-numpy is not installed")
    sys.exit(77)

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import store_reader  # noqa: E402

DIMS = (69, 53, 41)  # not multiples of 4 or 8: partial metacells on the +x/+y/+z faces
TIMESTEP = 3         # the step read back; step 0 is ingested too, so the catalog has two


def run(binary, *args):
    return subprocess.run([binary, *args], check=True, capture_output=True, text=True).stdout


def synth(binary, work, kind, type_name, seed):
    out = os.path.join(work, "%s_%s_%d.raw" % (kind, type_name, seed))
    run(binary, "synth", "--kind", kind, "--dims", ",".join(map(str, DIMS)), "--type", type_name,
        "--seed", str(seed), "--out", out)
    header, = glob.glob(out[:-4] + "*.nhdr")
    raw, = glob.glob(out[:-4] + "*.raw")
    volume = np.fromfile(raw, dtype=store_reader.TYPES[type_name][0]).reshape(DIMS[::-1])
    return header, volume


def metacells(volume, m):
    """(id, covered vertices, (m + 1)^3 samples) of every metacell, straight from the volume:
    metacell (a, b, c) covers vertices [m·a, min(m·a + m, n − 1)] per axis; its samples repeat the
    nearest vertex inside the volume beyond it."""
    nz, ny, nx = volume.shape
    g = [-(-(n - 1) // m) for n in (nx, ny, nz)]
    for c in range(g[2]):
        for b in range(g[1]):
            for a in range(g[0]):
                cover = volume[m * c:min(m * c + m, nz - 1) + 1, m * b:min(m * b + m, ny - 1) + 1,
                               m * a:min(m * a + m, nx - 1) + 1]
                z, y, x = (np.minimum(o + np.arange(m + 1), n - 1) for o, n in ((m * c, nz), (m * b, ny), (m * a, nx)))
                yield a + g[0] * (b + g[1] * c), cover, volume[np.ix_(z, y, x)]


def brute_force(volume, m, iso):
    """{id: samples} of the metacells with vmin < iso <= vmax."""
    return {i: samples for i, cover, samples in metacells(volume, m)
            if float(cover.min()) < iso <= float(cover.max())}


def check_map(step, metacell_map, volume, m, name):
    """The metacell map against the volume: every leaf's range, which metacells are held and where,
    their sub-block ranges, and every inner BONO node as the union of its children."""
    failures = []
    for i, cover, samples in metacells(volume, m):
        lo, hi = float(cover.min()), float(cover.max())
        if metacell_map.leaf[i] != (lo, hi):
            failures.append("%s: metacell %d has BONO range %s, the volume %s" % (name, i, metacell_map.leaf[i], (lo, hi)))
        if (i in metacell_map.location) != (lo < hi):
            failures.append("%s: metacell %d (%s) %s held" % (name, i, (lo, hi), "is" if lo == hi else "is not"))
            continue
        if lo == hi:
            continue
        record_id, _, _, record = step.decode(step.bricks.record(metacell_map.location[i]))
        if record_id != i or not np.array_equal(record, samples):
            failures.append("%s: metacell %d located at a record of metacell %d or other samples" % (name, i, record_id))
        expected = [(samples[b * k:b * k + b + 1, b * j:b * j + b + 1, b * a:b * a + b + 1].min(),
                     samples[b * k:b * k + b + 1, b * j:b * j + b + 1, b * a:b * a + b + 1].max())
                    for b in metacell_map.sizes for k in range(m // b) for j in range(m // b) for a in range(m // b)]
        if not np.array_equal(np.array(expected).reshape(-1, 2), metacell_map.sub_blocks[i]):
            failures.append("%s: metacell %d sub-block ranges differ from the volume" % (name, i))
    for node, children in metacell_map.children.items():
        union = (min(metacell_map.node_ranges[c][0] for c in children), max(metacell_map.node_ranges[c][1] for c in children))
        if metacell_map.node_ranges[node] != union:
            failures.append("%s: BONO node %d is not the union of its children" % (name, node))
    return failures


def check_summaries(catalog, volume, type_name, m, name):
    """The histogram and gradient ranges against the volume, with numpy, as the document defines them."""
    failures = []
    lo, hi, bin_lo, bin_width, counts = store_reader.read_histogram(catalog, TIMESTEP)
    v = volume.astype(np.float64)
    vmin, vmax = float(v.min()), float(v.max())
    if type_name == "uint8":
        want = (0.0, 1.0, 256)
    elif type_name == "float32":
        want = (vmin, (vmax - vmin) / 4096, 4096) if vmax > vmin else (vmin, 0.0, 1)
    else:
        width = float(np.ceil((vmax - vmin + 1) / 4096))
        want = (vmin, width, int(np.ceil((vmax - vmin + 1) / width)))
    if (lo, hi, bin_lo, bin_width, len(counts)) != (vmin, vmax) + want:
        failures.append("%s: histogram header %s, expected %s" % (name, (lo, hi, bin_lo, bin_width, len(counts)),
                                                                 (vmin, vmax) + want))
    else:
        bins = np.floor((v - bin_lo) / bin_width) if bin_width > 0 else np.zeros_like(v)
        expected = np.bincount(np.minimum(bins, len(counts) - 1).astype(np.int64).ravel(), minlength=len(counts))
        if not np.array_equal(expected, counts):
            failures.append("%s: histogram counts differ from the volume's in %d bins" %
                            (name, int(np.count_nonzero(expected != counts))))
    # np.gradient: central differences inside, one-sided at the border, per axis (z, y, x).
    gz, gy, gx = np.gradient(v)
    magnitude = np.sqrt(gx * gx + gy * gy + gz * gz).astype(np.float32)
    ranges = store_reader.read_gradient_ranges(catalog, TIMESTEP)
    if ranges is None:
        return failures  # python3-zstandard is not installed: the frame is not read
    nz, ny, nx = volume.shape
    for i, _, _ in metacells(volume, m):
        g = [-(-(n - 1) // m) for n in (nx, ny, nz)]
        a, b, c = i % g[0], i // g[0] % g[1], i // (g[0] * g[1])
        cover = magnitude[m * c:min(m * c + m, nz - 1) + 1, m * b:min(m * b + m, ny - 1) + 1,
                          m * a:min(m * a + m, nx - 1) + 1]
        if not np.allclose(ranges[i], (cover.min(), cover.max()), rtol=1e-6, atol=0):
            failures.append("%s: metacell %d has gradient range %s, the volume %s" %
                            (name, i, tuple(ranges[i]), (cover.min(), cover.max())))
            break
    return failures


def isovalues(volume):
    """Sample values (where vmin < λ <= vmax decides ties), the extremes and values between samples."""
    values = np.unique(volume)
    picks = [values[0], values[-1]] + [values[int(q * (len(values) - 1))] for q in (0.1, 0.3, 0.5, 0.7, 0.9)]
    between = [(float(values[i]) + float(values[i + 1])) / 2 for i in (len(values) // 4, len(values) // 2)]
    return sorted({float(v) for v in picks} | set(between))


def check(binary, work, kind, type_name, m, compress):
    name = "%s_%s_m%d_%s" % (kind, type_name, m, compress)
    store = os.path.join(work, name + ".store")
    shutil.rmtree(store, ignore_errors=True)
    for t, seed in ((0, 1), (TIMESTEP, 2)):
        header, volume = synth(binary, work, kind, type_name, seed)
        run(binary, "ingest", "--input", header, "--store", store, "--timestep", str(t), "--metacell-size", str(m),
            "--compress", compress)
    catalog = store_reader.Catalog(store)
    step = store_reader.Step(catalog, TIMESTEP)
    isos = isovalues(volume)
    lines = run(binary, "query", "--store", store, "--timestep", str(TIMESTEP), "--iso", ",".join(map(repr, isos)),
                "--json").splitlines()
    # One line per isovalue, in the order given (the printed λ may be rounded).
    engine = [json.loads(line) for line in lines]
    if [round(e["iso"], 3) for e in engine] != [round(iso, 3) for iso in isos]:
        return ["%s: voxstore query answered isovalues %s for %s" % (name, [e["iso"] for e in engine], isos)]
    failures = check_map(step, store_reader.MetacellMap(catalog, TIMESTEP), volume, m, name)
    failures += check_summaries(catalog, volume, type_name, m, name)
    # The catalog's statistics are what the document says they equal.
    entry, bricks = catalog.steps[TIMESTEP], step.bricks
    expected = {"metacells": bricks.record_count, "distinct_intervals": step.tree.n_intervals,
                "distinct_endpoints": step.tree.n_endpoints, "index_bytes": step.index_payload_bytes,
                "data_bytes": len(bricks.data), "raw_bytes": bricks.record_count * bricks.record_bytes,
                "record_bytes": catalog.record_bytes()}
    failures += ["%s: catalog %s is %d, expected %d" % (name, k, entry[k], v) for k, v in expected.items() if entry[k] != v]
    counts = []
    for iso, answer in zip(isos, engine):
        ours, expected = step.active(iso), brute_force(volume, m, iso)
        counts.append(len(expected))
        if sorted(ours) != sorted(expected):
            failures.append("%s iso %r: reader finds metacells %s, the volume %s" %
                            (name, iso, sorted(set(ours) ^ set(expected))[:8], len(expected)))
        elif any(not np.array_equal(ours[i], expected[i]) for i in expected):
            failures.append("%s iso %r: decoded samples differ from the volume" % (name, iso))
        if answer["active_metacells"] != len(expected):
            failures.append("%s iso %r: voxstore query counts %d active metacells, the volume %d" %
                            (name, iso, answer["active_metacells"], len(expected)))
    print("%s: %d records in %d chunks; active metacells for %s: %s" %
          (name, step.bricks.record_count, len(step.bricks.chunks), isos, counts))
    return failures


def main():
    binary, work = sys.argv[1], sys.argv[2]
    os.makedirs(work, exist_ok=True)
    if store_reader.xxhash is None:
        print("note: python3-xxhash is not installed; checksums are not verified")
    # Smooth fields (few active metacells), one with plateaus (constant metacells, not stored), noise;
    # m = 16 has sub-block ranges of two sizes in its metacell map.
    configs = [("sphere", "uint8", 8, "none"), ("rmi", "uint8", 8, "zstd"), ("marschner-lobb", "float32", 4, "none"),
               ("rmi", "uint16", 4, "zstd"), ("noise", "int16", 4, "none"), ("sphere", "uint8", 16, "zstd")]
    if store_reader.zstandard is None:
        print("note: python3-zstandard is not installed; zstd stores are not read")
        configs = [c for c in configs if c[3] == "none"]
    failures = [f for config in configs for f in check(binary, work, *config)]
    for f in failures:
        print("FAIL " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
