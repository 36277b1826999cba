# beatsync-controller: the tracking law (primary or hot standby), exclusive owner of robot/command.
# Every key optional; these are the defaults (beatsync-controller --print-config). `beatsync-controller --help` for the options.
design_plant: ""  # plant file the law designs on (empty: the system's)
feedback_stiffness_n_per_mm: 0.2  # haptic force per mm of tool past the POI
max_prediction_age_s: 0.05  # warn above this prediction age, s
max_state_age_s: 0.2  # no command for a robot/state older than this on arrival (acquired by the robot), s
max_held_periods: 5  # the longest gap between robot states, in control periods, that the law's observer propagates with the held input
approach:  # the approach after the robot re-engages the tool (controller/approach.hpp)
  closing_speed_m_s: 0.03  # after the robot re-engages, the law aims short of the reference by the tool's standoff then, closing at this speed, m/s
ownership_return:  # primary: when it takes robot/command (back) from the standby
  agree_cycles: 50  # consecutive cycles whose command agrees with the applied one before taking the command back
  tolerance_a: 0.1  # |own - applied command| that counts as agreeing, A
standby_strength: 10  # primary: its ownership strength until it takes the command (below the standby's 50 in config/dds/control.xml)
