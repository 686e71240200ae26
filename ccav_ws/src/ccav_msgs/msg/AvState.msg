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

# Set on /ccav/track_progress with security on (empty elsewhere): the HMAC-SHA256 of the keyring
# key of AV `key_id` (the key its TrackRoute goal named) over
# ccav_ros.message_signing.canonical_bytes.
string key_id
uint64 sequence                   # strictly increasing per key (replay guard)
uint8[] signature
