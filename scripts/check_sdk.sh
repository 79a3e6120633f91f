#!/usr/bin/env bash
# The out-of-tree check of CI: install mops into a temporary prefix, build examples/triangle against
# that prefix only, and run the installed mops on the example with MOPS_PLUGIN_PATH pointing at the
# example's build: the task is found and the run succeeds; a copy with a wrong API version is refused
# with the loader's message. Needs a built tree (scripts/setup.sh).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cmake --install "$root/build" --prefix "$tmp/prefix" >/dev/null
host="$tmp/prefix/bin/mops"
before="$(stat -c %Y "$host")"
cmake -S "$root/examples/triangle" -B "$tmp/example" -DCMAKE_PREFIX_PATH="$tmp/prefix" -DCMAKE_BUILD_TYPE=Release \
  -DTRIANGLE_BROKEN_COPY=ON >/dev/null
cmake --build "$tmp/example" -j "${MOPS_JOBS:-2}" >/dev/null
MOPS_PLUGIN_PATH="$tmp/example" "$host" plugins --kind task | grep -q "triangle (draw)"
MOPS_PLUGIN_PATH="$tmp/example" "$host" --quiet run "$root/examples/triangle/experiment.yaml" --out "$tmp/run" >/dev/null
grep -q '"success": true' "$tmp/run/result.json"
if MOPS_PLUGIN_PATH="$tmp/example/broken" "$host" --quiet run "$root/examples/triangle/experiment.yaml" \
  --out "$tmp/broken-run" 2>"$tmp/broken.err"; then
  echo "check_sdk: the broken copy was accepted" >&2
  exit 1
fi
MOPS_PLUGIN_PATH="$tmp/example" "$host" check task/triangle >/dev/null
grep -q "was built for plugin API version 999" "$tmp/broken.err"
[ "$(stat -c %Y "$host")" = "$before" ]  # the host was not rebuilt
echo "check_sdk: the out-of-tree triangle task builds against the installed mops and runs; the broken copy is refused"
