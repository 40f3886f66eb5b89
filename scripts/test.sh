#!/usr/bin/env bash
# The README's test command: provisions headless Chromium for the replay page test
# (crates/polo-report/tests/report_chromium.rs), then runs the whole suite.
#
# Chromium: FISHPOLO_CHROMIUM=/path/to/chromium uses that binary; otherwise `chromium` on PATH or
# /usr/bin/chromium. When none is found, Debian's `chromium` is installed with apt-get if this runs as root;
# as any other user the script stops with one instruction. FISHPOLO_SKIP_BROWSER=1 skips the browser test.
set -euo pipefail
cd "$(dirname "$0")/.."

# Prints the browser to use, or nothing; always succeeds (the callers run under `set -e`).
find_chromium() {
    if [ -n "${FISHPOLO_CHROMIUM:-}" ]; then
        if [ -x "$FISHPOLO_CHROMIUM" ]; then echo "$FISHPOLO_CHROMIUM"; fi
    elif [ -x "$(command -v chromium 2>/dev/null)" ]; then
        command -v chromium
    elif [ -x /usr/bin/chromium ]; then
        echo /usr/bin/chromium
    fi
    return 0
}

provision_chromium() {
    if [ "${FISHPOLO_SKIP_BROWSER:-}" = "1" ]; then
        echo "== FISHPOLO_SKIP_BROWSER=1: the replay page test is skipped"
        return
    fi
    local browser
    browser="$(find_chromium)"
    if [ -z "$browser" ] && [ -z "${FISHPOLO_CHROMIUM:-}" ] && [ "$(id -u)" -eq 0 ]; then
        echo "== installing Debian's chromium for the replay page test"
        export DEBIAN_FRONTEND=noninteractive
        apt-get update
        apt-get install -y --no-install-recommends chromium fonts-dejavu-core
        browser="$(find_chromium)"
    fi
    if [ -z "$browser" ]; then
        echo "error: headless Chromium not found${FISHPOLO_CHROMIUM:+ at FISHPOLO_CHROMIUM=$FISHPOLO_CHROMIUM}." \
            "Install it (sudo apt-get install --no-install-recommends chromium fonts-dejavu-core," \
            "or run this script as root), or set FISHPOLO_CHROMIUM=/path/to/chromium," \
            "or set FISHPOLO_SKIP_BROWSER=1 to skip the replay page test." >&2
        exit 2
    fi
    echo "== headless Chromium: $browser ($("$browser" --version 2>/dev/null || echo unknown version))"
    # The browser test fails, rather than skips, when the browser is missing.
    export FISHPOLO_CHROMIUM="$browser" FISHPOLO_REQUIRE_BROWSER=1
}

provision_chromium

echo "== cargo test --workspace --all-targets"
cargo test --workspace --all-targets
echo "== cargo test --workspace --doc"
cargo test --workspace --doc

if [ -f crates/polo-py/test.sh ]; then
    echo "== crates/polo-py/test.sh"
    bash crates/polo-py/test.sh
fi
