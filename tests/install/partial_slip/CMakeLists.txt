cmake_minimum_required(VERSION 3.25)
project(partial_slip LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(cspm REQUIRED)  # -DCMAKE_PREFIX_PATH=<cspm prefix>
cspm_add_plugin(cspm_partial_slip partial_slip.cpp)
