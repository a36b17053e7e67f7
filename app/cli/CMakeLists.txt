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

# pats bench-dds (issue 4): present when the comms layer is part of the build.
if(TARGET pats::comms)
  target_sources(pats PRIVATE bench_dds_command.cpp)
  target_link_libraries(pats PRIVATE pats::comms)
  target_compile_definitions(pats PRIVATE PATS_HAVE_COMMS)
endif()
