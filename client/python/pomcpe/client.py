"""PomcpeClient: one connection to a pomcpe-server and the sessions it made.

Every method raises grpc.RpcError with the server's status code and message
on failure: INVALID_ARGUMENT (a field out of range; the message names it),
NOT_FOUND (an unknown session or domain), FAILED_PRECONDITION (an
observation impossible from the belief, or an episode that has ended),
UNAUTHENTICATED / PERMISSION_DENIED (a session's token missing or wrong),
RESOURCE_EXHAUSTED (a server limit). Calls that fail UNAVAILABLE (a replica
that died, a session store briefly away) are retried with backoff for up to
retry_for_s seconds first; advance() sends the step the session is at, so a
retried step is never applied twice.
"""

import random
import time
from typing import Callable, Dict, List, Optional, Sequence, Tuple, TypeVar, Union

import grpc
from google.protobuf import duration_pb2

from pomcpe.v1 import planner_service_pb2 as pb
from pomcpe.v1 import planner_service_pb2_grpc as pb_grpc

T = TypeVar("T")
Metadata = List[Tuple[str, str]]


class PomcpeClient:
    """A client of one server; not thread-safe (one per thread)."""

    def __init__(self, address: str, timeout_s: float = 60.0,
                 channel: Optional[grpc.Channel] = None, tls_ca: Optional[str] = None,
                 tls_cert: Optional[str] = None, tls_key: Optional[str] = None,
                 auth_token: Optional[str] = None, retry_for_s: float = 30.0) -> None:
        """address: HOST:PORT of the server. timeout_s: each call's deadline,
        in seconds. tls_ca: path of PEM CA certificates to verify a TLS
        server with (None: plaintext); tls_cert / tls_key: a client
        certificate for mutual TLS; auth_token: the server's
        --auth_token_file token, if it has one. retry_for_s: how long, in
        seconds, calls that fail UNAVAILABLE are retried: longer than a
        replica's death or a Redis Sentinel failover, including one failed
        election (docs/deploying.md).

        The client keeps the token of every session it creates and sends it
        with every call on that session (metadata "pomcpe-session-token")."""
        self._auth: Metadata = [("authorization", "Bearer " + auth_token)] if auth_token else []
        self._tokens: Dict[str, str] = {}
        self._steps: Dict[str, int] = {}  # session id -> steps applied, for Advance's step
        self._retry_for = retry_for_s
        if channel is None and tls_ca:
            def read(path: str) -> bytes:
                with open(path, "rb") as f:
                    return f.read()
            credentials = grpc.ssl_channel_credentials(
                root_certificates=read(tls_ca),
                private_key=read(tls_key) if tls_key else None,
                certificate_chain=read(tls_cert) if tls_cert else None)
            channel = grpc.secure_channel(address, credentials)
        self._channel = channel or grpc.insecure_channel(address)
        self._stub = pb_grpc.PlannerStub(self._channel)
        self._timeout = timeout_s

    def _retry(self, call: Callable[..., T], *args, **kwargs) -> T:
        """call(*args, **kwargs), again after UNAVAILABLE or CANCELLED until
        retry_for_s has passed: waits 50 ms doubling to 1 s, with jitter."""
        give_up = time.monotonic() + self._retry_for
        wait = 0.05
        while True:
            try:
                return call(*args, **kwargs)
            except grpc.RpcError as error:
                now = time.monotonic()
                # CANCELLED is never this client's own (it cancels no call):
                # a proxy reset the stream, as nginx does for a call that
                # reached a replica just as it began to shut down.
                if (error.code() not in (grpc.StatusCode.UNAVAILABLE, grpc.StatusCode.CANCELLED)
                        or now >= give_up):
                    raise
                time.sleep(min(give_up - now, wait * random.uniform(0.5, 1.0)))
                wait = min(wait * 2, 1.0)

    @property
    def channel(self) -> grpc.Channel:
        return self._channel

    def close(self) -> None:
        self._channel.close()

    def list_domains(self) -> Sequence["pb.DomainInfo"]:
        """Every domain the server serves, built-in and from plugins."""
        return self._stub.ListDomains(pb.ListDomainsRequest(), timeout=self._timeout,
                                      metadata=self._auth).domains

    def describe_domain(self, domain: str, params: str = "",
                        model_text: str = "") -> "pb.DomainDescription":
        """The model `domain` with `params` ("k1=1,k2=1"): its actions,
        observations, discount and reward range. model_text: a .pomdp file's
        text, for domain "pomdp_file"."""
        return self._stub.DescribeDomain(
            pb.DescribeDomainRequest(domain=domain, params=params, model_text=model_text),
            timeout=self._timeout, metadata=self._auth)

    def create_session(self, domain: str, params: str = "", algorithm: str = "POMCPE",
                       seed: int = 1, model_text: str = "", **planner) -> "pb.Session":
        """A new session: its id and token (which the client keeps), the
        model's description and the planner's settings in force.
        algorithm: "POMCP" or "POMCPE". planner: optional PlannerConfig
        fields (c, e, particles, variant, leaf_value, ...).

        For a .pomdp model: domain="pomdp_file" and either model_text (the
        file's text) or params="path=NAME" (a file under the server's
        --models_dir)."""
        config = pb.PlannerConfig(algorithm=pb.Algorithm.Value(algorithm), seed=seed, **planner)
        # Retried too: an answer lost with a replica leaves an unused session,
        # which the server's idle timeout removes.
        session = self._retry(
            self._stub.CreateSession,
            pb.CreateSessionRequest(domain=domain, params=params, planner=config,
                                    model_text=model_text),
            timeout=self._timeout, metadata=self._auth)
        self._tokens[session.session_id] = session.session_token
        self._steps[session.session_id] = session.steps
        return session

    def add_session(self, session_id: str, session_token: str, steps: int) -> None:
        """Uses a session created elsewhere (another client, before a restart):
        its token, and the step it is at."""
        self._tokens[session_id] = session_token
        self._steps[session_id] = steps

    def _metadata(self, session_id: Optional[str] = None) -> Metadata:
        """The auth token, and the token of `session_id` (None: of every session)."""
        ids = self._tokens if session_id is None else [session_id]
        return self._auth + [("pomcpe-session-token", self._tokens[i])
                             for i in ids if i in self._tokens]

    def plan(self, session_id: str, time_budget_ms: float = 0,
             max_simulations: int = 0) -> "pb.PlanResponse":
        """Searches from the session's root for up to time_budget_ms
        milliseconds and/or max_simulations simulations (at least one of them
        positive; the call's deadline, timeout_s, also bounds it) and returns
        the best action with every action's statistics."""
        budget = duration_pb2.Duration()
        budget.FromMilliseconds(int(time_budget_ms))
        return self._retry(
            self._stub.Plan,
            pb.PlanRequest(session_id=session_id, time_budget=budget,
                           max_simulations=max_simulations),
            timeout=self._timeout, metadata=self._metadata(session_id))

    def advance(self, session_id: str, action: Union[int, str],
                observation: Union[int, str, Sequence[float]]) -> "pb.AdvanceResponse":
        """Tells the server the action taken and the observation seen: the
        action an index (int) or a name (str), the observation an index, a
        name, or for a domain with vector observations
        (describe_domain(...).observation_dimensions > 0) a list of floats;
        returns the new belief, the step count and whether the episode has
        ended."""
        request = pb.AdvanceRequest(session_id=session_id)
        if session_id in self._steps:
            request.step = self._steps[session_id]
        if isinstance(action, str):
            request.action_name = action
        else:
            request.action_index = action
        if isinstance(observation, str):
            request.observation_name = observation
        elif isinstance(observation, int):
            request.observation_index = observation
        else:
            request.observation_values.values.extend(float(v) for v in observation)
        response = self._retry(self._stub.Advance, request, timeout=self._timeout,
                               metadata=self._metadata(session_id))
        self._steps[session_id] = response.steps
        return response

    def belief(self, session_id: str, top_k: int = 10) -> "pb.Belief":
        """The root belief: entropy (nats), particles, the top_k (at most
        1000) most probable states."""
        return self._retry(
            self._stub.GetBelief,
            pb.GetBeliefRequest(session_id=session_id, top_k=top_k), timeout=self._timeout,
            metadata=self._metadata(session_id))

    def get_tree(self, session_id: str, max_depth: int = 2, min_visits: int = 0,
                 max_nodes: int = 200) -> "pb.Tree":
        """The top of the session's search tree: a pb.Tree whose nodes (breadth
        first, nodes[0] the root) name their parent by id; max_depth in
        [1, 100] action levels, max_nodes in [1, 10000]."""
        return self._retry(
            self._stub.GetTree,
            pb.GetTreeRequest(session_id=session_id, max_depth=max_depth, min_visits=min_visits,
                              max_nodes=max_nodes),
            timeout=self._timeout, metadata=self._metadata(session_id))

    def delete_session(self, session_id: str) -> None:
        """Deletes the session on the server, and forgets its token."""
        self._stub.DeleteSession(pb.DeleteSessionRequest(session_id=session_id),
                                 timeout=self._timeout, metadata=self._metadata(session_id))
        self._tokens.pop(session_id, None)
        self._steps.pop(session_id, None)

    def list_sessions(self) -> Sequence["pb.SessionSummary"]:
        """The sessions this client created (the server lists only those)."""
        return self._stub.ListSessions(pb.ListSessionsRequest(), timeout=self._timeout,
                                       metadata=self._metadata()).sessions
