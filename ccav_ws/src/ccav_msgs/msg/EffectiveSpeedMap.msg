# The effective speed map (ESM, paper section II-A): the speed AVs drive on each road segment,
# from the cell controllers' optimal speeds v* (Lemma 1), capped by each segment's speed limit.
# Published on /ccav/esm (transient local, reliable).

std_msgs/Header header
uint64 revision
int64[] segment_ids
float64[] speeds_mps              # same length as segment_ids
uint64 signer_sequence            # rises with each message its signer publishes, across restarts
builtin_interfaces/Time expires   # wall clock: refused after it (a replay); re-signed before it
string key_id                     # signing role (ccav_core.trust.identities.expected_signer)
uint8[] signature                 # Ed25519 over the topic and the serialized message before these
                                  # 64 bytes (ccav_core.trust.envelope); empty when security is off
