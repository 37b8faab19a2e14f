# Sub Hunt (Sunberg & Kochenderfer's SubHunt.jl) as a pomcpe domain plugin
# with vector observations: sub_hunt.so. Out of the tree, against an
# installed SDK:
#   cmake -S examples/plugins/sub_hunt -B build-sh -G Ninja -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build-sh
#   PREFIX/bin/pomcpe-server --domain_plugins=build-sh/sub_hunt.so
# In the pomcpe tree it is built like this too, with the tree's pomcpe::model.
cmake_minimum_required(VERSION 3.16)
project(pomcpe_sub_hunt_plugin LANGUAGES CXX)
if(NOT TARGET pomcpe::model)
  find_package(pomcpe 3.1 CONFIG REQUIRED)
endif()
pomcpe_add_domain_plugin(sub_hunt sub_hunt.cc)
