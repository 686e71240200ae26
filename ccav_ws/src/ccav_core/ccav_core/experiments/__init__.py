"""The paper's numerical results: the routing experiment, trip metrics, figures (matplotlib's
object API).
"""
