#!/usr/bin/env bash
# Debian's Chromium and ChromeDriver for the browser tests of the meshcat viewer
# (tests/test_viewer.py drives them with Selenium; tests/browser.py finds them).
# Installs only what is missing, and only as root with apt-get; otherwise it says why and the
# browser tests skip with that reason. Under CI (CI=true) a failed install is an error, so a
# green run cannot hide skipped browser tests.
set -euo pipefail

have() { command -v "$1" >/dev/null 2>&1; }

if have chromium && have chromedriver; then
  echo "install_browser: $(chromium --version 2>/dev/null | head -n1) and chromedriver already installed"
  exit 0
fi

if [ "$(id -u)" != 0 ] || ! have apt-get; then
  echo "install_browser: chromium/chromedriver missing and not root with apt-get: the browser tests will be skipped" >&2
  exit 0
fi

install() {
  apt-get update -qq &&
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium chromium-driver
}

if ! install; then
  echo "install_browser: apt-get failed, retrying once" >&2
  sleep 5
  if ! install; then
    echo "install_browser: could not install chromium chromium-driver" >&2
    if [ "${CI:-}" = true ]; then exit 1; fi
    exit 0
  fi
fi
echo "install_browser: installed $(chromium --version 2>/dev/null | head -n1)"
