#!/usr/bin/env bash
# The out-of-tree check of CI: install mops into a temporary prefix, build examples/triangle (a task on
# the drawing domain's SDK, mops::draw) and examples/best_of_n (a method) against that prefix only,
# and run the installed mops on each example with MOPS_PLUGIN_PATH pointing at its build: the plugin
# is found and the run succeeds; a copy with a wrong API version is refused with the loader's
# message; the host is not rebuilt. Needs a built tree (scripts/setup.sh).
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
# A new baseline is a method plugin: best-of-n programs, each evaluated once.
cmake -S "$root/examples/best_of_n" -B "$tmp/method" -DCMAKE_PREFIX_PATH="$tmp/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$tmp/method" -j "${MOPS_JOBS:-2}" >/dev/null
MOPS_PLUGIN_PATH="$tmp/method" "$host" plugins --kind method | grep -q "best_of_n"
MOPS_PLUGIN_PATH="$tmp/method" "$host" check method/best_of_n >/dev/null
MOPS_PLUGIN_PATH="$tmp/method" "$host" --quiet run "$root/examples/best_of_n/experiment.yaml" --out "$tmp/bon" >/dev/null
/usr/bin/python3 - "$tmp/bon/result.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert r["method"] == "best_of_n", r["method"]
assert r["attempts"] == 3 and r["evaluations"] == 3, (r["attempts"], r["evaluations"])
costs = [a["best_cost"] for a in r["per_attempt"]]
assert r["best_cost"] == min(costs) and r["best_attempt"] == 1 + costs.index(min(costs)), (r["best_cost"], costs)
assert costs[0] == 123456789, costs  # the pentagram has the wrong number of lines
PY
# The installed Python module: it finds the plugins, presets and program worker of the prefix alone,
# and runs the task written in Python.
site="$(echo "$tmp"/prefix/lib/python3*/dist-packages)"
(cd "$tmp" && PYTHONPATH="$site" /usr/bin/python3 - "$root" "$tmp" <<'PY'
import sys
import mops
root, tmp = sys.argv[1], sys.argv[2]
assert mops.__file__.startswith(tmp + "/prefix/"), mops.__file__
libraries = [p["library"] for p in mops.plugins()]
assert libraries and all(l.startswith(tmp + "/prefix/") for l in libraries), libraries
assert str(mops.executable()) == tmp + "/prefix/bin/mops", mops.executable()
r = mops.run(root + "/examples/python/experiment.yaml", out=tmp + "/python-run", progress=False)
assert r.status == "completed" and r.success, r
PY
)
[ "$(stat -c %Y "$host")" = "$before" ]  # the host was not rebuilt
echo "check_sdk: the out-of-tree triangle task and best_of_n method build against the installed mops and run; the broken copy is refused; the installed Python module runs a Python task"
