#!/usr/bin/env bash
# nfdrive's one entry point for users and CI:
#   bash cmake/build.sh reproduce [nfdrive reproduce options]   install what is missing, build, reproduce
#   bash cmake/build.sh test                                    install what is missing, build, run all tests
# Works on a fresh Debian 12 machine as root (or with sudo). Idempotent: when every package is there it
# installs nothing and prints nothing about packages.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
mode="${1:-}"
[ $# -gt 0 ] && shift
jobs="$(nproc 2>/dev/null || echo 2)"

packages=(
  build-essential cmake git pkg-config ccache
  libeigen3-dev libceres-dev libnlopt-cxx-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libopenmpi-dev openmpi-bin
  libfuzzylite-dev fuzzylite
  python3-matplotlib python3-pandas jupyter-nbconvert python3-nbclient python3-ipykernel
  python3-dev pybind11-dev python3-pybind11 python3-numpy python3-pytest
  clang libfuzzer-14-dev libclang-rt-14-dev
  dpkg-dev file
)

install_missing() {
  local missing=()
  for p in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$p")
    fi
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "nfdrive: installing missing Debian packages: ${missing[*]}"
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    if command -v sudo >/dev/null 2>&1; then sudo="sudo"; else
      echo "nfdrive: error: packages missing (${missing[*]}) and not root, no sudo" >&2; exit 1
    fi
  fi
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

as_root() {  # command...: run it as root (sudo when not root)
  if [ "$(id -u)" -eq 0 ]; then "$@"; elif command -v sudo >/dev/null 2>&1; then sudo "$@"; else return 1; fi
}

# `import nfdrive` for Debian's python3: a .pth file in its /usr/local site folder naming the build tree's
# module folder (build/release/python, experiments/python/CMakeLists.txt). Written only when it changes.
install_python_path() {  # module folder
  local site pth
  site="$(/usr/bin/python3 -c 'import site; print(next(p for p in site.getsitepackages() if p.startswith("/usr/local")))')"
  pth="$site/nfdrive.pth"
  [ -f "$pth" ] && [ "$(cat "$pth")" = "$1" ] && return 0
  if as_root mkdir -p "$site" && printf '%s\n' "$1" | as_root tee "$pth" >/dev/null; then
    echo "nfdrive: python3 imports nfdrive from $1 ($pth)"
  else
    echo "nfdrive: note: cannot write $pth (not root, no sudo); use PYTHONPATH=$1" >&2
  fi
}

configure_and_build() {  # dir, extra cmake args...
  local dir="$1"; shift
  cmake -S "$here" -B "$dir" -DCMAKE_BUILD_TYPE=Release "$@" >"$dir.configure.log" 2>&1 ||
    { cat "$dir.configure.log"; echo "nfdrive: error: cmake configure failed ($dir)" >&2; exit 1; }
}

case "$mode" in
  reproduce)
    install_missing
    mkdir -p "$here/build"
    configure_and_build "$here/build/release" -DNFDRIVE_BUILD_TESTS=OFF -DNFDRIVE_BUILD_BENCHMARKS=OFF
    cmake --build "$here/build/release" -j"$jobs" --target nfdrive
    cd "$here"
    exec "$here/build/release/experiments/nfdrive" reproduce --out "$here/results/paper" "$@"
    ;;
  test)
    install_missing
    mkdir -p "$here/build"
    # 1. Release build: every test, the benchmarks are built (not run: performance lives in benchmarks).
    configure_and_build "$here/build/release" -DNFDRIVE_BUILD_TESTS=ON -DNFDRIVE_BUILD_BENCHMARKS=ON
    cmake --build "$here/build/release" -j"$jobs"
    if [ -d "$here/build/release/python/nfdrive" ]; then install_python_path "$here/build/release/python"; fi
    (cd "$here/build/release" && ctest --output-on-failure --no-tests=error -j"$jobs" --timeout 600)
    # 2. The same suite under AddressSanitizer + UndefinedBehaviorSanitizer, each test binary in 6 shards
    #    (a sanitized process is slow to start: one per shard rather than one per test case).
    configure_and_build "$here/build/asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
      -DNFDRIVE_SANITIZE=ON -DNFDRIVE_BUILD_TESTS=ON -DNFDRIVE_BUILD_BENCHMARKS=OFF -DNFDRIVE_NATIVE_ARCH=OFF \
      -DNFDRIVE_TEST_SHARDS=6
    cmake --build "$here/build/asan" -j"$jobs"
    (cd "$here/build/asan" && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
      NFDRIVE_UNDER_SANITIZER=1 ctest --output-on-failure --no-tests=error -j"$jobs" --timeout 900)
    # 3. The core kernel tests for AVX2 + FMA without AVX-512 (x86-64-v3), where the host can run them: the
    #    third kind of vector target, on which the batch and single-point kernels must agree bit for bit too.
    if grep -qw avx2 /proc/cpuinfo && grep -qw fma /proc/cpuinfo; then
      configure_and_build "$here/build/avx2" -DNFDRIVE_BUILD_TESTS=ON -DNFDRIVE_BUILD_BENCHMARKS=OFF \
        -DNFDRIVE_NATIVE_ARCH=OFF -DCMAKE_CXX_FLAGS=-march=x86-64-v3
      cmake --build "$here/build/avx2" -j"$jobs" --target core_kernel_tests
      "$here/build/avx2/tests/core/core_kernel_tests" --gtest_brief=1
    fi
    # 4. Every reader of user files under libFuzzer (clang, ASan + UBSan), each for a bounded time from its
    #    seed corpus, and the inputs that once broke one replayed (tests/fuzz/README.md).
    configure_and_build "$here/build/fuzz" -DCMAKE_BUILD_TYPE=Debug \
      -DCMAKE_CXX_COMPILER=clang++ -DNFDRIVE_FUZZ=ON -DNFDRIVE_BUILD_BENCHMARKS=OFF
    cmake --build "$here/build/fuzz" -j"$jobs"
    (cd "$here/build/fuzz" && ctest --output-on-failure --no-tests=error -j"$jobs" --timeout 300)
    ;;
  *)
    echo "usage: bash cmake/build.sh reproduce [nfdrive reproduce options] | test" >&2
    exit 2
    ;;
esac
