"""Open a local HTML page in headless Chromium (Debian's `chromium`, driven by Playwright) and
report what a reader would meet: console errors, script errors, failed loads, images that did
not decode, videos that would not play, and a screenshot.

By hand: `python tests/python/browser.py out/validation/report.html shot.png [WIDTHxHEIGHT]`.
"""
import os
import shutil
import sys
from dataclasses import dataclass, field
from pathlib import Path


def chromium():
    """The Chromium executable ($QSLS_CHROMIUM, else `chromium` on the PATH), or None."""
    return os.environ.get("QSLS_CHROMIUM") or shutil.which("chromium")


def missing():
    """Why the browser cannot be driven here (None when it can)."""
    if chromium() is None:
        return ("Chromium not found (no $QSLS_CHROMIUM, no `chromium` on the PATH): "
                "apt-get install chromium, or run `make setup` as root")
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        return "the Python package playwright is missing: run `make setup` (requirements.txt)"
    return None


@dataclass
class Visit:
    errors: list = field(default_factory=list)  # console errors, page errors, failed requests
    images: list = field(default_factory=list)  # (src, naturalWidth) of every <img>
    videos: list = field(default_factory=list)  # (src, readyState, error code, width, duration)
    page_width: int = 0  # the document's scroll width (CSS px)
    title: str = ""


def visit(page_path, screenshot=None, size=(1366, 768), full_page=False, wait_video_s=10.0):
    """Load `page_path` at `size` (CSS px), wait for its videos' metadata (up to
    `wait_video_s`), and return a Visit; write a PNG screenshot when asked."""
    from playwright.sync_api import sync_playwright

    url = Path(page_path).resolve().as_uri()
    v = Visit()
    with sync_playwright() as p:
        browser = p.chromium.launch(
            executable_path=chromium(),
            args=["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                  "--disable-background-networking", "--no-first-run"])
        try:
            page = browser.new_page(viewport={"width": size[0], "height": size[1]})
            page.on("console", lambda m: m.type == "error" and v.errors.append(f"console: {m.text}"))
            page.on("pageerror", lambda e: v.errors.append(f"script: {e}"))
            page.on("requestfailed", lambda r: v.errors.append(f"failed to load {r.url}"))
            page.goto(url, wait_until="load")
            try:
                page.wait_for_function(
                    "() => [...document.querySelectorAll('video')]"
                    ".every(x => x.readyState >= 1 || x.error)",
                    timeout=wait_video_s * 1000)
            except Exception as e:  # noqa: BLE001 (a timeout is reported through the videos)
                v.errors.append(f"videos not ready after {wait_video_s} s: {e}")
            v.images = page.evaluate(
                "() => [...document.images].map(i => [i.getAttribute('src'), i.naturalWidth])")
            v.videos = page.evaluate(
                "() => [...document.querySelectorAll('video')].map(x => [x.getAttribute('src'),"
                " x.readyState, x.error ? x.error.code : null, x.videoWidth, x.duration])")
            v.page_width = page.evaluate("() => document.documentElement.scrollWidth")
            v.title = page.title()
            if screenshot:
                page.screenshot(path=str(screenshot), full_page=full_page)
        finally:
            browser.close()
    return v


if __name__ == "__main__":
    why = missing()
    if why:
        sys.exit(why)
    w, h = (int(x) for x in (sys.argv[3] if len(sys.argv) > 3 else "1366x768").split("x"))
    result = visit(sys.argv[1], sys.argv[2], (w, h))
    print(result)
    sys.exit(1 if result.errors else 0)
