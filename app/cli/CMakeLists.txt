find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs ximgproc)

add_executable(pats
  main.cpp
  input_files.cpp
  image_maps.cpp
  saliency_command.cpp
  eval_command.cpp
  bench_command.cpp)
target_link_libraries(pats PRIVATE pats::vision CLI11::CLI11 nlohmann_json::nlohmann_json
                                   opencv_imgcodecs opencv_imgproc opencv_ximgproc)
pats_warnings(pats)

# pats clicks (issue 3): present when the session layer is part of the build.
if(TARGET pats::session)
  target_sources(pats PRIVATE clicks_command.cpp)
  target_link_libraries(pats PRIVATE pats::session)
  target_compile_definitions(pats PRIVATE PATS_HAVE_SESSION)
endif()

# pats bench-dds (issue 4): present when the comms layer is part of the build.
if(TARGET pats::comms)
  target_sources(pats PRIVATE bench_dds_command.cpp)
  target_link_libraries(pats PRIVATE pats::comms)
  target_compile_definitions(pats PRIVATE PATS_HAVE_COMMS)
endif()

# pats grasp (issue 5): present when the grasp and motion layers are part of the build.
if(TARGET pats::grasp AND TARGET pats::motion)
  target_sources(pats PRIVATE grasp_command.cpp)
  target_link_libraries(pats PRIVATE pats::grasp pats::motion)
  target_compile_definitions(pats PRIVATE PATS_HAVE_GRASP
                             PATS_DEFAULT_ROBOTS_DIR="${PATS_SHARED_DATA_DIR}/robots")
endif()
