#!/usr/bin/env bash
# Installs the reference ULog reader (@foxglove/ulog, the version package-lock.json pins) from the
# npm registry into DIR/node_modules: the test set-up of the ULog reader checks, nothing vendored.
# Usage: install_reader.sh DIR
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
dir=$1
command -v npm >/dev/null || { echo "install_reader: npm not found; install Node.js and npm (apt-get install -y nodejs npm)" >&2; exit 1; }
mkdir -p "$dir"
# Installed already from the same lock file: nothing to do (a rebuild does not download again).
if cmp -s "$here/package-lock.json" "$dir/package-lock.json" && [ -f "$dir/node_modules/@foxglove/ulog/package.json" ]; then
  exit 0
fi
cp "$here/package.json" "$here/package-lock.json" "$dir/"
if ! (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error); then
  echo "install_reader: npm ci failed in $dir: is the npm registry reachable (npm ping)?" >&2
  exit 1
fi
