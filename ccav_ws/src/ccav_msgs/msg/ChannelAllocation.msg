# Frequency channels per cell (paper, Lemma 2). Published by the allocator on
# /ccav/channel_allocation (transient local, reliable); controllers apply their entry.

std_msgs/Header header
uint64 revision
string objective                  # the Pareto point chosen, e.g. "max_total_throughput"
float64 total_channels            # B_0
float64 granularity               # smallest assignable channel fraction (0: continuous)
int32[] bs_ids
float64[] channels                # same length as bs_ids
float64[] cell_flows_av_per_min   # resulting F_m per cell
float64 road_throughput_av_per_min
uint64 signer_sequence            # rises with each message its signer publishes, across restarts
builtin_interfaces/Time expires   # wall clock: refused after it (a replay); re-signed before it
string key_id                     # signing role (ccav_core.trust.identities.expected_signer)
uint8[] signature                 # Ed25519 over the topic and the serialized message before these
                                  # 64 bytes (ccav_core.trust.envelope); empty when security is off
