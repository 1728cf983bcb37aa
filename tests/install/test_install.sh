#!/usr/bin/env bash
# Install the core from BUILD into a temporary prefix, then build a consumer
# with find_package(gearc) and another with pkg-config, and run both.
set -euo pipefail
build=$(realpath "$1") here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
cmake -S "$here/consumer" -B "$tmp/consumer" -DCMAKE_PREFIX_PATH="$tmp/prefix" >/dev/null
cmake --build "$tmp/consumer" >/dev/null
"$tmp/consumer/consumer"
pc_dir=$(dirname "$(find "$tmp/prefix" -name gearc.pc | head -n 1)")
# shellcheck disable=SC2046
cc -std=c99 -ffp-contract=off "$here/consumer/main.c" -o "$tmp/pc_consumer" \
  $(PKG_CONFIG_PATH="$pc_dir" pkg-config --cflags --libs gearc)
"$tmp/pc_consumer"
echo "install: find_package(gearc) and pkg-config consumers: 2 passed, 0 failed"
