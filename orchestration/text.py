"""Text that came from an FMU (its log, its messages) made safe to show: control
characters, ANSI escape sequences among them, written as visible escapes, so that a
terminal, a Markdown table or an XML report shows the text and is not driven by it."""
from __future__ import annotations

import re

_CONTROL = re.compile(r"[\x00-\x08\x0b-\x1f\x7f-\x9f\ud800-\udfff\ufffe\uffff]")


def printable(text: object, newlines: bool = False) -> str:
    """``text`` with every control character but tab (and newline, if ``newlines``) as \\xNN;
    XML 1.0's forbidden characters are among them."""
    s = str(text)
    if not newlines:
        s = s.replace("\r\n", "\n").replace("\n", " ")
    return _CONTROL.sub(_escape, s)


def _escape(m: re.Match) -> str:
    c = ord(m.group())
    return f"\\x{c:02x}" if c < 0x100 else f"\\u{c:04x}"
