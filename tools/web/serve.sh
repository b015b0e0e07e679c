#!/usr/bin/env bash
# Builds the browser playground (preset wasm) and serves it on http://127.0.0.1:PORT/ (default
# 8000) until Ctrl-C. The page is static: build/wasm/web/ can be copied to any web server, or
# opened as a file (index.html), and needs no network once built.
#   tools/web/serve.sh [PORT]
set -euo pipefail
cd "$(dirname "$0")/../.."
port=${1:-8000}
cmake --preset wasm >/dev/null
cmake --build --preset wasm
echo "serve: http://127.0.0.1:$port/ (Ctrl-C stops it)"
exec python3 -m http.server --bind 127.0.0.1 --directory build/wasm/web "$port"
