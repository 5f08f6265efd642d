#!/usr/bin/python3
"""Load test of `voxstore serve` on loopback (bench/RESULTS.md, "serve").

Ingests a synthetic rmi volume, starts the server, and measures:
  - time to first frame: from starting the process to the first frame's bytes (cold renderer);
  - for each image size and client count: N clients, each orbiting the volume (a new camera every
    request, θ advancing 3° a frame) for --seconds through POST .../render on a kept-alive
    connection; frames/s per client and in all, latency percentiles, errors (must be 0);
  - the baseline: one `voxstore render` process per frame, same views and size (median wall time).
Prints a markdown table and the load average before and after. Bounded: every phase has its time.

  serve_load.py VOXSTORE WORKDIR [--dims 256,256,256] [--synth-timestep 200] [--seconds 10] [--sizes 512,1024]
                [--clients 1,4] [--cache-budget 256M]
"""
import argparse
import http.client
import json
import os
import shutil
import statistics
import subprocess
import sys
import threading
import time


def percentile(values, p):
    values = sorted(values)
    return values[min(len(values) - 1, int(round(p / 100 * (len(values) - 1))))]


def request_body(size, theta, iso):
    return json.dumps({"iso": iso, "view": "far", "phi": 60, "theta": theta, "width": size, "height": size,
                       "format": "auto"})


def client(port, path, size, iso, seconds, offset, out):
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=60)
    latencies, errors, theta = [], 0, offset
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        start = time.monotonic()
        conn.request("POST", path, body=request_body(size, theta, iso), headers={"Content-Type": "application/json"})
        response = conn.getresponse()
        body = response.read()
        if response.status != 200 or len(body) == 0:
            errors += 1
        latencies.append(time.monotonic() - start)
        theta += 3
    conn.close()
    out.append({"latencies": latencies, "errors": errors})


def main():
    p = argparse.ArgumentParser()
    p.add_argument("voxstore")
    p.add_argument("work")
    p.add_argument("--dims", default="256,256,256")
    p.add_argument("--synth-timestep", default="200", help="which step of the rmi run (later ones hold more structure)")
    p.add_argument("--seconds", type=float, default=10)
    p.add_argument("--sizes", default="512,1024")
    p.add_argument("--clients", default="1,4")
    p.add_argument("--cache-budget", default="256M")
    p.add_argument("--iso", type=float, default=128)
    p.add_argument("--baseline-frames", type=int, default=5)
    a = p.parse_args()
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    store = os.path.join(a.work, "rmi.vox")
    subprocess.run([a.voxstore, "synth", "--kind", "rmi", "--dims", a.dims, "--timestep", a.synth_timestep,
                    "--out", os.path.join(a.work, "rmi.raw")],
                   check=True, stdout=subprocess.DEVNULL)
    subprocess.run([a.voxstore, "ingest", "--input", os.path.join(a.work, "rmi.nhdr"), "--store", store], check=True,
                   stdout=subprocess.DEVNULL)
    info = json.loads(subprocess.run([a.voxstore, "info", "--store", store, "--json"], check=True,
                                     capture_output=True, text=True).stdout)
    print(f"serve_load: rmi {a.dims} uint8 (step {a.synth_timestep} of 270), step data {info['timesteps'][0]['data_bytes'] / 1e6:.1f} MB, "
          f"renderer cache budget {a.cache_budget}; {os.cpu_count()} cores; load before {os.getloadavg()}")

    launched = time.monotonic()
    server = subprocess.Popen([a.voxstore, "serve", "--store", store, "--port", "0", "--cache-budget", a.cache_budget],
                              stdout=subprocess.PIPE, text=True)
    try:
        line = server.stdout.readline()
        port = int(line.split("http://127.0.0.1:")[1].split("/")[0])
        path = "/api/stores/rmi.vox/steps/0/render"
        conn = http.client.HTTPConnection("127.0.0.1", port, timeout=120)
        conn.request("POST", path, body=request_body(512, 30, a.iso))
        first = conn.getresponse()
        first.read()
        first_frame = time.monotonic() - launched
        stats = json.loads(first.getheader("X-Voxstore-Stats"))
        conn.close()
        print(f"time to first frame (512², process start to bytes): {first_frame * 1000:.0f} ms "
              f"(render {stats['seconds']['total'] * 1000:.0f} ms, cold cache)")

        rows = []
        for size in [int(s) for s in a.sizes.split(",")]:
            baseline = []
            for i in range(a.baseline_frames):
                start = time.monotonic()
                subprocess.run([a.voxstore, "render", "--store", store, "--timestep", "0", "--iso", str(a.iso),
                                "--view", "far", "--phi", "60", "--theta", str(30 + 3 * i), "--size", f"{size}x{size}",
                                "--cache-budget", a.cache_budget, "--out", os.path.join(a.work, "baseline.png")],
                               check=True, stdout=subprocess.DEVNULL)
                baseline.append(time.monotonic() - start)
            baseline_fps = 1 / statistics.median(baseline)
            for n in [int(c) for c in a.clients.split(",")]:
                results = []
                threads = [threading.Thread(target=client, args=(port, path, size, a.iso, a.seconds, 30 + 90 * k, results))
                           for k in range(n)]
                for t in threads:
                    t.start()
                for t in threads:
                    t.join()
                latencies = [x for r in results for x in r["latencies"]]
                frames = len(latencies)
                fps = frames / a.seconds
                rows.append({"size": size, "clients": n, "frames": frames, "fps": fps,
                             "per_client": [len(r["latencies"]) / a.seconds for r in results],
                             "p50": percentile(latencies, 50), "p95": percentile(latencies, 95),
                             "p99": percentile(latencies, 99), "errors": sum(r["errors"] for r in results),
                             "baseline_fps": baseline_fps})
    finally:
        server.terminate()
        server.wait(timeout=30)

    print("\n| size | clients | frames/s (all) | frames/s per client | p50 ms | p95 ms | p99 ms | errors | "
          "`voxstore render` per frame, frames/s | speedup (one client) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        per = ", ".join(f"{x:.1f}" for x in r["per_client"])
        speedup = f"{r['fps'] / r['baseline_fps']:.1f}×" if r["clients"] == 1 else ""
        print(f"| {r['size']}² | {r['clients']} | {r['fps']:.1f} | {per} | {r['p50'] * 1000:.0f} | {r['p95'] * 1000:.0f} | "
              f"{r['p99'] * 1000:.0f} | {r['errors']} | {r['baseline_fps']:.2f} | {speedup} |")
    print(f"\nload after: {os.getloadavg()}")
    if any(r["errors"] for r in rows):
        sys.exit(1)


if __name__ == "__main__":
    main()
