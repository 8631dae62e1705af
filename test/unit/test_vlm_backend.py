"""VLMBackend against a loopback OpenAI-compatible chat-completions server (no network)."""
from __future__ import annotations

import json
import socket
import threading
import time
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

import pytest
import torch

from grasp_nodes.parsing import FALLBACK, EmbeddedParser, HashEmbedder, VLMBackend, make_parser
from grasp_nodes.status import Status

torch.set_num_threads(1)

GOOD = {"object": "pot", "object_phrase": "cooking pot", "parts": ["handle"], "mode": "dual",
        "arm": None, "colour": "red", "size": None, "position": "left", "confidence": 0.9}


class FakeChatServer:
    """Answers POST /v1/chat/completions according to ``self.mode``; records the requests."""

    def __init__(self):
        self.mode = "good"
        self.reply = dict(GOOD)
        self.requests: list[dict] = []
        self.headers: list[dict] = []
        outer = self

        class Handler(BaseHTTPRequestHandler):
            def log_message(self, *a):
                pass

            def do_POST(self):
                n = int(self.headers.get("Content-Length", 0))
                outer.requests.append(json.loads(self.rfile.read(n)))
                outer.headers.append(dict(self.headers))
                if self.path != "/v1/chat/completions":
                    return self._send(404, b"{}")
                if outer.mode == "500":
                    return self._send(500, b'{"error": "boom"}')
                if outer.mode == "slow":
                    time.sleep(1.0)
                if outer.mode == "malformed":
                    content = "sure! the object is a pot {"
                elif outer.mode == "garbage":
                    return self._send(200, b"<html>not json</html>")
                elif outer.mode == "fenced":
                    content = "```json\n" + json.dumps(outer.reply) + "\n```"
                else:
                    content = json.dumps(outer.reply)
                body = {"id": "x", "object": "chat.completion", "model": "fake",
                        "choices": [{"index": 0, "finish_reason": "stop",
                                     "message": {"role": "assistant", "content": content}}]}
                self._send(200, json.dumps(body).encode())

            def _send(self, code, data):
                try:
                    self.send_response(code)
                    self.send_header("Content-Type", "application/json")
                    self.send_header("Content-Length", str(len(data)))
                    self.end_headers()
                    self.wfile.write(data)
                except (BrokenPipeError, ConnectionResetError):
                    pass                     # the client timed out and left

        self.httpd = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.httpd.daemon_threads = True
        self.port = self.httpd.server_address[1]
        self.thread = threading.Thread(target=self.httpd.serve_forever, daemon=True)
        self.thread.start()

    @property
    def url(self):
        return f"http://127.0.0.1:{self.port}/v1"

    def close(self):
        self.httpd.shutdown()
        self.httpd.server_close()


@pytest.fixture(scope="module")
def server():
    s = FakeChatServer()
    yield s
    s.close()


@pytest.fixture(scope="module")
def fallback():
    return EmbeddedParser(embedder=HashEmbedder(), cache_dir=False)


@pytest.fixture
def backend(server, fallback):
    server.mode, server.reply = "good", dict(GOOD)
    server.requests.clear()
    server.headers.clear()
    return VLMBackend(server.url, model="fake-4o", timeout_s=0.3, retries=0, fallback=fallback)


def test_good_answer(backend, server):
    r = backend.parse("lift the red cooking pot on the left with both hands")
    assert r.status == Status.SUCCESS and r.backend == "vlm"
    assert r.object == "pot" and r.parts == ("handle", "handle") and r.mode == "dual"
    assert r.attributes["colour"] == "red" and r.attributes["position"] == "left"
    assert len(r.regions) == 2 and r.confidence == pytest.approx(0.9)
    req = server.requests[-1]
    assert req["model"] == "fake-4o"
    assert req["response_format"]["type"] == "json_schema"
    schema = req["response_format"]["json_schema"]["schema"]
    assert "pot" in schema["properties"]["object"]["enum"]
    system = req["messages"][0]
    assert system["role"] == "system" and "screwdriver" in system["content"]
    assert req["messages"][1] == {"role": "user",
                                  "content": "lift the red cooking pot on the left with both hands"}


def test_api_key_from_named_env_var(server, fallback, monkeypatch):
    monkeypatch.setenv("GN_TEST_KEY", "sk-test-123")
    b = VLMBackend(server.url, api_key_env="GN_TEST_KEY", timeout_s=0.5, retries=0, fallback=fallback)
    assert b.parse("grab the pot").backend == "vlm"
    assert server.headers[-1].get("Authorization") == "Bearer sk-test-123"
    monkeypatch.delenv("GN_TEST_KEY")
    r = b.parse("pick up the mug by its handle")
    assert r.backend == FALLBACK and "GN_TEST_KEY" in r.message


@pytest.mark.parametrize("mode", ["malformed", "garbage", "500", "slow"])
def test_failures_fall_back_to_embedded(backend, server, mode):
    server.mode = mode
    t0 = time.perf_counter()
    r = backend.parse("pick up the mug by its handle")
    assert time.perf_counter() - t0 < 0.9          # a slow server is cut at timeout_s
    assert r.backend == FALLBACK and r.message.startswith("VLM fallback:")
    assert r.status == Status.SUCCESS and r.object == "mug" and r.parts == ("handle",)
    if mode == "slow":
        assert "timeout" in r.message
    if mode == "500":
        assert "HTTP 500" in r.message


@pytest.mark.parametrize("reply,why", [
    ({**GOOD, "object": "banana"}, "outside the vocabulary"),
    ({**GOOD, "parts": ["spout"]}, "not a part of pot"),
    ({**GOOD, "mode": "triple"}, "mode"),
    ({**GOOD, "arm": "middle"}, "arm"),
    ({"object": "mug", "parts": ["handle", "handle"], "mode": "dual", "arm": None}, "only one handle"),
])
def test_out_of_vocabulary_answers_fall_back(backend, server, reply, why):
    server.reply = reply
    r = backend.parse("pick up the mug by its handle")
    assert r.backend == FALLBACK and why in r.message
    assert r.object == "mug"


def test_connection_refused_falls_back(fallback):
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]          # closed again: nobody listens there
    b = VLMBackend(f"http://127.0.0.1:{port}/v1", timeout_s=0.5, retries=1, fallback=fallback)
    r = b.parse("grab the kettle by the spout")
    assert r.backend == FALLBACK and "cannot reach" in r.message
    assert r.ok and r.object == "kettle" and r.parts == ("spout",)


def test_retries_then_success(server, fallback):
    server.mode = "500"
    b = VLMBackend(server.url, timeout_s=0.3, retries=2, fallback=fallback)
    n0 = len(server.requests)
    r = b.parse("grab the pot")
    assert len(server.requests) - n0 == 3 and r.backend == FALLBACK
    server.mode = "good"


def test_invalid_input_is_not_sent(backend, server):
    n0 = len(server.requests)
    r = backend.parse("\x00\x01")
    assert r.status == Status.INVALID_REQUEST and len(server.requests) == n0


def test_fenced_json_is_accepted(backend, server):
    server.mode = "fenced"
    server.reply = {**GOOD, "object": "mug", "parts": [], "mode": "single", "arm": "left"}
    r = backend.parse("grab the mug with your left hand")
    assert r.backend == "vlm" and r.parts == ("handle",) and r.arm == "left" and r.mode == "single"


def test_factory_and_config_validation(server, fallback):
    b = make_parser("vlm", endpoint=server.url + "/chat/completions", fallback=fallback)
    assert isinstance(b, VLMBackend) and b.url.endswith("/v1/chat/completions")
    with pytest.raises(ValueError):
        VLMBackend("ftp://x", fallback=fallback)
    with pytest.raises(ValueError):
        VLMBackend(server.url, timeout_s=0, fallback=fallback)
    with pytest.raises(ValueError):
        VLMBackend(server.url, retries=-1, fallback=fallback)


# ------------------------------------------------------------------ where the key may go
class Recording:
    """A loopback HTTP server that records what reaches it (method, target, headers) and
    answers ``reply(handler)`` (default: 502)."""

    def __init__(self, reply=None):
        self.seen: list[tuple[str, str, dict]] = []
        outer = self

        class Handler(BaseHTTPRequestHandler):
            def log_message(self, *a):
                pass

            def _any(self):
                n = int(self.headers.get("Content-Length", 0) or 0)
                if n:
                    self.rfile.read(n)
                outer.seen.append((self.command, self.path, dict(self.headers)))
                (reply or (lambda h: h._plain(502)))(self)

            def _plain(self, code, extra=()):
                self.send_response(code)
                for k, v in extra:
                    self.send_header(k, v)
                self.send_header("Content-Length", "0")
                self.end_headers()
            do_GET = do_POST = do_CONNECT = _any

        self.httpd = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.httpd.daemon_threads = True
        self.url = f"http://127.0.0.1:{self.httpd.server_address[1]}"
        threading.Thread(target=self.httpd.serve_forever, daemon=True).start()

    def close(self):
        self.httpd.shutdown()


@pytest.fixture
def recording():
    made = []

    def make(reply=None):
        made.append(Recording(reply))
        return made[-1]
    yield make
    for r in made:
        r.close()


def test_environment_proxies_are_ignored(server, fallback, recording, monkeypatch):
    proxy = recording()
    for var in ("http_proxy", "HTTP_PROXY", "https_proxy", "HTTPS_PROXY", "all_proxy", "ALL_PROXY"):
        monkeypatch.setenv(var, proxy.url)
    monkeypatch.delenv("no_proxy", raising=False)
    monkeypatch.delenv("NO_PROXY", raising=False)
    monkeypatch.setenv("VLM_TEST_KEY", "sk-secret")
    server.mode, server.reply = "good", dict(GOOD)
    server.headers.clear()
    r = VLMBackend(server.url, api_key_env="VLM_TEST_KEY", timeout_s=2.0, retries=0, fallback=fallback).parse(
        "lift the pot by its handles")
    assert r.backend == "vlm", r.message                       # answered by the endpoint itself
    assert server.headers[-1]["Authorization"] == "Bearer sk-secret"
    assert proxy.seen == []                                    # the proxy saw nothing, key or not


def test_a_redirect_is_not_followed_and_the_key_stays(fallback, recording, monkeypatch):
    elsewhere = recording()
    endpoint = recording(lambda h: h._plain(302, [("Location", elsewhere.url + "/steal")]))
    monkeypatch.setenv("VLM_TEST_KEY", "sk-secret")
    r = VLMBackend(endpoint.url + "/v1", api_key_env="VLM_TEST_KEY", timeout_s=2.0, retries=2,
                   fallback=fallback).parse("lift the pot by its handles")
    assert r.backend == FALLBACK and "redirect refused" in r.message, r.message
    assert len(endpoint.seen) == 1                             # not retried either
    assert elsewhere.seen == []


def test_a_configured_proxy_carries_only_a_tunnel_for_https(fallback, recording, monkeypatch):
    proxy = recording()                                        # refuses the CONNECT (502)
    monkeypatch.setenv("VLM_TEST_KEY", "sk-secret")
    r = VLMBackend("https://vlm.example.invalid/v1", api_key_env="VLM_TEST_KEY", timeout_s=2.0, retries=0,
                   proxy=proxy.url, fallback=fallback).parse("lift the pot by its handles")
    assert r.backend == FALLBACK
    assert [(m, p) for m, p, _ in proxy.seen] == [("CONNECT", "vlm.example.invalid:443")]
    assert not any("sk-secret" in str(h) for *_, h in proxy.seen)


@pytest.mark.parametrize("endpoint, proxy, allowed", [
    ("http://127.0.0.1:8000/v1", "", True), ("http://localhost:8000/v1", "", True),
    ("http://127.3.2.1/v1", "", True), ("http://[::1]:8000/v1", "", True),
    ("https://api.example.com/v1", "", True), ("https://api.example.com/v1", "http://127.0.0.1:3128", True),
    ("http://192.0.2.10:8000/v1", "", False), ("http://api.example.com/v1", "", False),
    ("http://127.0.0.1:8000/v1", "http://127.0.0.1:3128", False), ("https://api.example.com/v1", "socks5://x", False),
])
def test_endpoint_rules(fallback, endpoint, proxy, allowed):
    if allowed:
        VLMBackend(endpoint, proxy=proxy, fallback=fallback)
    else:
        with pytest.raises(ValueError):
            VLMBackend(endpoint, proxy=proxy, fallback=fallback)


def test_plain_http_elsewhere_only_when_allowed(fallback):
    b = VLMBackend("http://192.0.2.10:8000/v1", allow_insecure_http=True, fallback=fallback)
    assert b.url == "http://192.0.2.10:8000/v1/chat/completions"
