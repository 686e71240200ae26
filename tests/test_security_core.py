"""Application-level security in the core: authentication rules and key files, and the estimator's
robustness to senders with valid keys that lie (flooding, zero-rate denial), with its breakdown
points."""

from __future__ import annotations

import json
import math
import os
import stat
import time
from dataclasses import replace

import numpy as np
import pytest
from conftest import SMALL_SCENARIO, ccav
from hypothesis import given, settings
from hypothesis import strategies as st

from ccav_core.cells.estimator import RateMapEstimator
from ccav_core.cells.model_cells import cells_from_model, model_covered_bins
from ccav_core.model.radio import RadioModel
from ccav_core.model.roadnet import manhattan_grid
from ccav_core.model.scenario import load_scenario
from ccav_core.trust import authenticators, canonical, identities, key_files, replay

SCENARIO = load_scenario(str(SMALL_SCENARIO))
NET = SCENARIO.network
ESM = SCENARIO.esm_speeds_mps
GAMMA, EPSILON = SCENARIO.gamma_mbps, SCENARIO.epsilon
PASSES = 10  # survey passes, as the demo's min_samples


def new_estimator(**limits) -> RateMapEstimator:
    return RateMapEstimator(
        NET,
        SCENARIO.bs_xy_m,
        SCENARIO.bin_length_m,
        SCENARIO.speed_classes_mps,
        SCENARIO.gamma_levels_mbps,
        PASSES,
        **limits,
    )


def surveyed(radio: RadioModel, **limits) -> RateMapEstimator:
    """Every bin and BS reported once by each of PASSES survey AVs, at the ESM speed."""
    estimator = new_estimator(**limits)
    layout = estimator.layout
    k_bs = len(SCENARIO.bs_xy_m)
    segment = np.repeat(layout.bin_segment, k_bs)
    offset = np.repeat(0.5 * (layout.bin_start_m + layout.bin_end_m), k_bs)
    xy = np.repeat(layout.bin_center_xy_m, k_bs, axis=0)
    bs = np.tile(np.arange(k_bs), layout.n_bins)
    rng = np.random.default_rng(3)
    for survey_pass in range(PASSES):
        rate = radio.sample_rate_mbps(bs, xy, ESM[segment], rng)
        estimator.add_reports(
            bs,
            xy[:, 0],
            xy[:, 1],
            ESM[segment],
            rate,
            segment,
            offset,
            [f"survey_{survey_pass}"] * len(bs),
        )
    return estimator


def liar_reports(
    estimator: RateMapEstimator, bins: np.ndarray, bs: int, rate_mbps: float, count: int
):
    """`count` reports of one sender, spread over `bins` (their centres, GPS only)."""
    layout = estimator.layout
    chosen = np.resize(bins, count)
    xy = layout.bin_center_xy_m[chosen]
    return (
        np.full(count, bs),
        xy[:, 0],
        xy[:, 1],
        ESM[layout.bin_segment[chosen]],
        np.full(count, rate_mbps),
    )


RADIO = SCENARIO.radio_model()


def test_a_flooding_sender_does_not_grow_cells_into_a_dead_zone() -> None:
    """One AV with a valid key floods 336,000 reports of 75 Mbit/s for one BS into the bins outside
    its cell (the flooding attack of docs/security.md): its one vote per bin cannot outweigh the
    survey's."""
    for limited in (True, False):
        estimator = surveyed(RADIO)
        honest = estimator.cells(GAMMA, EPSILON, ESM)
        bs = 0
        dead = np.flatnonzero(~estimator.covered_bins(GAMMA, EPSILON, ESM)[:, bs])
        attack = liar_reports(estimator, dead, bs, 75.0, 336_000)
        senders = (
            ["av_0007"] * 336_000 if limited else None
        )  # None: every report counts (security off)
        estimator.add_reports(*attack, senders=senders)
        attacked = estimator.cells(GAMMA, EPSILON, ESM)
        grown = attacked.cells[bs].covered_length_m - honest.cells[bs].covered_length_m
        if limited:
            assert attacked.cells == honest.cells
            assert 336_000 - estimator.rejections["duplicate_vote"] <= len(
                dead
            )  # a vote per bin at most
        else:
            assert grown > 1000.0  # the same flood without sender limits: the attack works


def test_zero_rate_denial_by_two_stolen_keys_does_not_erase_a_cell() -> None:
    """Two AVs with valid keys send 57,600 zero-rate reports each over a BS's cell: with
    trim_senders = 2 their votes are the ones left out, so every bin the honest votes alone cover
    stays covered (cells may still differ at bins only the trimmed honest estimate covered);
    without it the BS's cells are erased."""
    for trim in (2, 0):
        estimator = surveyed(RADIO, trim_senders=trim)
        honest = estimator.cells(GAMMA, EPSILON, ESM)
        bs = honest.cells[int(np.argmax([c.covered_length_m for c in honest.cells]))].bs_id
        inside = np.flatnonzero(estimator.covered_bins(GAMMA, EPSILON, ESM)[:, bs])
        for stolen in ("av_0003", "av_0004"):
            estimator.add_reports(
                *liar_reports(estimator, inside, bs, 0.0, 57_600), senders=[stolen] * 57_600
            )
        attacked = estimator.cells(GAMMA, EPSILON, ESM)

        def held_m(cell_map, bs: int = bs) -> float:  # the road the BS's cells hold
            return sum(c.covered_length_m for c in cell_map.cells if c.bs_id == bs)

        if trim:  # every bin the honest votes alone cover stays covered (the breakdown point)
            untrimmed = surveyed(RADIO, trim_senders=0).covered_bins(GAMMA, EPSILON, ESM)[:, bs]
            after = estimator.covered_bins(GAMMA, EPSILON, ESM)[:, bs]
            assert untrimmed.any() and not (untrimmed & ~after).any()
        else:
            assert held_m(attacked) < 0.5 * held_m(honest)


def test_honest_senders_still_give_exactly_the_model_cells() -> None:
    """The no-liar behaviour: noiseless reports from distinct senders, with the sender limits on."""
    quiet = RadioModel(
        NET,
        SCENARIO.bs_xy_m,
        replace(SCENARIO.radio, hardening_scale=0.0, measurement_noise_std=0.0),
        SCENARIO.seed,
    )
    estimator = surveyed(quiet, trim_senders=1, sender_rate_per_s=1.0, sender_burst=1e6)
    for gamma in SCENARIO.gamma_levels_mbps:
        assert (
            estimator.cells(gamma, EPSILON, ESM).cells
            == cells_from_model(
                NET, quiet, SCENARIO.bs_xy_m, ESM, gamma, EPSILON, SCENARIO.bin_length_m
            ).cells
        )
        np.testing.assert_array_equal(
            estimator.covered_bins(gamma, EPSILON, ESM),
            model_covered_bins(estimator.layout, quiet, ESM, gamma, EPSILON),
        )


# ---------------------------------------------------------------------- breakdown points, one bin
TINY = manhattan_grid(2, 2)
BELOW, ABOVE = 30.0, 60.0  # rates below / above gamma = 55


def one_bin_covered(
    honest_above: int, honest_below: int, liar_rates: list[float], trim: int, min_samples: int
) -> bool:
    estimator = RateMapEstimator(
        TINY, TINY.intersection_xy_m[:1], 10.0, (10.0,), (55.0,), min_samples, trim_senders=trim
    )
    rates = [ABOVE] * honest_above + [BELOW] * honest_below + liar_rates
    n = len(rates)
    senders = [f"honest_{i}" for i in range(honest_above + honest_below)] + [
        f"liar_{i}" for i in range(len(liar_rates))
    ]
    estimator.add_reports(
        np.zeros(n),
        np.zeros(n),
        np.zeros(n),
        np.full(n, 10.0),
        rates,
        np.zeros(n),
        np.full(n, 1.0),
        senders,
    )
    return bool(estimator.covered_bins(55.0, 0.05, np.full(TINY.n_segments, 10.0))[0, 0])


def honest_share_above(above: int, below: int, left_out: int, highest: bool) -> float:
    """P(rate > gamma) of honest votes alone with their `left_out` highest (or lowest) votes left
    out: sorted votes, written independently of the estimator's counters."""
    votes = sorted([0] * below + [1] * above)
    kept = votes[: len(votes) - left_out] if highest else votes[left_out:]
    return sum(kept) / len(kept)


@settings(max_examples=300, deadline=None)
@given(
    above=st.integers(0, 60),
    below=st.integers(0, 60),
    trim=st.integers(0, 4),
    data=st.data(),
)
def test_up_to_trim_liars_neither_uncover_nor_cover_a_bin(above, below, trim, data) -> None:
    """The breakdown point (RateMapEstimator): a bin with >= min_samples honest votes, and up to
    k = trim_senders liars voting anything. If the honest votes without their k highest show it
    covered, it stays covered; if they show it uncovered without their k lowest, it stays
    uncovered."""
    if above + below < 10:
        above += 10 - (above + below)
    liars = data.draw(st.lists(st.sampled_from([0.0, BELOW, ABOVE]), max_size=trim))
    covered = one_bin_covered(above, below, liars, trim, min_samples=10)
    if honest_share_above(above, below, trim, highest=True) >= 0.95:
        assert covered
    if honest_share_above(above, below, trim, highest=False) < 0.95:
        assert not covered


@settings(max_examples=150, deadline=None)
@given(n=st.integers(10, 40), trim=st.integers(0, 3), data=st.data())
def test_a_dead_bin_needs_many_liars_to_be_covered(n, trim, data) -> None:
    """n honest votes below gamma: fewer than k + (1 - eps)(n - k)/eps liars cannot cover it
    (k = trim_senders; 191 for n = 10, k = 0), and that many can (the bound is tight)."""
    bound = trim + math.ceil(0.95 * (n - trim) / 0.05 - 1e-9)
    liars = data.draw(st.integers(0, bound - 1))
    assert not one_bin_covered(0, n, [ABOVE] * liars, trim, min_samples=10)
    assert one_bin_covered(0, n, [ABOVE] * bound, trim, min_samples=10)


def test_an_unreported_bin_needs_min_samples_distinct_senders() -> None:
    estimator = RateMapEstimator(TINY, TINY.intersection_xy_m[:1], 10.0, (10.0,), (55.0,), 10)
    n = 5000
    for senders in (["one_liar"] * n, [f"liar_{i % 8}" for i in range(n)]):  # 9 senders in all
        estimator.add_reports(
            np.zeros(n),
            np.zeros(n),
            np.zeros(n),
            np.full(n, 10.0),
            np.full(n, ABOVE),
            np.zeros(n),
            np.full(n, 1.0),
            senders,
        )
        assert not estimator.covered_bins(55.0, 0.05, np.full(TINY.n_segments, 10.0))[0, 0]
    assert estimator.sample_counts(np.full(TINY.n_segments, 10.0))[0, 0] == 9


def test_sender_rate_limit_is_a_token_bucket() -> None:
    estimator = RateMapEstimator(
        TINY,
        TINY.intersection_xy_m[:1],
        10.0,
        (10.0,),
        (55.0,),
        1,
        sender_rate_per_s=2.0,
        sender_burst=5,
    )
    length = TINY.segment_length_m[0]

    def send(count: int, now_s: float, sender: str = "av") -> int:
        offsets = np.linspace(0.5, length - 0.5, count)  # distinct bins: no duplicate votes
        return estimator.add_reports(
            np.zeros(count),
            np.zeros(count),
            np.zeros(count),
            np.full(count, 10.0),
            np.full(count, ABOVE),
            np.zeros(count),
            offsets,
            [sender] * count,
            now_s,
        )

    assert send(8, 0.0) == 5 and estimator.rejections["rate_limited"] == 3
    assert send(1, 0.1) == 0  # 0.2 tokens
    assert send(8, 1.6, "other") == 5  # buckets are per sender
    assert estimator.rejections["rate_limited"] == 3 + 1 + 3


# ---------------------------------------------------------------------- authentication rules
FIELDS = dict(
    av_id="av_0001",
    frame_id="map",
    stamp_ns=1_700_000_000_123,
    bs_id=3,
    xyz_m=(10.0, 20.0, 0.0),
    segment_id=-1,
    offset_m=math.nan,
    speed_mps=10.0,
    rate_mbps=60.0,
    sequence=41,
)


@settings(max_examples=60, deadline=None)
@given(field=st.sampled_from(sorted(FIELDS)), seed=st.integers(0, 2**16))
def test_a_report_mac_covers_every_field(field, seed) -> None:
    key = bytes(range(32))
    tag = canonical.hmac_tag(key, canonical.report_bytes(**FIELDS))
    rng = np.random.default_rng(seed)
    value = FIELDS[field]
    changed = {
        "av_id": "av_0002",
        "frame_id": "odom",
        "xyz_m": (10.0, 20.0, float(rng.integers(1, 9))),
    }.get(field, value + int(rng.integers(1, 9)) if isinstance(value, int) else 1.5)
    assert canonical.hmac_ok(key, canonical.report_bytes(**FIELDS), tag)
    assert not canonical.hmac_ok(key, canonical.report_bytes(**{**FIELDS, field: changed}), tag)
    assert not canonical.hmac_ok(bytes(32), canonical.report_bytes(**FIELDS), tag)


def test_a_batch_encoding_covers_every_column() -> None:
    columns = {name: np.arange(3) + 1 for name, _ in canonical.BATCH_COLUMNS}
    base = canonical.batch_bytes("bs_0", "map", 5, 7, ["a", "b", "c"], columns)
    variants = [
        canonical.batch_bytes("bs_1", "map", 5, 7, ["a", "b", "c"], columns),
        canonical.batch_bytes("bs_0", "map", 5, 8, ["a", "b", "c"], columns),
        canonical.batch_bytes("bs_0", "map", 5, 7, ["a", "bc", ""], columns),
        canonical.batch_bytes("bs_0", "map", 5, 7, ["a", "b"], columns),
    ]
    for name, _ in canonical.BATCH_COLUMNS:
        variants.append(
            canonical.batch_bytes(
                "bs_0", "map", 5, 7, ["a", "b", "c"], {**columns, name: np.array([1, 2, 4])}
            )
        )
        variants.append(
            canonical.batch_bytes(
                "bs_0", "map", 5, 7, ["a", "b", "c"], {**columns, name: np.array([1, 2])}
            )
        )
    assert len({base, *variants}) == len(variants) + 1


def test_the_authenticator_rejects_unknown_forged_and_replayed_reports() -> None:
    keyring = key_files.Keyring(
        {"av_0": bytes(32), "av_1": bytes([1] * 32)}, {"bs_0": bytes([2] * 32)}
    )
    checker = authenticators.ReportAuthenticator(keyring, replay_window_s=10.0)

    def report(av: str, sequence: int, stamp_ns: int, key: bytes | None = None):
        data = canonical.report_bytes(
            **{**FIELDS, "av_id": av, "sequence": sequence, "stamp_ns": stamp_ns}
        )
        return (
            av,
            data,
            canonical.hmac_tag(keyring.avs.get(av, bytes(32)) if key is None else key, data),
            sequence,
            stamp_ns,
        )

    assert checker.check_report(*report("av_0", 5, 100 * 10**9)) is None
    assert (
        checker.check_report(*report("av_0", 5, 100 * 10**9)) == "replayed"
    )  # the same report again
    assert checker.check_report(*report("av_0", 4, 101 * 10**9)) == "replayed"
    assert checker.check_report(*report("av_0", 6, 2**62)) is None  # stamped far ahead ...
    assert checker.check_report(*report("av_0", 7, 95 * 10**9)) is None  # ... locks nothing out
    future = time.time_ns() + 61 * 10**9  # a sequence ahead of the clock by more than the window
    assert checker.check_report(*report("av_0", future, 96 * 10**9)) == "future"
    assert (
        checker.check_report(*report("av_0", 8, 96 * 10**9), now_ns=200 * 10**9) == "stale"
    )  # behind the clock
    assert checker.check_report(*report("av_0", 9, 195 * 10**9), now_ns=200 * 10**9) is None
    assert checker.check_report(*report("mallory", 1, 0)) == "unknown_sender"
    assert (
        checker.check_report(*report("av_1", 1, 0, key=bytes(32))) == "bad_mac"
    )  # another AV's key
    data = canonical.batch_bytes(
        "bs_0", "map", 0, 1, [], {name: [] for name, _ in canonical.BATCH_COLUMNS}
    )
    relay_tag = canonical.hmac_tag(keyring.relays["bs_0"], data)
    assert checker.check_batch("bs_0", data, relay_tag, 1, 0, ["av_0", "av_1"]) is None
    assert (
        checker.check_batch("bs_9", data, relay_tag, 2, 0, ["av_0"] * 40) == "unknown_sender"
    )  # unknown relay
    assert (
        checker.check_batch("bs_0", data, relay_tag, 3, 0, ["av_0", "mallory"]) == "unknown_sender"
    )  # row
    assert dict(checker.rejections) == {
        "unknown_sender": 43,
        "bad_mac": 1,
        "replayed": 2,
        "stale": 1,
        "future": 1,
    }


def test_provisioned_keys_sign_verify_and_are_private(tmp_path) -> None:
    keys = key_files.provision(tmp_path / "keys", identities.av_ids(3), range(2))
    for name in (key_files.KEYRING_FILE, "ratemap.pem", "allocator.pem", "cell_controller_1.pem"):
        assert stat.S_IMODE(os.stat(keys / name).st_mode) == 0o600, name
    assert stat.S_IMODE(os.stat(keys).st_mode) == 0o700
    keyring = key_files.load_keyring(keys / key_files.KEYRING_FILE)
    assert sorted(keyring.avs) == ["av_0000", "av_0001", "av_0002"] and sorted(keyring.relays) == [
        "bs_0",
        "bs_1",
    ]
    trust = key_files.load_trust(keys / key_files.TRUST_FILE)
    signature = key_files.load_signing_key(key_files.signing_key_path(keys, "ratemap")).sign(
        b"cells"
    )
    assert trust.verify("ratemap", b"cells", signature)
    assert not trust.verify("allocator", b"cells", signature)  # another role's key
    assert not trust.verify("ratemap", b"cells!", signature)
    assert not trust.verify("nobody", b"cells", signature)
    assert identities.expected_signer("CellControl", 1) == "cell_controller_1"
    os.chmod(keys / key_files.KEYRING_FILE, 0o644)
    with pytest.raises(key_files.KeyFileError, match="0600"):
        key_files.load_keyring(keys / key_files.KEYRING_FILE)
    (keys / "bad.json").write_text(
        json.dumps({"format": key_files.KEYRING_FORMAT, "avs": {"a": "zz"}, "relays": {}})
    )
    os.chmod(keys / "bad.json", 0o600)
    with pytest.raises(key_files.KeyFileError, match="not hex"):
        key_files.load_keyring(keys / "bad.json")
    with pytest.raises(key_files.KeyFileError):
        key_files.load_trust(keys / "missing.json")


def test_sequence_numbers_rise_across_restarts() -> None:
    first = replay.SequenceCounter()
    numbers = [first.next() for _ in range(1000)]
    assert all(b > a for a, b in zip(numbers, numbers[1:]))
    assert replay.SequenceCounter().next() > numbers[-1]  # a restarted sender is not a replay


def test_keys_generate_writes_a_private_keys_directory(tmp_path) -> None:

    out = tmp_path / "keys"
    result = ccav(
        "keys", "generate", "--avs", "5", "--out", str(out), "--scenario", str(SMALL_SCENARIO)
    )
    assert result.returncode == 0, result.stderr
    assert "5 AV keys, 2 BS relay keys, 5 signing keys" in result.stdout
    assert sorted(p.name for p in out.iterdir()) == [
        "allocator.pem",
        "cell_controller_0.pem",
        "cell_controller_1.pem",
        "fleet.pem",
        "keyring.json",
        "ratemap.pem",
        "trust.json",
    ]
    assert all(
        stat.S_IMODE(p.stat().st_mode) == 0o600
        for p in out.iterdir()
        if p.name != key_files.TRUST_FILE
    )
    assert sorted(key_files.load_trust(out / key_files.TRUST_FILE).roles) == sorted(
        identities.signer_roles(range(2))
    )


def test_sender_votes_survive_a_state_round_trip() -> None:
    rows = 6
    offsets = np.linspace(1.0, NET.segment_length_m[0] - 1.0, rows)  # six bins of segment 0

    def send(target: RateMapEstimator, now_s: float) -> int:
        return target.add_reports(
            np.zeros(rows),
            np.zeros(rows),
            np.zeros(rows),
            np.full(rows, 10.0),
            np.full(rows, ABOVE),
            np.zeros(rows),
            offsets,
            ["a"] * rows,
            now_s,
        )

    estimator = new_estimator(sender_rate_per_s=1.0, sender_burst=3)
    assert send(estimator, 0.0) == 3  # the bucket admits the first three rows
    restored = new_estimator(sender_rate_per_s=1.0, sender_burst=3)
    restored.votes.restore(estimator.votes.state())
    assert (
        send(restored, 0.5) == 0 and restored.rejections["rate_limited"] == 6
    )  # its bucket is still empty
    assert (
        send(restored, 10.0) == 0 and restored.rejections["duplicate_vote"] == 3
    )  # rows 0-2: voted already
    assert restored.votes.pairs == estimator.votes.pairs
    with pytest.raises(ValueError):
        restored.votes.restore({**estimator.votes.state(), "tokens": np.zeros(2)})


@settings(max_examples=40, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    n_reports=st.integers(1, 300),
    forgotten=st.sets(st.sampled_from(["a", "b", "c"]), max_size=3),
)
def test_forgetting_senders_leaves_the_counts_of_the_others_reports(
    seed, n_reports, forgotten
) -> None:
    """A revoked AV's votes taken back (forget_senders): the counts equal those of the same
    batches without its reports (duplicates, rate limits and reverse-segment twins included);
    the votes stay consistent through a checkpoint, and the forgotten AV may vote anew."""
    rng = np.random.default_rng(seed)
    segment = rng.integers(0, NET.n_segments, n_reports)
    columns = (
        rng.integers(0, len(SCENARIO.bs_xy_m), n_reports),
        np.zeros(n_reports),
        np.zeros(n_reports),
        rng.choice(np.asarray(SCENARIO.speed_classes_mps), n_reports),
        rng.uniform(0.0, 100.0, n_reports),
        segment,
        rng.uniform(0.0, 1.0, n_reports) * NET.segment_length_m[segment],
    )
    senders = rng.choice(["a", "b", "c"], n_reports).tolist()
    batches = np.array_split(np.arange(n_reports), 3)
    everyone, without = (new_estimator(sender_rate_per_s=2.0, sender_burst=40) for _ in range(2))
    for t_s, rows in enumerate(batches):
        everyone.add_reports(*(c[rows] for c in columns), [senders[i] for i in rows], t_s)
        kept = [i for i in rows if senders[i] not in forgotten]
        without.add_reports(*(c[kept] for c in columns), [senders[i] for i in kept], t_s)
    votes_before = everyone.votes.pairs
    taken_back = everyone.forget_senders(sorted(forgotten) + ["never_seen"])
    assert np.array_equal(everyone.counts, without.counts)
    assert everyone.votes.pairs == without.votes.pairs == votes_before - taken_back
    restored = new_estimator(sender_rate_per_s=2.0, sender_burst=40)
    restored.restore(everyone.state())
    for sender in forgotten:  # votes anew where it had voted, once its bucket refilled
        assert restored.add_reports(*(c[:1] for c in columns), [sender], 1e6) == 1


def test_a_checkpoint_of_votes_without_levels_is_refused() -> None:
    """Checkpoints from before votes kept their level (``votes_pairs``) cannot be taken back
    per sender: restore refuses them (the node starts empty, counted)."""
    from ccav_core.cells.estimator import RateMapError

    estimator = new_estimator()
    state = estimator.state()
    state["votes_pairs"] = state.pop("votes_ballots")
    with pytest.raises(RateMapError, match="votes_pairs"):
        new_estimator().restore(state)
