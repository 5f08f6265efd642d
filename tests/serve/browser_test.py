"""The page of `voxstore serve` in a real browser: headless Chromium (Debian's chromium and
chromium-driver, driven by python3-selenium) loads it from a server over a small synthetic store,
waits for the first frame, drags the canvas, moves the isovalue and time-step sliders, and checks
after each that the frame changed and shows the surface (not only background). Exit code 77 (a
skip) where Chromium, its driver or selenium is missing.

  browser_test.py VOXSTORE WORKDIR [--screenshot PATH]
"""
import os
import shutil
import subprocess
import sys
import time

SKIP = 77


def skip(why):
    print(f"browser_test: skipped: {why}")
    sys.exit(SKIP)


try:
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By
except ImportError:
    skip("python3-selenium is not installed (apt-get install chromium chromium-driver python3-selenium)")

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
DRIVER = shutil.which("chromedriver")
if not CHROMIUM or not DRIVER:
    skip("chromium or chromedriver is not installed (apt-get install chromium chromium-driver)")

# What the canvas shows: the share of pixels that are not background (black) and a coarse
# signature (grey levels of a 16 x 16 grid) to tell two frames apart.
CANVAS_PIXELS = """
const c = document.getElementById('frame');
const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
let lit = 0;
for (let i = 0; i < d.length; i += 4) if (d[i] + d[i + 1] + d[i + 2] > 30) ++lit;
const sig = [];
for (let gy = 0; gy < 16; ++gy) for (let gx = 0; gx < 16; ++gx) {
  const x = Math.floor((gx + 0.5) * c.width / 16), y = Math.floor((gy + 0.5) * c.height / 16);
  const i = 4 * (y * c.width + x);
  sig.push(d[i] + d[i + 1] + d[i + 2]);
}
return {frames: Number(c.dataset.frames || 0), lit: lit / (d.length / 4), sig: sig};
"""


def run(args, **kw):
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL, **kw)


def main():
    voxstore, work = sys.argv[1], sys.argv[2]
    screenshot = sys.argv[sys.argv.index("--screenshot") + 1] if "--screenshot" in sys.argv else None
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    run([voxstore, "synth", "--kind", "rmi", "--dims", "96,96,96", "--timesteps", "0:1", "--total-timesteps", "4",
         "--out", os.path.join(work, "rmi.raw")])
    store = os.path.join(work, "rmi.vox")
    for t in (0, 1):
        run([voxstore, "ingest", "--input", os.path.join(work, f"rmi_t{t:04d}.nhdr"), "--store", store, "--timestep", str(t)])
    server = subprocess.Popen([voxstore, "serve", "--store", store, "--port", "0"], stdout=subprocess.PIPE, text=True)
    driver = None
    try:
        line = server.stdout.readline()
        url = line[line.index("http://"):].split()[0]
        options = webdriver.ChromeOptions()
        options.binary_location = CHROMIUM
        for flag in ("--headless=new", "--no-sandbox", "--disable-gpu", "--window-size=940,760", "--disable-dev-shm-usage"):
            options.add_argument(flag)
        driver = webdriver.Chrome(service=Service(DRIVER), options=options)
        driver.set_script_timeout(30)
        driver.get(url)

        def settled(previous_frames, what):
            """Waits until a frame newer than previous_frames has arrived and none for 0.7 s."""
            deadline = time.time() + 40
            state = driver.execute_script(CANVAS_PIXELS)
            while time.time() < deadline:
                time.sleep(0.7)
                now = driver.execute_script(CANVAS_PIXELS)
                if now["frames"] > previous_frames and now["frames"] == state["frames"]:
                    return now
                state = now
            raise AssertionError(f"{what}: no new frame within 40 s (page says: {driver.find_element(By.ID, 'stats').text})")

        def check(state, before, what):
            assert state["lit"] > 0.02, f"{what}: the frame is background only ({state['lit']:.3f} lit)"
            changed = sum(abs(a - b) > 12 for a, b in zip(state["sig"], before["sig"]))
            assert changed >= 4, f"{what}: the frame did not change ({changed} of 256 samples)"
            print(f"browser_test: {what}: {100 * state['lit']:.1f}% of the canvas lit, {changed}/256 samples changed")

        first = settled(0, "first frame")
        assert first["lit"] > 0.02, f"first frame: background only ({first['lit']:.3f} lit)"
        print(f"browser_test: first frame: {100 * first['lit']:.1f}% of the canvas lit")

        canvas = driver.find_element(By.ID, "frame")
        ActionChains(driver).move_to_element(canvas).click_and_hold().move_by_offset(60, 10).move_by_offset(60, 20) \
            .release().perform()
        dragged = settled(first["frames"], "drag")
        check(dragged, first, "drag")

        driver.execute_script("const s = document.getElementById('iso'); s.value = Number(s.min) + 0.3 * (s.max - s.min);"
                              "s.dispatchEvent(new Event('input'));")
        iso = settled(dragged["frames"], "isovalue slider")
        check(iso, dragged, "isovalue slider")

        driver.execute_script("const s = document.getElementById('timestep'); s.value = 1; s.dispatchEvent(new Event('input'));")
        step = settled(iso["frames"], "time-step slider")
        check(step, iso, "time-step slider")
        if screenshot:
            driver.save_screenshot(screenshot)
            print(f"browser_test: page screenshot -> {screenshot}")
    finally:
        if driver:
            driver.quit()
        server.terminate()
        server.wait(timeout=20)
    print("browser_test: ok")


if __name__ == "__main__":
    main()
