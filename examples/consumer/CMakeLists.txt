# A team's own project against an installed reorient core: nothing here belongs to reorient's build.
#   cmake -S examples/consumer -B build/consumer -DCMAKE_PREFIX_PATH=<prefix of the installed core>
cmake_minimum_required(VERSION 3.16)
project(reorient_consumer LANGUAGES CXX)

# The header-only core: this finds Eigen and nothing else.
find_package(reorient 0.1 REQUIRED COMPONENTS core)

add_executable(reorient_consumer main.cpp)
target_link_libraries(reorient_consumer PRIVATE reorient::core)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(reorient_consumer PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
endif()
