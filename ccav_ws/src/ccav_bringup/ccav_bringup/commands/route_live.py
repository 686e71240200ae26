"""`ccav route --live`: what `ros2 service call /ccav/get_route(s) ...` does on a full install,
against the running graph. Inputs are checked by `ccav_bringup.commands.route` beforehand."""

from __future__ import annotations

import argparse
import json
import time
from collections.abc import Iterable

from ccav_bringup.commands.common import InputError
from ccav_bringup.commands.route_format import print_route, report_batch

DEFERRED_WAIT_S = 1.0  # between two sends of a batch the router deferred whole


class ServiceUnavailable(InputError):
    """The running graph does not answer (or answers malformed data): one line, status 2."""


def signed(request, arguments: argparse.Namespace, service: str):
    """``request`` signed as route client client_cli when ``--keys`` is given."""
    if arguments.keys is None:
        return request
    from ccav_bringup.commands.route import client_key
    from ccav_core.trust import identities
    from ccav_ros.message_signing import sign_client_request

    key = client_key(arguments.keys)
    return sign_client_request(request, identities.CLI_CLIENT, service, time.time_ns(), key)


def route_live(arguments: argparse.Namespace, gamma_mbps: float) -> int:
    """One GetRoute call; the answer printed as `ccav route` prints an offline one."""
    import rclpy

    from ccav_msgs.srv import GetRoute
    from ccav_ros.qos import SERVICE_QOS
    from ccav_ros.service_calls import CALL_ATTEMPTS, call_with_retries

    rclpy.init()
    node = rclpy.create_node("ccav_route_cli")
    try:
        client = node.create_client(GetRoute, "/ccav/get_route", qos_profile=SERVICE_QOS)
        if not client.wait_for_service(timeout_sec=arguments.timeout):
            raise ServiceUnavailable(
                "/ccav/get_route is not available (is the graph running? ./ccav launch)"
            )
        request = GetRoute.Request(
            start_intersection=arguments.start,
            goal_intersection=arguments.goal,
            gamma_mbps=gamma_mbps,
            algorithm=arguments.algorithm,
            allow_gamma_relaxation=arguments.relax,
            seed=arguments.seed,
            best_effort=arguments.best_effort,
            pareto_routes=arguments.pareto,
        )
        response = call_with_retries(
            node,
            client,
            signed(request, arguments, "/ccav/get_route"),
            attempt_timeout_s=arguments.timeout / CALL_ATTEMPTS,
        )
        if response is None:
            raise ServiceUnavailable("/ccav/get_route gave no response")
        return print_route(response_document(response), arguments)
    finally:
        node.destroy_node()
        rclpy.shutdown()


def response_document(response) -> dict:
    """A GetRoute response as `ccav route`'s JSON document."""
    from ccav_core import offline
    from ccav_ros.conversions import route_status_name
    from ccav_ros.route_batch import columns_of_response

    front = (  # empty columns when no front was asked for (a router may send no offsets)
        columns_of_response(response.pareto_front).results()
        if len(response.pareto_front.status)
        else []
    )
    return {
        "status": route_status_name(response.status),
        "message": response.message,
        "algorithm": response.algorithm,
        "trip_duration_s": response.trip_duration_s,
        "length_m": response.length_m,
        "intersections": list(response.intersection_ids),
        "segments": list(response.segment_ids),
        "covered_fraction": response.covered_fraction,
        "cells": list(response.cell_sequence),
        "bs": list(response.bs_sequence),
        "gamma_used_mbps": response.gamma_used_mbps,
        "planning_time_s": response.planning_time_s,
        "uncovered_s": response.uncovered_s,
        "uncovered_stretches": [
            {f: getattr(s, f) for f in ("segment_id", "start_m", "end_m", "duration_s")}
            for s in response.uncovered_stretches
        ],
        "pareto_front": [offline.result_document(r) for r in front],
    }


def route_batch_live(
    arguments: argparse.Namespace, lines: Iterable[str], default_gamma_mbps: float
) -> int:
    """The lines as /ccav/get_routes batches; one JSON answer per line, in order, each starting
    with its line's label (INVALID_QUERY for a line that is no query, as offline); requests the
    router deferred (its work bound) are sent again until answered."""
    import rclpy

    from ccav_core import offline
    from ccav_core.routing.batch import InvalidBatch
    from ccav_core.routing.result import RouteStatus
    from ccav_msgs.srv import GetRoutes
    from ccav_ros.qos import SERVICE_QOS
    from ccav_ros.route_batch import columns_of_response, request_columns
    from ccav_ros.service_calls import CALL_ATTEMPTS, call_with_retries

    queries = [
        (label, message_query(query))
        for label, query in offline.batch_queries(lines, default_gamma_mbps)
    ]
    valid = [q for _, q in queries if isinstance(q, dict)]
    answers: list[dict] = []
    rclpy.init()
    node = rclpy.create_node("ccav_route_cli")
    try:
        client = node.create_client(GetRoutes, "/ccav/get_routes", qos_profile=SERVICE_QOS)
        if valid and not client.wait_for_service(timeout_sec=arguments.timeout):
            raise ServiceUnavailable(
                "/ccav/get_routes is not available (is the graph running? ./ccav launch)"
            )
        for first in range(0, len(valid), arguments.batch_size):
            chunk = valid[first : first + arguments.batch_size]
            results = [None] * len(chunk)
            pending = list(range(len(chunk)))
            waited_s = 0.0
            while pending:  # the ones the router deferred are sent again (>= 1 routed each time)
                asked = [chunk[i] for i in pending]
                columns = request_columns(
                    *([q[k] for q in asked] for k in ("start", "goal", "gamma_mbps", "algorithm")),
                    seeds=[q["seed"] for q in asked],
                )
                request = GetRoutes.Request(requests=columns, omit_paths=True)
                response = call_with_retries(
                    node,
                    client,
                    signed(request, arguments, "/ccav/get_routes"),
                    attempt_timeout_s=arguments.timeout / CALL_ATTEMPTS,
                )
                if response is None or response.status != GetRoutes.Response.STATUS_OK:
                    reason = "no response" if response is None else response.message
                    raise ServiceUnavailable(f"/ccav/get_routes: {reason}")
                try:
                    got = columns_of_response(response.responses).results()
                except (InvalidBatch, ValueError) as error:
                    raise ServiceUnavailable(
                        f"/ccav/get_routes: malformed answer: {error}"
                    ) from None
                if len(got) != len(asked):
                    raise ServiceUnavailable(
                        f"/ccav/get_routes: {len(got)} answers to {len(asked)} requests"
                    )
                if all(r.status is RouteStatus.DEFERRED for r in got):  # this client's budget
                    waited_s += DEFERRED_WAIT_S
                    if waited_s > arguments.timeout:
                        raise ServiceUnavailable(
                            f"/ccav/get_routes: every request deferred for {arguments.timeout:g} s"
                            f" ({got[0].message})"
                        )
                    time.sleep(DEFERRED_WAIT_S)
                    continue
                waited_s = 0.0
                for i, result in zip(pending, got):
                    results[i] = result
                pending = [i for i in pending if results[i].status is RouteStatus.DEFERRED]
            answers += [offline.result_document(r) for r in results]  # as offline
    finally:
        node.destroy_node()
        rclpy.shutdown()
    answered = iter(answers)
    documents = []
    for label, query in queries:
        document = (
            next(answered)
            if isinstance(query, dict)
            else {"status": "INVALID_QUERY", "message": str(query)}
        )
        documents.append({**label, **document})
        print(json.dumps(documents[-1]), flush=True)
    return report_batch(documents)


def message_query(query):
    """A parsed batch query as the request's fields (start, goal, gamma_mbps, algorithm, seed), or
    the InvalidRouteQuery saying why not (also for values the message cannot hold: RIs that are
    not 64-bit integers, a gamma that is not a number, a seed outside uint32; rosidl's C
    conversion would abort the process on them)."""
    from ccav_core import offline

    def integer(value: object, low: int, high: int) -> bool:
        return isinstance(value, int) and not isinstance(value, bool) and low <= value < high

    if isinstance(query, offline.InvalidRouteQuery):
        return query
    seed, gamma = query.get("seed", 0), query["gamma_mbps"]
    if not all(integer(query[end], -(2**63), 2**63) for end in ("start", "goal")):
        return offline.InvalidRouteQuery("start and goal must be 64-bit integers (RI ids)")
    if not integer(seed, 0, 2**32):
        return offline.InvalidRouteQuery("seed must be an integer in [0, 2**32)")
    if not isinstance(gamma, (int, float)) or isinstance(gamma, bool):
        return offline.InvalidRouteQuery("gamma_mbps must be a number")
    return {
        "start": query["start"],
        "goal": query["goal"],
        "gamma_mbps": float(gamma),
        "algorithm": query.get("algorithm", ""),
        "seed": seed,
    }
