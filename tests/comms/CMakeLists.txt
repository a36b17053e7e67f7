if(NOT TARGET pats::comms)
  return()
endif()

# The other process of the cross-process tests.
add_executable(pats_comms_test_peer comms_test_peer.cpp)
target_link_libraries(pats_comms_test_peer PRIVATE pats::comms)
pats_warnings(pats_comms_test_peer)
set_target_properties(pats_comms_test_peer PROPERTIES
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)

pats_add_gtest(pats_comms_unit_tests LABELS unit
    SOURCES topic_names_test.cpp conversion_test.cpp request_validation_test.cpp
            dds_environment_test.cpp
    LIBS pats::comms)

find_program(PATS_DDSPERF ddsperf)
pats_add_gtest(pats_comms_integration_tests LABELS integration
    SOURCES round_trip_test.cpp cdr_test.cpp qos_test.cpp cross_process_test.cpp
            ddsperf_test.cpp
    LIBS pats::comms)
add_dependencies(pats_comms_integration_tests pats_comms_test_peer)
target_compile_definitions(pats_comms_integration_tests PRIVATE
    PATS_COMMS_TEST_PEER="$<TARGET_FILE:pats_comms_test_peer>"
    PATS_DDSPERF="${PATS_DDSPERF}")
