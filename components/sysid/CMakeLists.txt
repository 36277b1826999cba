# beatsync_sysid: identification of the plant from records (Ceres output error; equation-error LS).
find_package(Ceres REQUIRED)
beatsync_add_library(beatsync_sysid SOURCES src/record.cpp src/fit.cpp DEPS beatsync_robot beatsync_recorder Ceres::ceres)
beatsync_add_executable(beatsync-sysid SOURCES main.cpp DEPS beatsync_sysid nlohmann_json::nlohmann_json)
