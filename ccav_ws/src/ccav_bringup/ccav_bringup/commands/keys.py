"""`ccav keys generate|rotate|revoke`: key material for authenticated reports and signed maps."""

from __future__ import annotations

import argparse
import pathlib

from ccav_bringup.commands.common import (
    InputError,
    add_scenario_argument,
    non_negative_int_argument,
)


def add_parser(commands: argparse._SubParsersAction) -> None:
    parser = commands.add_parser(
        "keys", help="key material for authenticated reports and signed maps"
    )
    keys_commands = parser.add_subparsers(dest="keys_command", required=True)
    generate = keys_commands.add_parser(
        "generate",
        help="a keys directory: keyring.json (AV, BS relay and route client "
        "HMAC keys), <role>.pem (Ed25519, per signing node), trust.json",
    )
    generate.add_argument(
        "--avs",
        type=non_negative_int_argument,
        required=True,
        help="AV ids av_0000 ... in the keyring",
    )
    generate.add_argument(
        "--out", required=True, help="directory to write (created 0700; files 0600)"
    )
    generate.add_argument(
        "--force",
        action="store_true",
        help="replace the keys a directory already holds (default: refuse)",
    )
    add_scenario_argument(generate)
    generate.set_defaults(handler=run_generate)
    for name, handler, text in (
        (
            "rotate",
            run_rotate,
            "a fresh key for an AV, a BS relay (bs_<id>), a route client (client_fleet, "
            "client_cli) or a signing role; the old one is refused from then on (a stolen key "
            "stops working)",
        ),
        (
            "revoke",
            run_revoke,
            "remove an AV, a BS relay, a route client or a signing role from the keys; its "
            "messages are refused",
        ),
    ):
        command = keys_commands.add_parser(
            name, help=text + "; running nodes reload the keys within a second"
        )
        command.add_argument(
            "identity", help="e.g. av_0003, bs_2, client_cli, ratemap, cell_controller_4"
        )
        command.add_argument(
            "--keys",
            required=True,
            metavar="DIR",
            help="the keys directory (a run's is <bag>.keys/)",
        )
        command.set_defaults(handler=handler)


def existing_keys(directory: pathlib.Path) -> list[pathlib.Path]:
    """The key files `directory` already holds (keyring, trust file, signing keys)."""
    from ccav_core.trust import key_files

    if not directory.is_dir():
        return []
    named = [directory / key_files.KEYRING_FILE, directory / key_files.TRUST_FILE]
    return [p for p in named if p.exists()] + sorted(directory.glob("*.pem"))


def run_rotate(arguments: argparse.Namespace) -> int:
    from ccav_core.trust import key_admin

    print(key_admin.rotate(require_keys_dir(arguments.keys), arguments.identity))
    return 0


def run_revoke(arguments: argparse.Namespace) -> int:
    from ccav_core.trust import key_admin

    print(key_admin.revoke(require_keys_dir(arguments.keys), arguments.identity))
    return 0


def require_keys_dir(path: str) -> pathlib.Path:
    directory = pathlib.Path(path)
    if not existing_keys(directory):
        raise InputError(f"--keys {directory}: no keys there (ccav keys generate --out DIR)")
    return directory


def run_generate(arguments: argparse.Namespace) -> int:
    from ccav_core.model.scenario import load_scenario
    from ccav_core.trust import identities, key_files

    directory = pathlib.Path(arguments.out)
    present = existing_keys(directory)
    if present and not arguments.force:
        raise InputError(
            f"keys generate: {directory} already holds keys ({present[0].name}"
            f"{f' and {len(present) - 1} more' if len(present) > 1 else ''}); "
            "--force replaces them (nodes and AVs holding the old keys are then refused)"
        )
    bs_count = len(load_scenario(arguments.scenario).bs_xy_m)
    if arguments.force:
        for path in present:  # no signing key of a former BS count left behind
            path.unlink()
    key_files.provision(directory, identities.av_ids(arguments.avs), range(bs_count))
    print(
        f"wrote {directory}: {arguments.avs} AV keys, {bs_count} BS relay keys, "
        f"{len(identities.signer_roles(range(bs_count)))} signing keys, {key_files.TRUST_FILE}"
    )
    return 0
