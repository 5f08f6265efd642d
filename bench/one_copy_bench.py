#!/usr/bin/env python3
"""One copy of the data: stores of an earlier build (block files of 4³ and 8³ blocks and their spatial
indexes beside the bricks) against this build's (bricks, index and metacell map only), side by side
in one run on the same inputs.

For each volume of bench/dvr_bench.py (with its transfer function; isovalues from bench/render_bench.py):
  ingest   seconds and MB/s of input of `voxstore ingest` (default options, input uncompressed into the
           scratch folder first), bytes on disk of the store (du), and this build's bricks / map split;
  images   every render of the goal views (iso: the six views far and close; DVR: the six dvr_bench
           views, far), at each --sizes, by both builds on their own store: the EXR (RGBA + Z) files
           must be byte-identical (same writer, so equal bytes = equal pixels and depth);
  warm     median of the warm frames (`--repeat`, first frame left out) of both builds, and the ratio;
  cold     with the page cache dropped (/proc/sys/vm/drop_caches, needs root) a one-frame render: the
           whole process's seconds, and this build's bytes read from the brick files ÷ bytes of the
           blocks it needed (render --json cache.file_bytes_read / cache.bytes_read).
usage: one_copy_bench.py OLD_BUILD NEW_BUILD --data DIR [--volumes a,b] [--sizes 512,1024] [--repeats 3]
Prints Markdown tables; exits non-zero when any image differs.
"""
import argparse
import hashlib
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dvr_bench  # noqa: E402  (VOLUMES, VIEWS)
import render_bench  # noqa: E402  (VOLUMES: isovalues, VIEWS)

ISO = {name: iso for name, _, iso in render_bench.VOLUMES}


def run_json(cmd):
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def du(path):
    return int(subprocess.run(["du", "-sb", path], check=True, capture_output=True, text=True).stdout.split()[0])


def drop_caches():
    try:
        subprocess.run(["sync"], check=True)
        with open("/proc/sys/vm/drop_caches", "w") as f:
            f.write("3\n")
        return True
    except OSError:
        return False


def prepare_input(binary, data, tmp, name, rel):
    """An uncompressed input (raw or nhdr) in tmp, or None when the data file is missing."""
    if rel.startswith("synth:"):
        _, kind, dims, timestep = rel.split(":")
        raw = os.path.join(tmp, name + ".raw")
        subprocess.run([binary, "synth", "--kind", kind, "--dims", dims, "--timestep", timestep, "--out", raw],
                       check=True, capture_output=True)
        return os.path.join(tmp, name + ".nhdr")
    source = os.path.join(data, rel)
    if not os.path.exists(source):
        return None
    raw = os.path.join(tmp, os.path.basename(rel)[:-len(".zst")])
    subprocess.run(["zstd", "-q", "-d", "-f", source, "-o", raw], check=True)
    return raw


def render(binary, store, out, mode, view, phi, theta, size, repeat, tf=None, iso=None):
    cmd = [binary, "render", "--store", store, "--timestep", "0", "--mode", mode, "--view", view, "--phi",
           str(phi), "--theta", str(theta), "--size", f"{size}x{size}", "--out", out, "--json",
           "--repeat", str(repeat), "--cache-budget", "8G"]
    cmd += ["--tf", tf] if mode == "dvr" else ["--iso", str(iso)]
    start = time.monotonic()
    result = run_json(cmd)
    result["process_seconds"] = time.monotonic() - start
    return result


def digest(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()[:16]


def renders_of(name, tf):
    for phi, theta in render_bench.VIEWS:
        for view in ("far", "close"):
            yield ("iso", view, phi, theta, {"iso": ISO[name]})
    for phi, theta in dvr_bench.VIEWS:
        yield ("dvr", "far", phi, theta, {"tf": tf})


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("old_build")
    ap.add_argument("new_build")
    ap.add_argument("--data", required=True)
    ap.add_argument("--volumes", default=",".join(v[0] for v in dvr_bench.VOLUMES if v[0] in ISO))  # iso + DVR
    ap.add_argument("--sizes", default="512")
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    old, new = (os.path.join(b, "tools", "voxstore") for b in (args.old_build, args.new_build))
    wanted = args.volumes.split(",")
    sizes = [int(s) for s in args.sizes.split(",")]
    ingest_rows, image_rows, cold_rows = [], [], []
    differ = 0
    tmp = tempfile.mkdtemp(prefix="one-copy-")
    try:
        for name, rel, _, points, _ in (v for v in dvr_bench.VOLUMES if v[0] in wanted):
            source = prepare_input(new, args.data, tmp, name, rel)
            if source is None:
                print(f"(skipped {name}: not in {args.data})")
                continue
            tf = os.path.join(tmp, name + ".tf.json")
            with open(tf, "w") as f:
                json.dump({"type": "1d", "points": points}, f)
            input_bytes = os.path.getsize(source if source.endswith(".raw") else source[:-5] + ".raw")
            stores = {}
            for label, binary in (("old", old), ("new", new)):
                store = os.path.join(tmp, f"{name}.{label}")
                r = run_json([binary, "ingest", "--input", source, "--store", store, "--json"])
                stores[label] = store
                ingest_rows.append((name, label, r["seconds"], input_bytes / 1e6 / r["seconds"], du(store)))
            info = run_json([new, "info", "--store", stores["new"], "--json"])["timesteps"][0]
            ingest_rows[-1] += (info["files"]["bricks"], info["files"]["metacells"], input_bytes)
            for size in sizes:
                warm = {"old": [], "new": []}
                for mode, view, phi, theta, extra in renders_of(name, tf):
                    hashes = {}
                    for label, binary in (("old", old), ("new", new)):
                        out = os.path.join(tmp, f"{label}.exr")
                        r = render(binary, stores[label], out, mode, view, phi, theta, size, 1 + args.repeats,
                                   **extra)
                        warm[label].append(statistics.median(r["frame_seconds"][1:]))
                        hashes[label] = digest(out)
                    if hashes["old"] != hashes["new"]:
                        differ += 1
                        print(f"DIFFERENT: {name} {mode} {view} {phi} {theta} {size}: {hashes}")
                    image_rows.append((name, size, mode, view, phi, theta, hashes["new"], hashes["old"] == hashes["new"],
                                       warm["old"][-1], warm["new"][-1]))
            for mode, view, extra in (("iso", "far", {"iso": ISO[name]}), ("iso", "close", {"iso": ISO[name]}),
                                      ("dvr", "far", {"tf": tf})):
                row = [name, mode, view]
                for label, binary in (("old", old), ("new", new)):
                    if not drop_caches():
                        row += [None, None]
                        continue
                    r = render(binary, stores[label], os.path.join(tmp, "cold.exr"), mode, view, 45, 22.5,
                               sizes[-1], 1, **extra)
                    cache = r["cache"]
                    row += [r["process_seconds"], cache.get("file_bytes_read", cache["bytes_read"]) /
                            max(1, cache["bytes_read"])]
                cold_rows.append(row)
            for store in stores.values():
                shutil.rmtree(store)
            for f in os.listdir(tmp):
                if f.endswith(".raw"):
                    os.remove(os.path.join(tmp, f))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)

    print("\n| volume | build | ingest s | MB/s of input | store bytes | × raw | bricks | metacell map | store ÷ bricks |")
    print("|---|---|---|---|---|---|---|---|---|")
    for row in ingest_rows:
        if len(row) == 5:
            old_row = row
            continue
        name, _, s, mbps, total, bricks, mapped, raw = row
        print(f"| {name} | old | {old_row[2]:.2f} | {old_row[3]:.0f} | {old_row[4]:,} | {old_row[4] / raw:.2f} | | | |")
        print(f"| {name} | new | {s:.2f} | {mbps:.0f} | {total:,} | {total / raw:.2f} | {bricks:,} | {mapped:,} | "
              f"{total / bricks:.3f} |")
    print("\n| volume | size | mode | view | phi | theta | EXR sha256 | same | warm old s | warm new s | new/old |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for name, size, mode, view, phi, theta, h, same, wo, wn in image_rows:
        print(f"| {name} | {size} | {mode} | {view} | {phi} | {theta} | {h} | {'yes' if same else 'NO'} | {wo:.4f} | "
              f"{wn:.4f} | {wn / wo:.2f} |")
    print("\n| volume | mode | view | cold old process s | old read ÷ needed | cold new process s | new read ÷ needed | new/old s |")
    print("|---|---|---|---|---|---|---|---|")
    for name, mode, view, so, ro, sn, rn in cold_rows:
        if so is None:
            print(f"| {name} | {mode} | {view} | (page cache not dropped: not root) | | | | |")
            continue
        print(f"| {name} | {mode} | {view} | {so:.3f} | {ro:.2f} | {sn:.3f} | {rn:.2f} | {sn / so:.2f} |")
    print(f"\nimages that differ: {differ} of {len(image_rows)}")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
