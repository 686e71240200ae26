"""The one base of CCAV's typed errors.

Every error a user's input can cause (a bad scenario, network, radio setting, cell map, query,
bag...) derives from ``CcavError``; front ends catch that one class (the ``ccav`` CLI prints
``ccav: <message>`` and exits 2). It is a ``ValueError``, so existing ``except ValueError``
handlers keep working.
"""

from __future__ import annotations


class CcavError(ValueError):
    """Bad input to CCAV, with a message that says what and where."""
