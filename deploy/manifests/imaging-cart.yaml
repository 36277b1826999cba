# The imaging cart of a two-cart deployment: the simulated world (or, at a site, the scanner
# and ECG bridges in its place), the imaging node and the ECG detector. Its nodes are those of
# single-host.yaml with role imaging-cart, each on the imaging_cart participant profile:
# shared memory inside the cart, UDPv4 on the cart link to the robot cart
# (config/dds/participants.xml; docs/operations.md, "Two carts").
#   beatsync-launch deploy/manifests/imaging-cart.yaml --epoch-ns N   (N: the same on both carts)
name: imaging-cart
description: beatsync's imaging cart (simulated heart, scanner and ECG; imaging; ECG detection)
base: single-host.yaml
roles: [imaging-cart]
environment:
  - BEATSYNC_DDS_PROFILE=${IMAGING_CART_DDS_PROFILE}
  # The cart's name for the other cart's clock offsets (beatsync/common/dds/clock_sync.hpp).
  - BEATSYNC_HOST=${IMAGING_CART_HOST}
variables:
  - IMAGING_CART_DDS_PROFILE=imaging_cart
  # The frame writer's (the simulator's) profile; robot-cart.yaml names it too.
  - FRAMES_DDS_PROFILE=imaging_cart_frames
  # The controllers' profile (robot-cart.yaml's): this cart runs no controller, but the carts'
  # manifests run together share their variables.
  - CONTROLLER_DDS_PROFILE=robot_cart_controller
  - IMAGING_CART_HOST=imaging-cart
  - MANIFEST=two-carts
