# Tag (Pineau, Gordon & Thrun 2003) as a pomcpe domain plugin: tag.so.
# Out of the tree, against an installed SDK:
#   cmake -S examples/plugins/tag -B build-tag -G Ninja -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build-tag
#   PREFIX/bin/pomcpe-server --domain_plugins=build-tag/tag.so
# In the pomcpe tree it is built like this too, with the tree's pomcpe::model.
cmake_minimum_required(VERSION 3.16)
project(pomcpe_tag_plugin LANGUAGES CXX)
if(NOT TARGET pomcpe::model)
  find_package(pomcpe 3 CONFIG REQUIRED)
endif()
pomcpe_add_domain_plugin(tag tag.cc)
