# The whole system on one machine: the simulated world, imaging, ECG detection, prediction,
# the primary and standby controllers, the scripted surgeon, the simulated robot, the safety
# monitor and the recorder. beatsync-live runs it and analyses the recording; beatsync-launch
# runs it alone (beatsync-launch deploy/manifests/single-host.yaml --var RECORDING=run.sqlite).
# Nodes stop in reverse order: the recorder and the safety monitor first, the robot last.
# Every node runs real-time, SCHED_RR (rt_priority; the robot and the controllers highest): on a
# loaded 2-core host, a Fast DDS thread preempted while it holds a shared-memory port would
# otherwise stall the writers on that port for milliseconds (docs/results.md). The recorder's
# reception runs at 37, above the predictor, the surgeon and the safety monitor, so that its
# reception stamps say when a sample was sent rather than when it got a CPU between their
# loops, and below the loop itself (controllers, simulator, robot), which it must not delay;
# the frames come on its bulk participant at 32 (the recorder's bulk_priority).
# Without the privilege the nodes warn and run with normal scheduling.
name: single-host
description: beatsync on one host, simulated heart and robot, every topic recorded
epoch_delay_s: 3.0
stop_grace_s: 5.0
# The nodes of the loop read the system (config/system/) and their own parameters; only the
# simulator reads the scenario. beatsync-live sets the simulated site's variables from the
# scenario (its system, where its tool starts, its scanner's calibration and scripted
# surgeon, written into the run's folder); run alone, the defaults are bowthorpe2016-us's system
# with the nodes' own defaults for the rest.
variables:
  - SCENARIO=bowthorpe2016-us
  - SEED=1
  - SIM_DURATION=3600
  - RECORDING=beatsync-run.sqlite
  - SYSTEM=bowthorpe2016-us
  - METHOD=lq-mpc-ecg-template
  # The simulated tool's start (the robot's sim backend), m; a scanner calibration file for the
  # imaging node and a surgeon script file for the haptic master (empty: their own defaults).
  - TOOL_START_M=-0.02
  - SCANNER_CALIBRATION=
  - SURGEON_SCRIPT=
  # image: the simulator renders B-mode frames and the imaging node tracks them; direct: the
  # simulator puts the sensor model's measurement on us/poi (sonomicrometry, bebek2007-ecg)
  # and the imaging node idles.
  - POI_SOURCE=image
  # Publication rates, Hz (0: the scenario's control rate). A 2 kHz loop on a small host
  # lowers the ones the loop does not need at 2 kHz (docs/operations.md).
  - TRUTH_RATE_HZ=0
  - PREDICTION_RATE_HZ=0
  - SURGEON_RATE_HZ=0
  # The recording's manifest entry (the cart manifests name the deployment).
  - MANIFEST=single-host
  # The participant profile of the node that writes us/frame (the simulator): a shared-memory
  # segment large enough for a killed reader's queue of frames (config/dds/participants.xml).
  - FRAMES_DDS_PROFILE=single_host_frames
  # The controllers' participant profile: UDP alone, no shared memory, so that the primary
  # killed at any moment leaves no shared-memory port lock for the standby's inputs to wait on
  # (config/dds/participants.xml, single_host_controller).
  - CONTROLLER_DDS_PROFILE=single_host_controller
nodes:
  - name: robot
    executable: beatsync-robot
    args: [--system, "${SYSTEM}", --set, "initial_position_m=${TOOL_START_M}", --set, "seed=${SEED}"]
    role: robot-cart
    rt_priority: 40
  - name: simulator
    executable: beatsync-simulator
    args: [--scenario, "${SCENARIO}", --seed, "${SEED}", --scenario-duration, "${SIM_DURATION}", --set, "poi_source=${POI_SOURCE}", --set, "truth_rate_hz=${TRUTH_RATE_HZ}",
           --dds-profile, "${FRAMES_DDS_PROFILE}"]
    role: imaging-cart
    rt_priority: 39
  - name: imaging
    executable: beatsync-imaging
    args: [--set, "calibration_file=${SCANNER_CALIBRATION}"]
    role: imaging-cart
    rt_priority: 30
  - name: ecg-detector
    executable: beatsync-ecg-detector
    args: []
    role: imaging-cart
    rt_priority: 30
  - name: motion-predictor
    executable: beatsync-motion-predictor
    args: [--system, "${SYSTEM}", --method, "${METHOD}", --set, "rate_hz=${PREDICTION_RATE_HZ}"]
    role: robot-cart
    rt_priority: 35
  - name: controller-primary
    executable: beatsync-controller
    args: [--system, "${SYSTEM}", --method, "${METHOD}", --role, primary, --dds-profile, "${CONTROLLER_DDS_PROFILE}"]
    role: robot-cart
    rt_priority: 38
    # Each controller is the other's hot standby: one of them dying does not end the run.
    standby: controller-backup
  - name: controller-backup
    executable: beatsync-controller
    args: [--system, "${SYSTEM}", --method, "${METHOD}", --role, backup, --dds-profile, "${CONTROLLER_DDS_PROFILE}"]
    role: robot-cart
    rt_priority: 38
    standby: controller-primary
  - name: haptic-master
    executable: beatsync-haptic-master
    args: [--system, "${SYSTEM}", --set, "rate_hz=${SURGEON_RATE_HZ}", --set, "script_file=${SURGEON_SCRIPT}"]
    role: robot-cart
    rt_priority: 35
  - name: safety-monitor
    executable: beatsync-safety-monitor
    args: []
    role: robot-cart
    rt_priority: 36
  - name: recorder
    executable: beatsync-recorder
    args: [--output, "${RECORDING}", --meta, "scenario=${SCENARIO}", --meta, "seed=${SEED}", --meta, "system=${SYSTEM}", --meta, "method=${METHOD}",
           --meta, "scenario_duration_s=${SIM_DURATION}", --meta, "manifest=${MANIFEST}"]
    role: robot-cart
    rt_priority: 37
