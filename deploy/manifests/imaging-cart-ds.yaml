# The imaging cart discovering through Fast DDS discovery servers: imaging-cart.yaml with the
# imaging_cart_ds participant profile (config/dds/participants.xml: a client of both servers)
# and this cart's server (id 0, on 10.42.0.1). The other cart runs the other server, so either
# one may be down. docs/operations.md, "Two carts", compares it with simple discovery.
name: imaging-cart-ds
description: beatsync's imaging cart, discovery through the two carts' discovery servers
base: imaging-cart.yaml
variables:
  - IMAGING_CART_DDS_PROFILE=imaging_cart_ds
  - FRAMES_DDS_PROFILE=imaging_cart_ds_frames
  - CONTROLLER_DDS_PROFILE=robot_cart_ds_controller
nodes:  # started before the base's, stopped after them
  - name: discovery-server-imaging
    executable: fast-discovery-server
    args: [-i, "0", -l, "10.42.0.1", -p, "11811"]
    role: imaging-cart
    pass_name: false
    # The other cart's server serves every client too: this one's death does not end the run.
    required: false
