#!/usr/bin/env bash
# Installs every Debian 12 package that quadsearch needs to build, test and run.
# Idempotent: packages already present are left alone. apt only, nothing downloaded otherwise.
#   deploy/setup.sh              build + test + run dependencies
#   deploy/setup.sh --reference  also PyTorch/SciPy, for regenerating the reference golden files
#                                and for the PyTorch baseline benchmark
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libembree-dev
  cyclonedds-dev cyclonedds-tools
  libprotobuf-dev protobuf-compiler
  libopencv-dev libspdlog-dev libzstd-dev
  zlib1g-dev   # gzipped episode records in shipped policy folders (actor/eval/results_io.h)
  libdnnl-dev   # oneDNN: the bf16 matrix products (network.precision, common/nn/bf16_gemm.h)
  ocl-icd-opencl-dev   # oneDNN's CMake config requires OpenCL; libdnnl-dev only recommends it
  libonnx-dev   # qs-export: ONNX protobuf classes, checker and shape inference (deploy/apps/export)
  libssl-dev openssl   # DDS Security: keystore checks (common/transport/keystore.h), qs-keys
  libgtest-dev libgmock-dev
  python3-dev pybind11-dev python3-numpy python3-pytest   # the Python module (python/) and its tests
  gnuplot-nox
  iproute2 procps
  clang libclang-rt-14-dev   # libFuzzer and the sanitizer runtimes for deploy/fuzz.sh
)
if [[ "${1:-}" == "--reference" ]]; then
  packages+=(python3 python3-numpy python3-torch python3-scipy)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
