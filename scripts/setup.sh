#!/usr/bin/env bash
# Sets up mops on Debian 12: installs the Debian packages it uses (only those missing; needs root
# or sudo), configures a Release build with ccache in build/, and builds with MOPS_JOBS (2) jobs.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

packages=(
  build-essential cmake ccache git pkg-config  # toolchain
  libboost-dev                            # Boost.DLL (plugins), Boost.Asio thread pool
  libyaml-cpp-dev                         # configs
  nlohmann-json3-dev                      # run records, JSON output
  libcli11-dev                            # the command line
  libeigen3-dev                           # linear algebra (CMA-ES, kinematics)
  libtinyxml2-dev                         # URDF
  libceres-dev                            # the aula trajectory solver
  coinor-libipopt-dev                     # the ipopt trajectory solver (a peer for aula)
  pybind11-dev python3-dev python3-numpy  # the program sandbox embeds Debian's CPython (/usr/bin/python3)
  libseccomp-dev                          # ... and locks it down with seccomp
  libcurl4-openssl-dev                    # the openai LLM backend
  libcairo2-dev                           # camera images of drawings and of table scenes
  libmujoco-dev                           # the mujoco simulator (pushing)
  libsimbody-dev                          # the simbody simulator (the arm's dynamics, the pen in contact)
  libsundials-dev                         # the quasistatic simulator (CVODE: planar quasi-static pushing)
  gnuplot-nox                             # cost plots
  libgtest-dev libbenchmark-dev           # tests and benchmarks
  python3-cmaes python3-yaml valgrind     # benchmarks/ (run with /usr/bin/python3; --callgrind)
  python3-pytest                          # tests/python (the mops Python module)
)

# --slurm: also what the Slurm backend's test needs (a single-node cluster it starts itself).
# Not by default: on a workstation these packages register slurmctld/slurmd services.
# --browser: also Debian's Chromium and the websocket client the browser test drives it with
# (tests/browser/pages_test.py, scripts/page.py).
# --sanitize: also clang with its sanitizer and libFuzzer runtimes (the ASan/UBSan build and the
# fuzzers of .ci/run: build-asan/, scripts/fuzz.sh).
for arg in "$@"; do
  case "$arg" in
    --slurm) packages+=(slurmctld slurmd slurm-client munge) ;;
    --sanitize) packages+=(clang-14 libclang-rt-14-dev) ;;
    --browser) packages+=(chromium python3-websocket) ;;
    *) echo "setup: unknown option $arg (known: --slurm, --sanitize, --browser)" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$root/build" -j "${MOPS_JOBS:-2}"
