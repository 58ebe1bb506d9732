#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The browser check of report.html (CTest label "browser").

Makes a small report with the real binary (`glassgrind simulate`), opens its
report.html in headless Chromium through chromedriver (Debian 12's chromium,
chromium-driver and python3-selenium; scripts/setup-debian.sh installs them)
and checks, from the DOM, that every <img> has loaded (complete, its natural
size that of the PNG file it embeds), that there is one per page file of the
folder, that every table has rows and no empty cell, that nothing was
fetched (no resource entries: the pages are data: URIs) and that every link
names a file of the folder; and, from screenshots, that the page and its
first and last image are not blank. Then it spoils a copy of the file (one
image's bytes, one table's rows) and requires the same check to find both
faults: a check that cannot fail proves nothing.

Usage: check_report_html.py GLASSGRIND SCRATCH_DIR
The scenario is a 200 x 120 mm plate under two strategies with two
expectations (one met, one missed, so that both show), written into
SCRATCH_DIR. Run with Debian's /usr/bin/python3 (the one that has
python3-selenium).
"""
import io
import os
import re
import shutil
import struct
import subprocess
import sys
import time
import urllib.parse

CHROMIUM = "/usr/bin/chromium"
CHROMEDRIVER = "/usr/bin/chromedriver"
#: A screenshot counts as blank unless at least this share of its pixels is
#: not near-white (the title and tables alone cover more than 2 %).
MIN_INK_FRACTION = 0.02
#: A pixel is "ink" when some channel is below this (0-255).
INK_LEVEL = 200
PLATE_NGC = "G21 G90 G17\nG0 X0 Y0\nG1 X200 Y0 F3600\nG1 X200 Y120\nG1 X0 Y120\nG1 X0 Y0\nM2\n"
#: A name with markup in it: report.html must show it as text.
PLATE_SCENARIO = """name = "plate <i>&</i>"
[part]
program = "plate.ngc"
[wheel]
radius_mm = 75
[process]
depth_mm = 0.13
[machine]
v_max_mm_per_min = 3600
accel_x_mm_per_s2 = 50
accel_y_mm_per_s2 = 50
[planner]
strategies = ["four-arc", "pivot"]
[expect]
"runs.four-arc.summary.convex_corners" = { value = 4, abs = 0.5 }
"runs.pivot.summary.tip_contact_length_mm" = { max = 0 }
"""
#: Seconds chromium may take to load the page (it is local; ~1 s is usual).
PAGE_LOAD_TIMEOUT_S = 30

try:
    from PIL import Image
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    from selenium.webdriver.common.by import By
except ImportError as e:  # a clear message, not a traceback
    sys.exit(f"browser check: {e}: install python3-selenium and python3-pil (scripts/setup-debian.sh) "
             "and run this with Debian's /usr/bin/python3")


def png_size(path):
    """(width, height) from a PNG file's IHDR chunk."""
    with open(path, "rb") as f:
        head = f.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        raise ValueError(f"{path} is not a PNG file")
    return struct.unpack(">II", head[16:24])


def ink_fraction(png_bytes):
    """Share of the pixels of a PNG screenshot that are not near-white."""
    img = Image.open(io.BytesIO(png_bytes)).convert("L")
    hist = img.histogram()
    return sum(hist[:INK_LEVEL]) / float(img.width * img.height)


#: Run in the page: what the check needs of the DOM (the page has no script of its own).
DOM_PROBE = """
const imgs = Array.from(document.images).map(i => ({
  figure: i.closest('figure') ? i.closest('figure').id : '',
  complete: i.complete, width: i.naturalWidth, height: i.naturalHeight,
  data_uri: i.getAttribute('src').startsWith('data:image/png;base64,')}));
const tables = Array.from(document.querySelectorAll('table')).map(t => ({
  id: t.id, header: t.tHead ? t.tHead.rows[0].cells.length : 0,
  rows: t.tBodies.length ? t.tBodies[0].rows.length : 0,
  empty_cells: Array.from(t.querySelectorAll('td')).filter(c => c.textContent.trim() === '').length}));
const links = Array.from(document.querySelectorAll('a[href]')).map(a => a.getAttribute('href'));
return {ready: document.readyState, imgs: imgs, tables: tables, links: links,
        scripts: document.scripts.length,
        fetched: performance.getEntriesByType('resource').map(e => e.name)};
"""


def check(driver, html_path, folder, shot_path=None):
    """Every fault found in html_path (the PNG files and links are those of folder); [] when it passes.
    With shot_path, also the screenshots: of the top of the page (kept in shot_path, for a look when
    it fails) and with the first and the last page image scrolled into view."""
    faults = []
    driver.get("file://" + urllib.parse.quote(os.path.abspath(html_path)))
    dom = driver.execute_script(DOM_PROBE)
    if dom["ready"] != "complete":
        faults.append(f"document not loaded: readyState {dom['ready']}")
    pages = sorted(n for n in os.listdir(folder) if n.endswith(".png"))
    by_figure = {i["figure"]: i for i in dom["imgs"]}
    if len(dom["imgs"]) != len(pages):
        faults.append(f"{len(dom['imgs'])} images for {len(pages)} page files")
    for name in pages:
        img = by_figure.get("page-" + name)
        if img is None:
            faults.append(f"{name}: no image")
            continue
        if not img["data_uri"]:
            faults.append(f"{name}: not embedded as a data: URI")
        if not img["complete"] or img["width"] == 0:
            faults.append(f"{name}: did not load (complete {img['complete']}, naturalWidth {img['width']})")
        elif (img["width"], img["height"]) != png_size(os.path.join(folder, name)):
            faults.append(f"{name}: decoded as {img['width']} x {img['height']}, the file is "
                          f"{png_size(os.path.join(folder, name))}")
    if len(dom["tables"]) < 2:
        faults.append(f"{len(dom['tables'])} tables: expected the key numbers and the corners at least")
    for t in dom["tables"]:
        if t["rows"] == 0:
            faults.append(f"table {t['id']}: no rows")
        if t["empty_cells"]:
            faults.append(f"table {t['id']}: {t['empty_cells']} empty cells")
    if dom["scripts"]:
        faults.append(f"{dom['scripts']} <script> elements")
    if dom["fetched"]:
        faults.append(f"fetched {dom['fetched']}: the report must need nothing beyond itself")
    for href in dom["links"]:
        target = os.path.normpath(os.path.join(os.path.dirname(html_path), urllib.parse.unquote(href)))
        if not os.path.isfile(target):
            faults.append(f"link {href}: no such file")
    if shot_path is None:
        return faults
    shot = driver.get_screenshot_as_png()
    with open(shot_path, "wb") as f:
        f.write(shot)
    if ink_fraction(shot) < MIN_INK_FRACTION:
        faults.append(f"the screenshot is blank ({ink_fraction(shot):.4f} ink)")
    # the viewport with an image filling it (an element screenshot costs several seconds more)
    elements = driver.find_elements(By.CSS_SELECTOR, "figure img")
    for el in elements[:1] + elements[-1:]:
        if el.size["width"] == 0 or el.size["height"] == 0:
            faults.append("an image is laid out with no size")
            continue
        driver.execute_script("arguments[0].scrollIntoView();", el)
        ink = ink_fraction(driver.get_screenshot_as_png())
        if ink < MIN_INK_FRACTION:
            faults.append(f"a page image shows blank on screen ({ink:.4f} ink)")
    return faults


def spoil(html_path, out_path):
    """A copy of report.html with the first image's bytes replaced (still base64, not a PNG) and the
    first table's rows removed: the check must report both."""
    with open(html_path, encoding="utf-8") as f:
        text = f.read()
    text, n_img = re.subn(r'src="data:image/png;base64,[^"]*"', 'src="data:image/png;base64,bm90IGEgcG5n"',
                          text, count=1)
    text, n_tab = re.subn(r"<tbody>.*?</tbody>", "<tbody></tbody>", text, count=1, flags=re.S)
    if n_img != 1 or n_tab != 1:
        raise SystemExit("browser check: report.html has no image or no table to spoil")
    with open(out_path, "w", encoding="utf-8") as f:
        f.write(text)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    glassgrind, scratch = sys.argv[1:]
    start = time.monotonic()
    for exe in (CHROMIUM, CHROMEDRIVER):
        if not os.access(exe, os.X_OK):
            sys.exit(f"browser check: {exe} is missing: install chromium and chromium-driver "
                     "(scripts/setup-debian.sh)")
    shutil.rmtree(scratch, ignore_errors=True)
    os.makedirs(scratch)
    with open(os.path.join(scratch, "plate.ngc"), "w") as f:
        f.write(PLATE_NGC)
    scenario = os.path.join(scratch, "scenario.toml")
    with open(scenario, "w") as f:
        f.write(PLATE_SCENARIO)
    report = os.path.join(scratch, "report")
    # not --strict: the missed expectation is meant
    subprocess.run([glassgrind, "simulate", scenario, "-o", report, "--quiet"], check=True,
                   stdout=subprocess.DEVNULL)
    simulated = time.monotonic()
    html = os.path.join(report, "report.html")

    opts = webdriver.ChromeOptions()
    opts.binary_location = CHROMIUM
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                "--window-size=1700,1300", "--force-device-scale-factor=1", "--allow-file-access-from-files",
                "--user-data-dir=" + os.path.join(scratch, "profile")):
        opts.add_argument(arg)
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER, log_path=os.path.join(scratch, "chromedriver.log")),
                              options=opts)
    try:
        driver.set_page_load_timeout(PAGE_LOAD_TIMEOUT_S)
        faults = check(driver, html, report, os.path.join(scratch, "report.png"))
        # the spoilt copy beside the original, so that its links and pages are the same
        spoilt = os.path.join(report, "spoilt.html")
        spoil(html, spoilt)
        caught = check(driver, spoilt, report)  # the DOM alone: the faults are in it
        os.remove(spoilt)
    finally:
        driver.quit()
    for f in faults:
        print(f"report.html: {f}")
    expected = ["did not load", "no rows"]
    missed = [e for e in expected if not any(e in c for c in caught)]
    # and the screenshot criterion tells a blank page from the real one
    blank = io.BytesIO()
    Image.new("RGB", (1700, 1300), "white").save(blank, format="PNG")
    if ink_fraction(blank.getvalue()) >= MIN_INK_FRACTION:
        missed.append("a white screenshot")
    for m in missed:
        print(f"the check did not notice a spoilt copy's fault ('{m}'); it found: {caught}")
    if faults or missed:
        sys.exit(1)
    print(f"report.html: {len(os.listdir(report))} files, every image loaded, every table filled; "
          f"the spoilt copy was caught ({len(caught)} faults); simulate {simulated - start:.1f} s, "
          f"browser {time.monotonic() - simulated:.1f} s")


if __name__ == "__main__":
    main()
