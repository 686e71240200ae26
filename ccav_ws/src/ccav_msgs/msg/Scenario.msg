# The scenario the fleet runs, as one self-contained YAML document (road network file and BS
# sites embedded: ccav_core.model.scenario.self_contained_yaml), so that a recording can be
# evaluated alone, anywhere (ccav eval). Published on /ccav/scenario, transient local.

string data

# Signed by the fleet's Ed25519 key with security on (role "fleet", ccav_core.trust.envelope, like
# the maps); empty with security off.
uint64 signer_sequence
builtin_interfaces/Time expires
string key_id
uint8[] signature
