# All gamma-rate cells for one gamma, as estimated from rate reports. Published by ccav_ratemap
# on /ccav/cell_maps/gamma_<gamma> (transient local, reliable); revision increases with every
# recomputation.

std_msgs/Header header            # frame_id: "map"
uint64 revision
float64 gamma_mbps
float64 epsilon
float64 bin_length_m
uint64 esm_revision               # the effective speed map the cells were judged at
uint64 reports_used               # accepted reports behind this estimate
GammaCell[] cells
uint64 signer_sequence            # rises with each message its signer publishes, across restarts
builtin_interfaces/Time expires   # wall clock: refused after it (a replay); re-signed before it
string key_id                     # signing role (ccav_core.trust.identities.expected_signer)
uint8[] signature                 # Ed25519 over the topic and the serialized message before these
                                  # 64 bytes (ccav_core.trust.envelope); empty when security is off
