# Helpers shared by every pats target: warnings and the test registration.

# pats_warnings(<target>): the project's warning set; warnings in our code are fixed, not silenced.
function(pats_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                           -Wold-style-cast -Woverloaded-virtual)
endfunction()

# pats_add_gtest(<name> LABELS <label>... SOURCES <file>... LIBS <target>...)
# One GoogleTest executable; its cases are discovered into CTest with the given labels
# (unit, integration, ui, bench). PATS_SHARED_DATA_DIR and PATS_SOURCE_DIR are compiled in.
function(pats_add_gtest name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "LABELS;SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
      PATS_SHARED_DATA_DIR="${PATS_SHARED_DATA_DIR}"
      PATS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      PATS_BINARY_DIR="${PROJECT_BINARY_DIR}")
  pats_warnings(${name})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${ARG_TIMEOUT})
  pats_label_discovered_tests(${name} ${ARG_LABELS})
endfunction()

# pats_label_discovered_tests(<gtest target> <label>...)
# Gives every case gtest_discover_tests found in <target> the labels. Set after discovery, because
# gtest_discover_tests flattens a list-valued property ("integration;physics" would keep only the
# first label). Call after gtest_discover_tests: the file runs after the discovered-tests file.
function(pats_label_discovered_tests name)
  set(labels_file ${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake)
  file(WRITE ${labels_file}
       "if(${name}_TESTS)\n"
       "  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"${ARGN}\")\n"
       "endif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${labels_file})
endfunction()
