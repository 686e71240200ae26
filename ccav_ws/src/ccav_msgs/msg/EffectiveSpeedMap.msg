# The effective speed map (ESM, paper section II-A): the speed AVs drive on each road segment,
# from the cell controllers' optimal speeds v* (Lemma 1), capped by each segment's speed limit.
# Published on /ccav/esm (transient local, reliable).

std_msgs/Header header
uint64 revision
int64[] segment_ids
float64[] speeds_mps              # same length as segment_ids
string key_id                     # signing role (ccav_core.auth.expected_signer)
uint8[] signature                 # Ed25519 over this message's CDR serialization with signature
                                  # empty (ccav_ros.auth); empty when security is off
