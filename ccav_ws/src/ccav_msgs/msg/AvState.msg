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
