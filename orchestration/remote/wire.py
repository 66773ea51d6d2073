"""The remote slave's messages: what the master (client.py) and the FMU's server
(server.py) send each other over one stream socket.

A frame is a little-endian u32 length and that many bytes; the first byte says what it is.

    master -> server                            server -> master
    CALL    JSON {"method", "args"}            DONE    JSON result
    DEFINE  u16 port, JSON {"kind", "names"}   LOG     u8 status, JSON [category, message]
    STEP    f64 t, f64 H, writes, reads        STEPPED u8 stopped, f64 stop time, the reads' values
    SET_GET writes, reads (no step)            FAILED  JSON {"call", "status", "time", "message"}
    BYE

``writes``: u16 count, then per port u16 id and its values; ``reads``: u16 count, then u16
ids. A port's values are its buffer's bytes (numbers, as the FMI functions take them), or,
for strings, a u32 length and UTF-8 bytes per element. One STEP is one round trip per macro
step: the inputs, doStep, the outputs. The master trusts nothing it reads: every frame is
bounded, every length checked against the layout the master computed itself.
"""
from __future__ import annotations

import base64
import json
import math
import socket
import struct
from typing import Any, Callable

CALL, DEFINE, STEP, SET_GET, BYE = 1, 2, 3, 4, 5
NCALL, NDEFINE = 6, 7     # the C server's CALL and DEFINE, with value references (fmi2server.c, wine.py)
DONE, LOG, STEPPED, FAILED, READY = 10, 11, 12, 13, 14
MAX_FRAME = 64 << 20      # bytes: far more than any port set, far less than the master's memory
MAX_TEXT = 1 << 20        # bytes of one string value
PROTOCOL = 1

U16, U32, F64, STEP_HEAD, STEPPED_HEAD = (struct.Struct(f) for f in ("<H", "<I", "<d", "<dd", "<Bd"))


class WireError(Exception):
    """A frame that does not follow this format (from a server: its FMU misbehaves)."""


def frame(op: int, body: bytes = b"") -> bytes:
    return U32.pack(len(body) + 1) + bytes((op,)) + body


def encode_value(x: Any) -> Any:
    """A start value or parameter as JSON: floats exactly (repr round-trips), non-finite ones
    and bytes (FMI 3.0 Binary) tagged."""
    if isinstance(x, bool) or x is None or isinstance(x, str):
        return x
    if isinstance(x, (bytes, bytearray)):
        return {"bytes": base64.b64encode(bytes(x)).decode()}
    if isinstance(x, float) or hasattr(x, "dtype") and x.dtype.kind == "f":
        x = float(x)
        return x if math.isfinite(x) else {"float": repr(x)}
    if isinstance(x, int) or hasattr(x, "dtype"):
        return int(x)
    if isinstance(x, (list, tuple)):
        return [encode_value(v) for v in x]
    if isinstance(x, dict):
        return {str(k): encode_value(v) for k, v in x.items()}
    raise TypeError(f"cannot send a value of type {type(x).__name__}")


def decode_value(x: Any) -> Any:
    if isinstance(x, dict) and len(x) == 1 and "bytes" in x:
        return base64.b64decode(x["bytes"])
    if isinstance(x, dict) and len(x) == 1 and "float" in x:
        return float(x["float"])
    if isinstance(x, list):
        return [decode_value(v) for v in x]
    if isinstance(x, dict):
        return {k: decode_value(v) for k, v in x.items()}
    return x


def dumps(obj: Any) -> bytes:
    return json.dumps(encode_value(obj), allow_nan=False, separators=(",", ":")).encode()


def loads(data: bytes | memoryview) -> Any:
    try:
        return decode_value(json.loads(bytes(data)))
    except (ValueError, UnicodeDecodeError, TypeError, KeyError) as e:
        raise WireError(f"a message that is not JSON ({e})") from None


def pack_texts(values: Any) -> bytes:
    parts = []
    for s in values:
        b = str(s).encode("utf-8", errors="replace")
        parts += [U32.pack(len(b)), b]
    return b"".join(parts)


def unpack_texts(data: memoryview, at: int, n: int) -> tuple[list[str], int]:
    out = []
    for _ in range(n):
        if at + 4 > len(data):
            raise WireError("a string value cut short")
        (size,) = U32.unpack_from(data, at)
        at += 4
        if size > MAX_TEXT or at + size > len(data):
            raise WireError(f"a string value of {size} bytes")
        out.append(bytes(data[at:at + size]).decode("utf-8", errors="replace"))
        at += size
    return out, at


class Channel:
    """Frames over a connected stream socket. ``receive(wait)`` blocks; with ``wait`` (a
    function called every ``slice_s`` seconds while nothing arrives) the caller can give up
    by raising from it."""

    def __init__(self, sock: socket.socket, slice_s: float | None = None):
        self.sock, self.slice_s = sock, slice_s
        self.buf = bytearray()
        sock.settimeout(slice_s)

    def send(self, data: bytes) -> None:
        try:
            self.sock.sendall(data)
        except OSError as e:
            raise EOFError(f"the connection broke ({e.strerror or e})") from None

    def receive(self, wait: Callable[[], None] | None = None) -> tuple[int, memoryview]:
        while True:
            if len(self.buf) >= 4:
                (size,) = U32.unpack_from(self.buf, 0)
                if size == 0 or size > MAX_FRAME:
                    raise WireError(f"a frame of {size} bytes")
                if len(self.buf) >= 4 + size:
                    body = bytes(self.buf[4:4 + size])
                    del self.buf[:4 + size]
                    return body[0], memoryview(body)[1:]
            try:
                chunk = self.sock.recv(1 << 16)
            except TimeoutError:
                if wait:
                    wait()
                continue
            except OSError as e:
                raise EOFError(f"the connection broke ({e.strerror or e})") from None
            if not chunk:
                raise EOFError("the connection was closed")
            self.buf += chunk
