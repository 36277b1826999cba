# beatsync_wfdb: PhysioNet WFDB records (standard library only, so it can be fuzzed).
beatsync_add_library(beatsync_wfdb SOURCES src/wfdb.cpp DEPS)
# beatsync_ecg: the streaming wavelet detector of P, QRS and T waves and its EC57 scorer (no DDS).
beatsync_add_library(beatsync_ecg
  SOURCES src/wavelet.cpp src/detector.cpp src/detector_qrs.cpp src/detector_pt.cpp src/two_lead.cpp src/scorer.cpp
  DEPS beatsync_common beatsync_wfdb)
beatsync_add_executable(beatsync-ecg-eval SOURCES eval.cpp DEPS beatsync_ecg beatsync_safety beatsync_simulator nlohmann_json::nlohmann_json)

# The nodes: the detector (ecg/samples -> ecg/wave) and a WFDB record source (-> ecg/samples).
beatsync_add_executable(beatsync-ecg-detector SOURCES node.cpp DEPS beatsync_ecg beatsync_health beatsync_idl)
beatsync_add_executable(beatsync-ecg-source SOURCES source.cpp DEPS beatsync_wfdb beatsync_health beatsync_idl)
