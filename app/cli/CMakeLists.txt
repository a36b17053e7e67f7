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
