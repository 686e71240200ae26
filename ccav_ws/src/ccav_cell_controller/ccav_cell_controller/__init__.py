"""CCAV per-BS cell controller (Lemma 1) and channel allocator (Lemma 2) nodes; builds the
effective speed map.
"""
