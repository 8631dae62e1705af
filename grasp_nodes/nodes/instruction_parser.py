"""instruction_parser: service parse_instruction (grasp_msgs/srv/ParseInstruction).

Embedded offline parser by default (lexicon + MiniLM embeddings); with backend:=vlm it asks an
OpenAI-compatible chat endpoint and falls back to the embedded parser on any failure.
"""
from __future__ import annotations

from dataclasses import dataclass

from grasp_msgs.srv import ParseInstruction
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.node import Node

from .. import conversions as cv
from ..parsing import BACKENDS, VLMBackend, make_parser
from ..parsing.vlm import endpoint_opener
from ..status import Status
from ..vocabulary import load_vocabulary
from .common import SERVICE_QOS, ConfigError, NodeParameters, RequestError, guarded, run

MAX_TEXT = 4096


@dataclass(frozen=True)
class ParserConfig:
    backend: str
    vocabulary_path: str
    endpoint: str
    model: str
    api_key_env: str
    timeout_s: float
    retries: int
    proxy: str
    allow_insecure_http: bool

    def validate(self) -> "ParserConfig":
        if self.backend not in BACKENDS:
            raise ConfigError(f"backend must be one of {BACKENDS}, got {self.backend!r}")
        if self.backend == "vlm":
            try:
                endpoint_opener(self.endpoint, self.proxy, self.allow_insecure_http)
            except ValueError as e:
                raise ConfigError(f"vlm.endpoint: {e}") from None
        if not self.timeout_s > 0 or self.retries < 0:
            raise ConfigError("vlm.timeout_s must be > 0 and vlm.retries >= 0")
        return self


class InstructionParser(Node):
    def __init__(self, **kwargs):
        super().__init__("instruction_parser", **kwargs)
        params = NodeParameters(self)
        self.cfg = ParserConfig(
            backend=params.read_only("backend", "embedded | vlm"),
            vocabulary_path=params.read_only("vocabulary_path", "vocabulary YAML ('' = config/vocabulary.yaml)"),
            endpoint=params.read_only("vlm.endpoint", "OpenAI-compatible base URL"),
            model=params.read_only("vlm.model", "chat model name"),
            api_key_env=params.read_only("vlm.api_key_env", "name of the environment variable that holds the "
                                         "API key"),
            # the VLM backend reads these per request: a set takes effect at the next one
            timeout_s=params.dynamic("vlm.timeout_s", "per-request timeout, seconds", field="timeout_s",
                                     apply=lambda v: self._set_backend("timeout_s", float(v)),
                                     float_range=(0.1, 120.0)),
            retries=params.dynamic("vlm.retries", "retries before falling back", field="retries",
                                   apply=lambda v: self._set_backend("retries", int(v)), int_range=(0, 10)),
            proxy=params.read_only("vlm.proxy", "'' = connect directly, ignoring http(s)_proxy; else an http(s) "
                                   "proxy URL, used for an https endpoint only"),
            allow_insecure_http=params.read_only("vlm.allow_insecure_http", "allow plain http to a host that "
                                                 "is not loopback (the API key would cross the network in clear)"),
        ).validate()
        try:
            vocab = load_vocabulary(self.cfg.vocabulary_path or None)
        except (OSError, ValueError) as e:
            raise ConfigError(f"cannot load vocabulary: {e}") from None
        kw = {"vocabulary": vocab}
        if self.cfg.backend == "vlm":
            kw.update(endpoint=self.cfg.endpoint, model=self.cfg.model, api_key_env=self.cfg.api_key_env,
                      timeout_s=self.cfg.timeout_s, retries=self.cfg.retries, proxy=self.cfg.proxy,
                      allow_insecure_http=self.cfg.allow_insecure_http)
        self.parser = make_parser(self.cfg.backend, **kw)
        self.parser.warm_up()
        self.create_service(ParseInstruction, "parse_instruction",
                            guarded(self, ParseInstruction.Response, self._parse),
                            callback_group=MutuallyExclusiveCallbackGroup(), qos_profile=SERVICE_QOS)
        self.get_logger().info(f"instruction_parser ready: backend {self.cfg.backend}, "
                               f"{len(vocab.categories)} categories, {len(vocab.part_synonyms)} part names")

    def _set_backend(self, attr: str, value) -> None:
        """Hand a changed vlm.* setting to the VLM backend (the embedded parser has no use for it)."""
        if isinstance(self.parser, VLMBackend):
            setattr(self.parser, attr, value)

    def _parse(self, request, response) -> None:
        text = request.text
        if len(text) > MAX_TEXT:
            raise RequestError(f"instruction has {len(text)} characters, more than {MAX_TEXT}")
        result = self.parser.parse(text)
        response.status = int(result.status)
        response.message = result.message
        if result.status == Status.SUCCESS:
            response.result = cv.parse_result_to_msg(result)


def main(args=None):
    # one mutually exclusive service: a single-threaded executor serves it the same, with no
    # worker pool to wind down on SIGINT (the parser was twice seen not exiting in time)
    raise SystemExit(run(InstructionParser, multithreaded=False, args=args))


if __name__ == "__main__":
    main()
