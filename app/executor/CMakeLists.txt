# pats-executor: the onboard daemon (issue 5). The logic lives in a small internal library
# (cloud ring, request intake, status board, trajectory building, task planning, execution
# steps, driver link, the executor wiring) so tests can run the pieces and the whole in-process.
if(NOT TARGET pats::comms OR NOT TARGET pats::grasp OR NOT TARGET pats::motion)
  return()
endif()
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

add_library(pats_executor_core STATIC
    arm_self_filter.cpp
    camera_cloud.cpp
    cloud_ring.cpp
    driver_link.cpp
    execution_steps.cpp
    executor.cpp
    request_intake.cpp
    status_board.cpp
    task_planner.cpp
    trajectory_building.cpp)
target_include_directories(pats_executor_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pats_executor_core PUBLIC pats::comms pats::grasp pats::motion
                      PRIVATE Threads::Threads)
target_compile_definitions(pats_executor_core PUBLIC
                           PATS_DEFAULT_ROBOTS_DIR="${PATS_SHARED_DATA_DIR}/robots")
pats_warnings(pats_executor_core)

add_executable(pats_executor_app main.cpp)
set_target_properties(pats_executor_app PROPERTIES OUTPUT_NAME pats-executor)
target_link_libraries(pats_executor_app PRIVATE pats_executor_core CLI11::CLI11)
pats_warnings(pats_executor_app)
install(TARGETS pats_executor_app)
