# A stretch of a route outside every gamma-rate cell of the map the answer was served on.

int64 segment_id
float64 start_m                   # offsets along the segment
float64 end_m
float64 duration_s                # (end_m - start_m) / the segment's ESM speed
