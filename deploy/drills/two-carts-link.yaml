# The cart link between the imaging cart and the robot cart, each cart's nodes in its own
# network namespace (deploy/netns/two-carts.sh; the drill makes and removes them): 1 % packet
# loss each way for 12 s (tracking within 10 % of the bench's on the same heart), a 2 s partition (the
# monitor leaves TRACKING within the cut streams' deadline plus 20 ms, and tracks again within
# 5 s of the link's return, nothing restarted), then 5 % loss for 6 s (no unsafe state), then
# 5 +- 2 ms of delay each way for 3 s (tc netem; reported as skipped where the kernel has none).
name: two-carts-link
description: the cart link lossy (1 %), cut for 2 s, lossy again (5 %), delayed (5 +- 2 ms, where tc netem exists)
scenario: bowthorpe2016-us
duration_s: 39
manifests: [imaging-cart, robot-cart]
two_carts_netns: true
steps:
  - {at_s: 6.0, action: link_loss, percent: 1, duration_s: 12}
  - {at_s: 20.0, action: link_partition, duration_s: 2}
  - {at_s: 28.0, action: link_loss, percent: 5, duration_s: 6}
  - {at_s: 35.0, action: link_delay, delay_ms: 5, jitter_ms: 2, duration_s: 3}
