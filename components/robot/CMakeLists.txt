# beatsync_robot: the plants, their discretisations and the simulated robot (no DDS).
beatsync_add_library(beatsync_robot SOURCES src/plant.cpp src/excitation.cpp src/backend.cpp src/supervisor.cpp DEPS beatsync_common Eigen3::Eigen)

# beatsync-robot: the node (sim backend, local watchdog, sysid excitation).
beatsync_add_executable(beatsync-robot SOURCES node.cpp DEPS beatsync_robot beatsync_system beatsync_health beatsync_idl)
