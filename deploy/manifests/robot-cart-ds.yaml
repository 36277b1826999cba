# The robot cart discovering through Fast DDS discovery servers: robot-cart.yaml with the
# robot_cart_ds participant profile (config/dds/participants.xml: a client of both servers)
# and this cart's server (id 1, on 10.42.0.2). The other cart runs the other server, so either
# one may be down. docs/operations.md, "Two carts", compares it with simple discovery.
name: robot-cart-ds
description: beatsync's robot cart, discovery through the two carts' discovery servers
base: robot-cart.yaml
variables:
  - ROBOT_CART_DDS_PROFILE=robot_cart_ds
  - CONTROLLER_DDS_PROFILE=robot_cart_ds_controller
  - FRAMES_DDS_PROFILE=imaging_cart_ds_frames
nodes:  # started before the base's, stopped after them
  - name: discovery-server-robot
    executable: fast-discovery-server
    args: [-i, "1", -l, "10.42.0.2", -p, "11811"]
    role: robot-cart
    pass_name: false
    # The other cart's server serves every client too: this one's death does not end the run.
    required: false
