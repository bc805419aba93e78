# An out-of-tree resbed plugin: a new agent kind (median_consensus) and a new
# attack kind (stealthy_ramp), built against resbed's *installed* package:
#
#   cmake --install <resbed build> --prefix $HOME/resbed
#   cmake -S examples/cpp_plugin -B build-plugin -DCMAKE_PREFIX_PATH=$HOME/resbed
#   cmake --build build-plugin
#   $HOME/resbed/bin/resbed run examples/cpp_plugin/median_under_ramp.yaml --transport inproc
#
# Nothing here refers to resbed's source tree (docs/extending.md).
cmake_minimum_required(VERSION 3.25)
project(resbed_example_plugin LANGUAGES CXX)

find_package(resbed 0.1 REQUIRED)

resbed_add_plugin(resbed_example_kinds SOURCES median_consensus.cpp stealthy_ramp.cpp register.cpp)
