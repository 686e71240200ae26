# A simulated AV's state, for visualisation and evaluation. Published on /ccav/av_states.

std_msgs/Header header            # frame_id: "map"
string av_id
uint64 trip_id
geometry_msgs/Pose pose           # map frame, metres
int64 segment_id
float64 offset_m
float64 speed_mps
int32 serving_bs_id               # -1 when no BS serves it at gamma
float64 rate_mbps                 # the rate it measures now (radio model, with noise)

# Signed, as the last four fields. On /ccav/av_states (security on): by the fleet's Ed25519 key
# (role "fleet", ccav_core.trust.envelope, like the maps and trip results: signer_sequence rising,
# expires, key_id "fleet", a 64-byte signature over the topic and the serialized message).
# On /ccav/track_progress: the HMAC-SHA256 of the keyring key of AV `key_id` (the key its
# TrackRoute goal named) over ccav_ros.message_signing.canonical_bytes, signer_sequence
# strictly increasing per key (replay guard). Empty with security off.
uint64 signer_sequence
builtin_interfaces/Time expires
string key_id
uint8[] signature
