"""gamma-rate cells (paper, section II-B): cell types, bins, the cell builder, model (ground-truth)
cells, the report estimator, G_BS.
"""
