# LaserTag (DESPOT's definition) as a pomcpe domain plugin: laser_tag.so.
# Out of the tree, against an installed SDK:
#   cmake -S examples/plugins/laser_tag -B build-laser-tag -G Ninja -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build-laser-tag
#   PREFIX/bin/pomcpe-server --domain_plugins=build-laser-tag/laser_tag.so
# In the pomcpe tree it is built like this too, with the tree's pomcpe::model.
cmake_minimum_required(VERSION 3.16)
project(pomcpe_laser_tag_plugin LANGUAGES CXX)

if(NOT TARGET pomcpe::model)
  find_package(pomcpe 3 CONFIG REQUIRED)
endif()
pomcpe_add_domain_plugin(laser_tag laser_tag.cc)
