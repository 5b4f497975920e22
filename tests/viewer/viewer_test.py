#!/usr/bin/env python3
"""seqsim view in a real browser: headless Chromium through Selenium (Debian's chromium,
chromium-driver and python3-selenium) on a generated run.

Usage: viewer_test.py SEQSIM WORK_DIR [SCREENSHOT_DIR]
Exit 77 (skipped) when Chromium, its driver or Selenium is missing.
"""
import json
import os
import shutil
import socket
import subprocess
import sys
import time
import urllib.request

import numpy as np

SKIP = 77


def run(*command):
    subprocess.run(command, check=True)


def browser():
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    options = webdriver.ChromeOptions()
    for argument in ["--headless=new", "--no-sandbox", "--disable-dev-shm-usage", "--window-size=1400,1500",
                     # WebGL without a GPU: Chromium's software rasteriser.
                     "--use-angle=swiftshader", "--enable-unsafe-swiftshader"]:
        options.add_argument(argument)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(options=options, service=Service(shutil.which("chromedriver")))


def wait_for(driver, script, what, timeout=60):
    deadline = time.time() + timeout
    while time.time() < deadline:
        value = driver.execute_script(script)
        if value:
            return value
        time.sleep(0.1)
    raise AssertionError(f"timed out waiting for {what}; page errors: "
                         f"{driver.execute_script('return window.seqsimView && window.seqsimView.errors')}")


def click_cell(driver, i, j):
    from selenium.webdriver.common.action_chains import ActionChains
    canvas = driver.find_element("id", "matrix")
    x, y = driver.execute_script(f"return window.seqsimView.cellPosition({i}, {j})")
    size = canvas.size
    # Selenium 4 offsets are from the element's centre.
    ActionChains(driver).move_to_element_with_offset(canvas, int(x - size["width"] / 2), int(y - size["height"] / 2)).click().perform()


def severe(driver):
    return [entry for entry in driver.get_log("browser") if entry["level"] == "SEVERE"]


def main():
    if len(sys.argv) < 3:
        sys.stderr.write(__doc__)
        return 2
    seqsim, work = sys.argv[1], sys.argv[2]
    shots = sys.argv[3] if len(sys.argv) > 3 else os.path.join(work, "screenshots")
    try:
        import selenium  # noqa: F401
    except ImportError:
        print("SKIPPED: python3-selenium is not installed (apt-get install python3-selenium)")
        return SKIP
    if not shutil.which("chromedriver") or not (shutil.which("chromium") or shutil.which("chromium-browser")):
        print("SKIPPED: chromium or chromium-driver is not installed (apt-get install chromium chromium-driver)")
        return SKIP
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(shots, exist_ok=True)
    frames, out = os.path.join(work, "frames"), os.path.join(work, "out")
    run(seqsim, "generate", "--motion", "run-circle", "--frames", "60", "--vertices", "3000", "-o", frames, "-q")
    run(seqsim, frames, "-o", out, "-d", "d2,surface-spherical-pca", "-q")
    run(seqsim, "eval", out, "-q")
    run(seqsim, "path", out, "--walk", "80", "-q")
    run(seqsim, "view", out, "-q")
    matrices = {name: np.load(os.path.join(out, name + ".npy")) for name in ["d2", "surface-spherical-pca"]}

    driver = browser()
    try:
        driver.get("file://" + os.path.abspath(os.path.join(out, "view", "index.html")))
        wait_for(driver, "return window.seqsimView && window.seqsimView.ready", "the page")
        shown = driver.execute_script("return document.body.dataset.descriptor")
        # The page starts on the transition descriptor's matrix, else the first.
        with open(os.path.join(out, "transitions.json")) as f:
            driver_name = json.load(f)["descriptors"][0]["name"]
        assert shown == driver_name, (shown, driver_name)

        i, j = 7, 41
        click_cell(driver, i, j)
        wait_for(driver, "return document.getElementById('pair-info').dataset.drawn === '1'", "the pair's meshes")
        info = driver.find_element("id", "pair-info")
        assert (int(info.get_attribute("data-i")), int(info.get_attribute("data-j"))) == (i, j), info.text
        expected = float(matrices[shown][i, j])
        assert abs(float(info.get_attribute("data-distance")) - expected) <= 1e-6 * max(1.0, expected), (info.text, expected)
        assert f"frames {i} " in info.text and "ground truth" in info.text, info.text
        for canvas in ["mesh-a", "mesh-b"]:
            drawn = driver.execute_script(f"return window.seqsimView.drawnPixels('{canvas}')")
            assert drawn > 1000, f"{canvas} draws {drawn} non-background pixels"
        assert driver.execute_script("return window.seqsimView.drawnPixels('curve')") > 200
        driver.save_screenshot(os.path.join(shots, "viewer-pair.png"))

        # The picker switches matrices: the same cell now shows the other descriptor's distance.
        other = next(name for name in matrices if name != shown)
        from selenium.webdriver.support.ui import Select
        Select(driver.find_element("id", "descriptor")).select_by_visible_text(
            next(o.text for o in driver.find_elements("css selector", "#descriptor option") if o.text.startswith(other)))
        wait_for(driver, f"return document.body.dataset.descriptor === '{other}'", "the other descriptor")
        expected = float(matrices[other][i, j])
        assert abs(float(info.get_attribute("data-distance")) - expected) <= 1e-6 * max(1.0, expected), (info.text, expected)
        driver.save_screenshot(os.path.join(shots, "viewer-descriptor.png"))

        # A transition row selects its pair.
        rows = driver.find_elements("css selector", "#transitions tbody tr")
        if rows:
            rows[0].click()
            a, b = int(rows[0].get_attribute("data-from")), int(rows[0].get_attribute("data-to"))
            wait_for(driver, f"return document.getElementById('pair-info').dataset.i === '{a}' && "
                             f"document.getElementById('pair-info').dataset.j === '{b}'", "the transition's pair")

        # Playback advances frames, of the sequence and of the playlist.
        for source in ["sequence", "0"]:
            Select(driver.find_element("id", "play-source")).select_by_value(source)
            wait_for(driver, "return document.getElementById('play-frame').dataset.position === '0'", "playback reset")
            driver.find_element("id", "play").click()
            wait_for(driver, "return +document.getElementById('play-frame').dataset.position >= 5", "playback to advance")
            driver.find_element("id", "play").click()
            assert driver.execute_script("return window.seqsimView.drawnPixels('mesh-play')") > 1000
        driver.save_screenshot(os.path.join(shots, "viewer-playback.png"))
        assert driver.find_elements("css selector", "#scores tbody tr"), "no ROC table after eval"
        errors = severe(driver)
        assert not errors, errors
    finally:
        driver.quit()

    # A run with neighbour lists and nothing else (no eval, no transitions, no playlist): the
    # page says what is missing and still shows pairs.
    sparse = os.path.join(work, "neighbors")
    run(seqsim, frames, "-o", sparse, "-d", "d2", "--neighbors", "5", "--transition-descriptor", "d2", "-q")
    for name in ["transitions.json", "transitions.csv", "motion_graph.dot"]:
        os.remove(os.path.join(sparse, name))
    run(seqsim, "view", sparse, "-q", "--max-vertices", "1000")
    lists = np.load(os.path.join(sparse, "d2.neighbors.npy"))
    gaps = np.load(os.path.join(sparse, "d2.neighbor_distances.npy"))
    driver = browser()
    try:
        driver.get("file://" + os.path.abspath(os.path.join(sparse, "view", "index.html")))
        wait_for(driver, "return window.seqsimView && window.seqsimView.ready", "the neighbour-list page")
        i, j = 12, int(lists[12, 2])
        click_cell(driver, i, j)
        wait_for(driver, "return document.getElementById('pair-info').dataset.drawn === '1'", "the pair's meshes")
        info = driver.find_element("id", "pair-info")
        assert abs(float(info.get_attribute("data-distance")) - float(gaps[12, 2])) <= 1e-6, info.text
        assert "seqsim eval" in driver.find_element("id", "roc-panel").text
        assert "No transitions" in driver.find_element("id", "graph-summary").text
        assert driver.execute_script("return window.seqsimView.drawnPixels('mesh-a')") > 500
        vertices = driver.execute_script("return window.seqsimView.state.frameCache.get(12).positions.length / 3")
        assert 0 < vertices <= 1000, vertices
        driver.save_screenshot(os.path.join(shots, "viewer-neighbors.png"))
        errors = severe(driver)
        assert not errors, errors
    finally:
        driver.quit()

    # Not a run: a clear error naming the folder.
    failed = subprocess.run([seqsim, "view", frames], capture_output=True, text=True)
    assert failed.returncode != 0 and frames in failed.stderr, failed.stderr

    # --serve: the same page over HTTP on the loopback interface.
    server = subprocess.Popen([seqsim, "view", out, "-q", "--serve", "0"], stdout=subprocess.PIPE, text=True)
    try:
        line = server.stdout.readline()
        assert "http://127.0.0.1:" in line, line
        address = line.split("http://", 1)[1].split("/", 1)[0]
        with urllib.request.urlopen(f"http://{address}/") as response:
            assert b"seqsim view" in response.read()
        with urllib.request.urlopen(f"http://{address}/data/manifest.js") as response:
            assert response.read().startswith(b"seqsimManifest(")
        try:
            urllib.request.urlopen(f"http://{address}/../run.json")
            raise AssertionError("the server answered a path outside the page")
        except urllib.error.HTTPError as error:
            assert error.code == 404
    finally:
        server.terminate()
        server.wait(10)
    print("viewer test passed; screenshots in", shots)
    return 0


if __name__ == "__main__":
    sys.exit(main())
