"""`report.html` from `qsls validate --videos`, opened in headless Chromium: it loads with no
console error, every image and video it references exists and decodes (the videos play),
a screenshot shows the table at a laptop's and at a phone's width, and the page does not
scroll sideways on the phone (the table scrolls in its own box). Skipped, saying why, where
Chromium or Playwright is absent (`make setup` installs both where it can)."""
import re
import shutil
import subprocess

import numpy as np
import pytest

import browser
from conftest import QSLS

SCENARIOS = "exp-strikes,hover-force,sim-line-nodist"
HEAD = (0x24, 0x47, 0x6B)  # the table header's colour (--head in src/report.rs)
PASS = (0x1A, 0x7F, 0x37)  # a passed check's colour (--pass)


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    why = browser.missing()
    if why:
        pytest.skip(f"no browser for the report.html test: {why}")
    out = tmp_path_factory.mktemp("validation")
    r = subprocess.run([str(QSLS), "validate", "--only", SCENARIOS, "--videos", "--out", str(out)],
                       capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr
    assert "report.html" in r.stdout
    return out


def pixels(png):
    from PIL import Image

    return np.asarray(Image.open(png).convert("RGB")).astype(int)


def near(img, rgb, tol=12):
    return (np.abs(img - np.array(rgb)).max(axis=2) <= tol)


def test_every_file_the_page_references_exists(report):
    html = (report / "report.html").read_text()
    refs = re.findall(r'(?:src|href)="([^"#][^"]*)"', html)
    names = SCENARIOS.split(",")
    assert sum(r.endswith(".png") for r in refs) >= 5 * len(names)
    assert sorted(r for r in refs if r.endswith(".mp4")) == sorted(f"{n}/flight.mp4" for n in names)
    for ref in refs:
        assert (report / ref).is_file(), ref
    # the page opens on the validation table, before any run's section
    assert html.index('id="validation"') < html.index("<section")


def test_the_page_loads_in_chromium_with_no_error_and_every_image_and_video_decodes(report):
    v = browser.visit(report / "report.html", report / "laptop.png", (1366, 768))
    assert v.errors == []
    assert v.title == "qsls validation report"
    assert len(v.images) >= 15 and all(w > 0 for _, w in v.images), v.images
    assert len(v.videos) == 3
    for src, ready, error, width, duration in v.videos:
        assert error is None and ready >= 1, src
        assert width == 640, src
        assert duration == pytest.approx(8.05, abs=0.2), src  # 16 s at twice the speed


def test_a_laptop_screenshot_shows_the_table(report):
    browser.visit(report / "report.html", report / "laptop.png", (1366, 768))
    img = pixels(report / "laptop.png")
    assert img.shape[:2] == (768, 1366)
    head = near(img, HEAD)
    rows = np.flatnonzero(head.sum(axis=1) > 0.5 * 1366)  # rows mostly the header's colour
    assert rows.size >= 20, "no table header band on screen"
    top = rows[0]
    assert top < 300, "the page does not open on the table"
    # white header text on it (column names), and the body's rows below with green "passed"
    band = img[rows[0]:rows[0] + 25]
    assert near(band, (255, 255, 255), 30).sum() > 200
    below = img[top + 30:top + 160]
    assert near(below, PASS, 40).sum() > 50, "no passed check shown in the table"
    assert (below.sum(axis=2) < 200).sum() > 300, "no dark text in the table's rows"


def test_on_a_phone_the_table_scrolls_in_its_box_not_the_page(report):
    v = browser.visit(report / "report.html", report / "phone.png", (390, 844))
    assert v.errors == []
    assert v.page_width <= 390, v.page_width
    img = pixels(report / "phone.png")
    assert np.flatnonzero(near(img, HEAD).sum(axis=1) > 0.5 * 390).size >= 20


def test_the_check_fails_when_the_page_has_lost_its_files(report, tmp_path):
    # the same page without its folders: the browser visit must notice (the checks can fail)
    shutil.copy(report / "report.html", tmp_path / "report.html")
    v = browser.visit(tmp_path / "report.html", wait_video_s=2)
    assert any("failed to load" in e for e in v.errors)
    assert any(w == 0 for _, w in v.images)
