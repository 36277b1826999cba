# The robot cart of a two-cart deployment: the motion predictor, the primary and standby
# controllers, the haptic master, the robot, the safety monitor and the recorder. Its nodes
# are those of single-host.yaml with role robot-cart, each on the robot_cart participant
# profile: shared memory inside the cart, UDPv4 on the cart link to the imaging cart
# (config/dds/participants.xml; docs/operations.md, "Two carts").
#   beatsync-launch deploy/manifests/robot-cart.yaml --epoch-ns N   (N: the same on both carts)
name: robot-cart
description: beatsync's robot cart (prediction, control, haptic master, robot, safety monitor, recorder)
base: single-host.yaml
roles: [robot-cart]
environment:
  - BEATSYNC_DDS_PROFILE=${ROBOT_CART_DDS_PROFILE}
  # The cart's name for the other cart's clock offsets (beatsync/common/dds/clock_sync.hpp).
  - BEATSYNC_HOST=${ROBOT_CART_HOST}
variables:
  - ROBOT_CART_DDS_PROFILE=robot_cart
  - ROBOT_CART_HOST=robot-cart
  - MANIFEST=two-carts
  # The imaging cart's frame writer's profile: manifests run together share their variables,
  # so both carts name it (this cart runs no frame writer).
  - FRAMES_DDS_PROFILE=imaging_cart_frames
  # The controllers' profile: the cart's, without shared memory (single-host.yaml says why);
  # imaging-cart.yaml names it too.
  - CONTROLLER_DDS_PROFILE=robot_cart_controller
