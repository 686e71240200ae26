# The part of one directed road segment that lies inside a gamma-rate cell. A segment wholly in
# the cell (an edge of G_cell^m) has start_m = 0 and end_m = its length; a segment split between
# two cells has the covered interval of this cell.

int64 segment_id
float64 start_m                   # from the segment's start intersection
float64 end_m
