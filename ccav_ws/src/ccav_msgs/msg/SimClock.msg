# The fleet's simulated time, signed: what the router books capacity by. Published on
# /ccav/sim_clock with every /clock tick. /clock (rosgraph_msgs/Clock, for ROS tools with
# use_sim_time) cannot carry a signature, so no CCAV node reads it.

builtin_interfaces/Time clock

# Signed by the fleet's Ed25519 key with security on (role "fleet", ccav_core.trust.envelope, like
# the maps); empty with security off.
uint64 signer_sequence
builtin_interfaces/Time expires
string key_id
uint8[] signature
