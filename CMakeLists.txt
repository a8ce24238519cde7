cmake_minimum_required(VERSION 3.25)
project(quadsearch VERSION 0.1.0 LANGUAGES CXX C)

# Options only when quadsearch is the top-level project (cmake-init pattern).
if(PROJECT_IS_TOP_LEVEL)
  option(QS_NATIVE "Build with -march=native" ON)
  option(QS_SANITIZE "Build with ASan + UBSan" OFF)
  include(CTest)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# A result marked [[nodiscard]] (every Check*, Write and Wait*) that is dropped without a (void)
# and a comment saying why is a build error, not a warning.
add_compile_options(-Werror=unused-result)
if(QS_NATIVE)
  add_compile_options(-march=native)
endif()
if(QS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Every binary in <build>/bin: users find them in one place, and qs-train finds qs-learner and
# qs-actor beside itself.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(embree 3 REQUIRED)
find_package(Protobuf REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio dnn)  # dnn: the exported policy's second runtime
find_package(spdlog REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(ZLIB REQUIRED)  # gzipped episode records of shipped policies (actor/eval/results_io.h)
find_package(zstd REQUIRED)  # compressed observations in chunks (common/rollout/obs_codec.h)
find_package(ONNX REQUIRED)  # qs-export writes ONNX with Debian's libonnx-dev (deploy/apps/export)
find_package(dnnl REQUIRED)  # bf16 products on AVX512_BF16 with Debian's libdnnl-dev (common/nn/bf16_gemm.h)
find_package(OpenSSL REQUIRED)  # checks of DDS Security keystores (common/transport/keystore.h)

# The Python module (python/, docs/python.md): on when Debian's pybind11-dev and python3-dev are
# found, off under the sanitizers (an ASan .so cannot be loaded into a plain python3). The module
# is a shared object that links the static libraries, so they are built position-independent;
# -fno-semantic-interposition keeps -fPIC code as the binaries had it under -fPIE (calls inside a
# library stay direct and inlinable).
# Debian's python3 unless told otherwise: its python3-numpy and python3-pytest run the tests, and a
# pyenv or virtualenv python3 first on PATH may have neither.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG QUIET)
if(PROJECT_IS_TOP_LEVEL AND Python3_FOUND AND pybind11_FOUND AND NOT QS_SANITIZE)
  option(QS_PYTHON "Build the quadsearch Python module" ON)
else()
  option(QS_PYTHON "Build the quadsearch Python module" OFF)
endif()
if(QS_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options(-fno-semantic-interposition)
endif()

add_subdirectory(proto)
add_subdirectory(common)
add_subdirectory(actor)
add_subdirectory(learner)
add_subdirectory(deploy)
if(QS_PYTHON)
  add_subdirectory(python)
endif()

if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
