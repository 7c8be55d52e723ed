#!/usr/bin/env bash
# Debian's Chromium and ChromeDriver for the browser test of the meshcat animation.
# Installs only when missing and when running as root (CI); otherwise the test skips with a reason.
set -euo pipefail
if command -v chromium >/dev/null 2>&1 && command -v chromedriver >/dev/null 2>&1; then
  exit 0
fi
if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
  apt-get update
  DEBIAN_FRONTEND=noninteractive apt-get install -y chromium chromium-driver
fi
