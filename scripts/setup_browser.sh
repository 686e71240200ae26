#!/usr/bin/env bash
# Idempotent: Debian's Chromium for the web view's browser tests and `ccav view --screenshot`
# (run by `./ccav test`). Prints nothing when a Chromium is already there; without root or apt
# it says so once, and the browser tests skip with that reason.
set -euo pipefail
for name in chromium chromium-browser google-chrome chrome; do
  command -v "$name" >/dev/null 2>&1 && exit 0
done
log() { printf '[ccav setup] %s\n' "$*" >&2; }
if [ "$(id -u)" != 0 ] || ! command -v apt-get >/dev/null 2>&1; then
  log "no Chromium and no root apt-get to install it: the browser tests will be skipped"
  exit 0
fi
start=$(date +%s)
log "installing Debian's chromium (browser tests, ccav view --screenshot)"
export DEBIAN_FRONTEND=noninteractive
if ! apt-get install -y -q --no-install-recommends chromium >/tmp/ccav_apt_chromium.log 2>&1; then
  apt-get update -q >>/tmp/ccav_apt_chromium.log 2>&1 || true
  apt-get install -y -q --no-install-recommends chromium >>/tmp/ccav_apt_chromium.log 2>&1 \
    || { tail -5 /tmp/ccav_apt_chromium.log >&2; log "chromium not installed: the browser tests will be skipped"; exit 0; }
fi
log "chromium installed in $(( $(date +%s) - start )) s"
