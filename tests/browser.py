"""Find and launch a local headless Chromium for the viewer tests (never downloads a browser).

The browser is the Debian ``chromium`` package (``/usr/bin/chromium``) driven through Selenium
and Debian's ``chromium-driver`` (``/usr/bin/chromedriver``); ``.ci/install_browser.sh``
installs both. ``SPM_VIB_CHROMIUM`` and ``SPM_VIB_CHROMEDRIVER`` override the paths.
:func:`find_browser` says why no browser can be used, so a test can skip with that reason.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from collections.abc import Iterator
from dataclasses import dataclass

__all__ = ["CHROMIUM_FLAGS", "Browser", "find_browser", "launch"]

#: Flags of every launch: headless, no sandbox (root in CI), software WebGL, no network chatter.
CHROMIUM_FLAGS: tuple[str, ...] = (
    "--headless=new",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--no-default-browser-check",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-dev-shm-usage",
    "--use-gl=angle",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--allow-file-access-from-files",
)

_CHROMIUM_CANDIDATES = ("/usr/bin/chromium", "/usr/bin/chromium-browser", "chromium", "chromium-browser")
_DRIVER_CANDIDATES = ("/usr/bin/chromedriver", "/usr/lib/chromium/chromedriver", "chromedriver")


@dataclass(frozen=True)
class Browser:
    """Paths of a usable Chromium and its driver."""

    chromium: str
    chromedriver: str


def _first_executable(env: str, candidates: tuple[str, ...]) -> str | None:
    chosen = os.environ.get(env)
    for candidate in (chosen,) if chosen else candidates:
        path = shutil.which(candidate) if candidate else None
        if path and os.access(path, os.X_OK):
            return path
    return None


def find_browser() -> tuple[Browser | None, str]:
    """``(Browser, "")`` or ``(None, reason)``."""
    try:
        import selenium  # noqa: F401
    except ImportError:
        return None, "the Python package 'selenium' is not installed (pip install selenium)"
    chromium = _first_executable("SPM_VIB_CHROMIUM", _CHROMIUM_CANDIDATES)
    if chromium is None:
        return None, "no Chromium found (/usr/bin/chromium; run .ci/install_browser.sh or set SPM_VIB_CHROMIUM)"
    driver = _first_executable("SPM_VIB_CHROMEDRIVER", _DRIVER_CANDIDATES)
    if driver is None:
        return None, "no chromedriver found (/usr/bin/chromedriver, Debian package chromium-driver; or set SPM_VIB_CHROMEDRIVER)"
    return Browser(chromium, driver), ""


@contextlib.contextmanager
def launch(browser: Browser, width: int = 960, height: int = 720) -> Iterator:
    """A Selenium Chrome driver on a fresh profile; quit (browser and driver ended) on exit."""
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    # Selenium Manager must not look for (or download) a driver or a browser.
    os.environ.setdefault("SE_OFFLINE", "true")
    os.environ.setdefault("SE_AVOID_STATS", "true")
    with tempfile.TemporaryDirectory(prefix="spm_vib_chromium_") as profile:
        options = webdriver.ChromeOptions()
        options.binary_location = browser.chromium
        for flag in CHROMIUM_FLAGS:
            options.add_argument(flag)
        options.add_argument(f"--user-data-dir={profile}")
        options.add_argument(f"--window-size={width},{height}")
        service = Service(executable_path=browser.chromedriver)
        driver = webdriver.Chrome(service=service, options=options)
        try:
            driver.set_page_load_timeout(60)
            yield driver
        finally:
            driver.quit()
