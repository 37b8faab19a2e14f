# Light Dark (Sunberg & Kochenderfer's SimpleLightDark) as a pomcpe domain
# plugin with vector observations: light_dark.so. Out of the tree, against an
# installed SDK:
#   cmake -S examples/plugins/light_dark -B build-ld -G Ninja -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build-ld
#   PREFIX/bin/pomcpe-server --domain_plugins=build-ld/light_dark.so
# In the pomcpe tree it is built like this too, with the tree's pomcpe::model.
cmake_minimum_required(VERSION 3.16)
project(pomcpe_light_dark_plugin LANGUAGES CXX)
if(NOT TARGET pomcpe::model)
  find_package(pomcpe 3.1 CONFIG REQUIRED)
endif()
pomcpe_add_domain_plugin(light_dark light_dark.cc)
