# beatsync-controller: the tracking law (primary or hot standby), exclusive owner of robot/command.
# Every key optional; these are the defaults (beatsync-controller --print-config). `beatsync-controller --help` for the options.
design_plant: ""  # plant file the law designs on (empty: the system's)
feedback_stiffness_n_per_mm: 0.2  # haptic force per mm of tool past the POI
max_prediction_age_s: 0.05  # warn above this prediction age, s
