# An out-of-tree wetbed plugin, built against an installed wetbed:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/wetbed/prefix
#   cmake --build build
# produces build/libacme_contact.so; see README.md for running it.
cmake_minimum_required(VERSION 3.25)
project(acme_contact LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(wetbed REQUIRED)

wetbed_add_plugin(acme_contact SOURCES acme_linear_elastic.cpp)
target_compile_options(acme_contact PRIVATE -Wall -Wextra -Wpedantic -Wconversion)
