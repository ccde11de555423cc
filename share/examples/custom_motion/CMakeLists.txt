# Out-of-tree plugin example: a wall motion law built against an installed cspm.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<cspm prefix> -DCMAKE_BUILD_TYPE=Release
#   cmake --build build        -> build/cspm_accelerated.so
cmake_minimum_required(VERSION 3.25)
project(cspm_custom_motion LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

# cspm::core (headers, library and its dependencies) and cspm_add_plugin().
find_package(cspm REQUIRED)

# A MODULE library cspm_accelerated.so (the loader only picks up files named cspm_*.so).
cspm_add_plugin(cspm_accelerated accelerated.cpp)
target_compile_options(cspm_accelerated PRIVATE -Wall -Wextra)
