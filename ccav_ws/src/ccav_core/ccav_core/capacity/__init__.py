"""Capacity-aware routing and admission (the paper's future work, section V): bookings of every
tracked route's stays under each BS, and routes that never take a BS above its N."""
