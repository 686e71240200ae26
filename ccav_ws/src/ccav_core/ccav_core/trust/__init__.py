"""Untrusted input: validation of every message, application-level authentication.

DDS Security is not in the Fast DDS build used here, so CCAV authenticates above DDS (all pure
Python; the ROS side is ccav_ros.security and ccav_ros.message_signing):

- ``identities``: who holds keys (AVs, BS relays, route clients, signing roles) and which role signs
  which message kind (``expected_signer``);
- ``key_files``: the keys directory (keyring, signing keys, trust file) and ``provision``;
- ``canonical``: the canonical encodings of rate reports and relayed batches and their
  HMAC-SHA256 tags;
- ``replay``: sequence numbers that must rise and stamps that must be fresh;
- ``authenticators``: the receivers' checks of HMAC-tagged reports, batches, tracked routes and
  route requests;
- ``envelope``: maps (GammaCellMap, EffectiveSpeedMap, ChannelAllocation, CellControl) and the
  fleet's trip results, AV states, scenario and simulated clock signed with Ed25519 by the node
  that owns them, checked on their bytes against the trust file; ``status_signature``: the same
  for diagnostics statuses;
- ``key_admin``: key rotation and revocation; ``validation``: every message's bounds.
"""
