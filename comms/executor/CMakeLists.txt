# pats::comms_executor — the executor's side on top of pats::comms: DdsExecutorPort
# (executor::ExecutorPort over DDS) and the executor ↔ wire conversions. Separate from
# pats::comms, which the operator station links without the executor's planning layers.
add_library(pats_comms_executor
    src/executor_conversion.cpp
    src/dds_executor_port.cpp)
add_library(pats::comms_executor ALIAS pats_comms_executor)
target_include_directories(pats_comms_executor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pats_comms_executor PUBLIC pats::comms pats::executor)
pats_warnings(pats_comms_executor)
