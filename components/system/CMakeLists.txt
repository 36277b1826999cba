# beatsync_system: the system a site runs (loop, nominal sensor timing, default method), no DDS.
beatsync_add_library(beatsync_system SOURCES src/system.cpp DEPS beatsync_common)
# beatsync_method: the method files (estimator + law) and what they take from the system.
beatsync_add_library(beatsync_method SOURCES src/method.cpp DEPS beatsync_system beatsync_motion beatsync_control)
