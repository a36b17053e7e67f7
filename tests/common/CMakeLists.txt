find_package(Threads REQUIRED)
pats_add_gtest(pats_common_unit_tests LABELS unit TIMEOUT 60
    SOURCES thread_priority_test.cpp
    LIBS pats::common Threads::Threads)

# pats::pcd: hand-built PCD bytes, hostile headers under an address-space cap, the mOSD clouds.
pats_add_gtest(pats_pcd_unit_tests LABELS unit TIMEOUT 120
    SOURCES pcd_reader_test.cpp
    LIBS pats::pcd)

# pats::process: real child programs (/bin/sh, /bin/sleep, nice), no fakes.
if(NOT TARGET pats::process)
  return()
endif()
pats_add_gtest(pats_process_unit_tests LABELS unit TIMEOUT 60
    SOURCES child_process_test.cpp
    LIBS pats::process)
