# pats_add_ui_test(<name> SOURCES <file>... LIBS <target>... [LABELS <label>...] [TIMEOUT s]
#                  [NO_MAIN])
# A GoogleTest executable for a Qt / GL test. Its cases are discovered into CTest (label `ui`
# plus LABELS) and every case -- and the discovery itself -- runs under its own Xvfb through
# xvfb-run-test.sh (free display chosen by the server, so CTest -j2 is safe; xcb, Mesa
# llvmpipe, QT_SCALE_FACTOR=1, Fusion). Unless NO_MAIN is given, the executable gets the UI test
# main (pats_ui_test_main: GL surface format set, then a QApplication, then the tests).
# PATS_SHARED_DATA_DIR, PATS_SOURCE_DIR and PATS_BINARY_DIR are compiled in.
set(PATS_XVFB_RUN_TEST ${CMAKE_CURRENT_LIST_DIR}/xvfb-run-test.sh CACHE INTERNAL
    "Runs a command under a private Xvfb with the screenshot tests' pinned settings")

function(pats_add_ui_test name)
  cmake_parse_arguments(ARG "NO_MAIN" "TIMEOUT" "LABELS;SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  if(NOT ARG_NO_MAIN)
    target_link_libraries(${name} PRIVATE pats_ui_test_main)
  endif()
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} pats_ui_test_support GTest::gtest
                                        GTest::gmock)
  target_compile_definitions(${name} PRIVATE
      PATS_SHARED_DATA_DIR="${PATS_SHARED_DATA_DIR}"
      PATS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      PATS_BINARY_DIR="${PROJECT_BINARY_DIR}")
  pats_warnings(${name})
  set_target_properties(${name} PROPERTIES
      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests
      CROSSCOMPILING_EMULATOR ${PATS_XVFB_RUN_TEST})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT ${ARG_TIMEOUT})
  pats_label_discovered_tests(${name} ui ${ARG_LABELS})
endfunction()
