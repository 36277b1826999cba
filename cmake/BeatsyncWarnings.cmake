# Warning and sanitizer flags shared by every first-party target.
add_library(beatsync_warnings INTERFACE)
target_compile_options(beatsync_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(BEATSYNC_WERROR)
  target_compile_options(beatsync_warnings INTERFACE -Werror)
endif()
if(BEATSYNC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# beatsync_add_library(NAME SOURCES... [DEPS ...])
# A first-party library with its public include/ folder and the shared warnings.
function(beatsync_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE beatsync_warnings ${ARG_PRIVATE_DEPS})
endfunction()

# beatsync_add_executable(NAME SOURCES... [DEPS ...])
# Its symbols are exported (-rdynamic) so that a crashing node's stack report names functions.
function(beatsync_add_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  set_target_properties(${name} PROPERTIES ENABLE_EXPORTS ON)
  target_link_libraries(${name} PRIVATE beatsync_warnings ${ARG_DEPS})
endfunction()
