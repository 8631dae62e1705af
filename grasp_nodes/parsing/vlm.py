"""Optional parser backend: an OpenAI-compatible chat-completions server (GPT-4o or local).

The request carries a system prompt listing the vocabulary and a JSON schema
(``response_format: json_schema``).  The reply is validated against the vocabulary; on any
failure (connection refused, timeout, HTTP error, malformed JSON, out-of-vocabulary answer)
the embedded parser answers instead and the result says so (``backend`` =
"vlm->embedded fallback" and a "VLM fallback: ..." prefix in ``message``).
Only the standard library (urllib) is used.

Where the request (and its ``Authorization`` header) may go: to the configured endpoint only.
Proxy settings of the environment (``http_proxy``, ``https_proxy``, ``all_proxy``) are ignored;
a proxy is used only when ``proxy`` names one, and then only for an https endpoint (the proxy
sees a CONNECT, the key travels inside TLS). Redirects are not followed (urllib would resend the
key to the new host): a 3xx is a failure. Plain http is refused for a host that is not loopback
unless ``allow_insecure_http`` (the key would cross the network in clear).
"""
from __future__ import annotations

import json
import logging
import os
import socket
import ipaddress
import time
import urllib.error
import urllib.parse
import urllib.request

from ..status import Status
from ..vocabulary import Vocabulary
from .embedded import EmbeddedParser
from .result import ARMS, MODES, POSITIONS, SIZES, ParseResult, regions_for

log = logging.getLogger(__name__)

FALLBACK = "vlm->embedded fallback"


class VLMError(Exception):
    """The server could not give a usable answer (the reason goes into the fallback message)."""


def is_loopback(host: str) -> bool:
    """``localhost`` or a loopback address (127.0.0.0/8, ::1)."""
    if host.lower() in ("localhost", "localhost."):
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


class _NoRedirect(urllib.request.HTTPRedirectHandler):
    """A redirect is an error: following it would resend the Authorization header elsewhere."""

    def redirect_request(self, req, fp, code, msg, headers, newurl):
        raise VLMError(f"redirect refused (HTTP {code} to another location)")


def endpoint_opener(url: str, proxy: str = "", allow_insecure_http: bool = False):
    """The urllib opener for ``url``: no environment proxies, no redirects, plain http only to
    loopback unless allowed, ``proxy`` (an http(s) URL) only for an https endpoint.
    ValueError for a combination that could leak the key."""
    parts = urllib.parse.urlsplit(url)
    if parts.scheme not in ("http", "https") or not parts.hostname:
        raise ValueError(f"endpoint must be an http(s) URL with a host, got {url!r}")
    if parts.scheme == "http" and not is_loopback(parts.hostname) and not allow_insecure_http:
        raise ValueError(f"endpoint {url!r} is plain http to a host that is not loopback: the API key would "
                         f"cross the network in clear (use https, or set allow_insecure_http)")
    proxies = {}
    if proxy:
        if not proxy.startswith(("http://", "https://")):
            raise ValueError(f"proxy must be an http(s) URL, got {proxy!r}")
        if parts.scheme != "https":
            raise ValueError("a proxy is used only for an https endpoint (it would read the key of an http one)")
        proxies = {"https": proxy}
    # an explicit ProxyHandler replaces the one build_opener would make from the environment
    return urllib.request.build_opener(urllib.request.ProxyHandler(proxies), _NoRedirect())


def response_schema(vocab: Vocabulary) -> dict:
    parts = sorted(vocab.part_names)
    return {
        "type": "object",
        "additionalProperties": False,
        "required": ["object", "object_phrase", "parts", "mode", "arm", "colour", "size",
                     "position", "confidence"],
        "properties": {
            "object": {"type": "string", "enum": [*vocab.category_names, "unknown"]},
            "object_phrase": {"type": "string"},
            "parts": {"type": "array", "items": {"type": "string", "enum": parts}, "maxItems": 2},
            "mode": {"type": "string", "enum": list(MODES)},
            "arm": {"type": ["string", "null"], "enum": [*ARMS, None]},
            "colour": {"type": ["string", "null"]},
            "size": {"type": ["string", "null"], "enum": [*SIZES, None]},
            "position": {"type": ["string", "null"], "enum": [*POSITIONS, None]},
            "confidence": {"type": "number", "minimum": 0, "maximum": 1},
        },
    }


def system_prompt(vocab: Vocabulary) -> str:
    lines = ["You turn a robot grasping instruction into JSON for a dual-arm robot.",
             "Known object categories (object: parts; default part; large objects use both arms):"]
    for c in vocab.categories.values():
        rep = f"; repeated: {', '.join(c.repeated)}" if c.repeated else ""
        lines.append(f"- {c.name} (also: {', '.join(s for s in c.synonyms if s != c.name)}): "
                     f"parts {', '.join(c.parts)}; default {c.default_part}{rep}"
                     f"{'; large' if c.large else ''}")
    lines += [
        "Rules: object is the category of the thing to grasp (the object of the grasp verb, not",
        "reference objects), or 'unknown'. parts: 0-2 parts of that category; a repeated part",
        "grasped with both hands appears twice (['handle','handle']); [] means the default part.",
        "mode: 'dual' for 'both hands'/'two arms'/two parts/large objects, 'single' for 'one hand'",
        "or a named arm. arm: 'left'/'right' when the user names the robot's arm, else null.",
        "Answer with the JSON object only.",
    ]
    return "\n".join(lines)


class VLMBackend:
    """Parser that asks a chat-completions server, falling back to ``EmbeddedParser``.

    endpoint:    base URL (".../v1") or the full ".../chat/completions" URL
    model:       model name sent to the server
    api_key_env: NAME of the environment variable holding the API key (None: no auth header)
    timeout_s:   per-attempt socket timeout (seconds); retries: extra attempts after a failure
    proxy:       '' = connect directly (environment proxies are ignored), else an http(s) proxy
                 URL used for an https endpoint
    allow_insecure_http: allow plain http to a host that is not loopback
    """

    name = "vlm"

    def __init__(self, endpoint: str = "http://127.0.0.1:8000/v1", model: str = "gpt-4o",
                 api_key_env: str | None = None, timeout_s: float = 10.0, retries: int = 1,
                 vocabulary: Vocabulary | None = None, fallback: EmbeddedParser | None = None,
                 embedder=None, temperature: float = 0.0, proxy: str = "", allow_insecure_http: bool = False):
        if not endpoint or not endpoint.startswith(("http://", "https://")):
            raise ValueError(f"endpoint must be an http(s) URL, got {endpoint!r}")
        if timeout_s <= 0:
            raise ValueError("timeout_s must be positive")
        if retries < 0:
            raise ValueError("retries must be >= 0")
        url = endpoint.rstrip("/")
        self.url = url if url.endswith("/chat/completions") else url + "/chat/completions"
        self._opener = endpoint_opener(self.url, proxy, allow_insecure_http)
        self.model = model
        self.api_key_env = api_key_env or None
        self.timeout_s = float(timeout_s)
        self.retries = int(retries)
        self.temperature = float(temperature)
        self.fallback = fallback or EmbeddedParser(vocabulary, embedder)
        self.vocab = self.fallback.vocab
        self._schema = response_schema(self.vocab)
        self._prompt = system_prompt(self.vocab)

    def warm_up(self) -> None:
        self.fallback.warm_up()

    # ------------------------------------------------------------------ public
    def parse(self, text) -> ParseResult:
        checked = self.fallback._validate(text)
        if isinstance(checked, ParseResult):   # bad input: no point asking the server
            return checked.replace(backend=self.name)
        try:
            reply = self._request(checked)
            return self._to_result(reply)
        except VLMError as exc:
            return self._fall_back(text, str(exc))
        except Exception as exc:               # never let a backend bug escape
            log.exception("VLM backend failed")
            return self._fall_back(text, f"{type(exc).__name__}: {exc}")

    def _fall_back(self, text, reason: str) -> ParseResult:
        log.warning(f"VLM fallback: {reason}")
        r = self.fallback.parse(text)
        return r.replace(backend=FALLBACK, message=f"VLM fallback: {reason}; {r.message}")

    # ------------------------------------------------------------------ HTTP
    def _request(self, text: str) -> dict:
        body = {
            "model": self.model,
            "temperature": self.temperature,
            "messages": [{"role": "system", "content": self._prompt},
                         {"role": "user", "content": text}],
            "response_format": {"type": "json_schema",
                                "json_schema": {"name": "grasp_instruction", "strict": True,
                                                "schema": self._schema}},
        }
        headers = {"Content-Type": "application/json", "Accept": "application/json"}
        if self.api_key_env:
            key = os.environ.get(self.api_key_env)
            if not key:
                raise VLMError(f"API key variable {self.api_key_env} is not set")
            headers["Authorization"] = f"Bearer {key}"
        data = json.dumps(body).encode("utf-8")
        last = "no attempt"
        for attempt in range(self.retries + 1):
            req = urllib.request.Request(self.url, data=data, headers=headers, method="POST")
            try:
                with self._opener.open(req, timeout=self.timeout_s) as resp:
                    payload = resp.read(1 << 20)
                return self._content(payload)
            except VLMError:
                raise                            # a refused redirect: retrying cannot help
            except urllib.error.HTTPError as exc:
                last = f"HTTP {exc.code} from {self.url}"
                if 400 <= exc.code < 500 and exc.code not in (408, 429):
                    break                        # a client error will not fix itself
            except (socket.timeout, TimeoutError) as exc:
                last = f"timeout after {self.timeout_s:g} s ({exc})"
            except urllib.error.URLError as exc:
                reason = exc.reason
                if isinstance(reason, (socket.timeout, TimeoutError)):
                    last = f"timeout after {self.timeout_s:g} s"
                else:
                    last = f"cannot reach {self.url}: {reason}"
            except (ConnectionError, OSError) as exc:
                last = f"connection error: {exc}"
            if attempt < self.retries:
                time.sleep(min(0.2 * (attempt + 1), 1.0))
        raise VLMError(last)

    @staticmethod
    def _content(payload: bytes) -> dict:
        try:
            doc = json.loads(payload.decode("utf-8"))
            content = doc["choices"][0]["message"]["content"]
        except (ValueError, KeyError, IndexError, TypeError) as exc:
            raise VLMError(f"malformed chat-completions response ({type(exc).__name__})") from None
        if not isinstance(content, str):
            raise VLMError("malformed chat-completions response (content is not text)")
        s = content.strip()
        if s.startswith("```"):                  # some servers fence the JSON
            s = s.strip("`")
            s = s[4:] if s.lower().startswith("json") else s
        try:
            reply = json.loads(s)
        except ValueError:
            raise VLMError("reply is not valid JSON") from None
        if not isinstance(reply, dict):
            raise VLMError("reply is not a JSON object")
        return reply

    # ------------------------------------------------------------------ validation
    def _to_result(self, r: dict) -> ParseResult:
        obj = r.get("object")
        if not isinstance(obj, str) or obj not in self.vocab.categories:
            raise VLMError(f"object {obj!r} is outside the vocabulary")
        cat = self.vocab.categories[obj]
        parts = r.get("parts", [])
        if not isinstance(parts, list) or len(parts) > 2 or not all(isinstance(p, str) for p in parts):
            raise VLMError(f"parts {parts!r} is not a list of at most 2 names")
        for p in parts:
            if p not in cat.parts:
                raise VLMError(f"part {p!r} is not a part of {obj} ({', '.join(cat.parts)})")
        if len(parts) == 2 and parts[0] == parts[1] and parts[0] not in cat.repeated:
            raise VLMError(f"{obj} has only one {parts[0]}")
        mode = r.get("mode")
        if mode not in MODES:
            raise VLMError(f"mode {mode!r} is not one of {MODES}")
        arm = r.get("arm")
        arm = None if arm in (None, "", "none", "null") else arm
        if arm is not None and arm not in ARMS:
            raise VLMError(f"arm {arm!r} is not one of {ARMS}")
        attrs = {}
        for key, allowed in (("size", SIZES), ("position", POSITIONS)):
            val = r.get(key)
            attrs[key] = val if val in allowed else None
        colour = r.get("colour")
        attrs["colour"] = colour.lower() if isinstance(colour, str) and colour.lower() in \
            {c.lower() for c in self.vocab.colours} else None
        try:
            conf = float(r.get("confidence", 0.8))
        except (TypeError, ValueError):
            conf = 0.8
        parts = tuple(parts) or ((cat.default_part,) if cat.default_part else ())
        if mode == "single":
            parts = parts[:1]
        elif len(parts) == 1 and parts[0] in cat.repeated:
            parts = (parts[0], parts[0])
        if mode == "dual":
            arm = None
        phrase = r.get("object_phrase") if isinstance(r.get("object_phrase"), str) else obj
        msg = f"{obj}: {' + '.join(parts) if parts else 'whole object'} ({mode}" \
              f"{', ' + arm + ' arm' if arm else ''}); from {self.model}"
        return ParseResult(Status.SUCCESS, msg, obj, phrase[:200], attrs, parts, mode, arm,
                           regions_for(mode, parts), conf, self.name)
