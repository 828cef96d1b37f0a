"""The prolog of an XML file (everything before its root element), read as text without a
parser: a DOCTYPE that declares entities is refused before any parser sees it, as defusedxml
refuses them. libxml2 expands declared entities in attribute values even with
resolve_entities=False, and a parameter entity expands while the DTD itself is read, so
"no entity expansion" has to mean "no entity declarations". Also gives the root element's
name however long the comments before it are (format detection).
"""

import bz2
import codecs
import gzip
import re

from .errors import InputError

PROLOG_LIMIT = 4 * 2**20  # bytes of comments, PIs and DOCTYPE a file may have before its root
_NAME = re.compile(r"[A-Za-z_:][-A-Za-z0-9_:.]*")


def _open(path):
    low = path.lower()
    if low.endswith(".gz"):
        return gzip.open(path, "rb")
    if low.endswith(".bz2"):
        return bz2.open(path, "rb")
    return open(path, "rb")


def _text(path):
    """The first PROLOG_LIMIT bytes as text (UTF-16 by its byte-order mark, else UTF-8)."""
    with _open(path) as f:
        raw = f.read(PROLOG_LIMIT)
    if raw.startswith((codecs.BOM_UTF16_LE, codecs.BOM_UTF16_BE)):
        return raw.decode("utf-16", errors="replace"), len(raw)
    return raw.decode("utf-8", errors="replace").lstrip("\ufeff"), len(raw)


class Prolog:
    """What comes before the root element: `doctype` (its text or None), `root` (the root
    element's qualified name, or None where the file is not XML or the limit was reached)
    and `root_tag` (its start tag, namespaces and all, or None)."""

    def __init__(self, path):
        text, size = _text(path)
        self.doctype, self.root, self.root_tag, i = None, None, None, 0
        n = len(text)
        while i < n:
            j = text.find("<", i)
            if j < 0 or text[i:j].strip():
                return  # text before any element: not XML (or not at its start)
            if text.startswith("<?", j):
                i = _after(text, "?>", j, path)
            elif text.startswith("<!--", j):
                i = _after(text, "-->", j, path)
            elif text.startswith("<!DOCTYPE", j):
                end = _doctype_end(text, j, path)
                self.doctype = text[j:end]
                i = end
            else:
                m = _NAME.match(text, j + 1)
                self.root = m.group(0) if m else None
                end = text.find(">", j)
                self.root_tag = text[j : end + 1] if end > 0 else None
                return
        if size >= PROLOG_LIMIT:
            raise InputError(
                f"{path}: more than {PROLOG_LIMIT // 2**20} MiB before the root element; refused"
            )


def _after(text, end, start, path):
    k = text.find(end, start)
    if k < 0:
        raise InputError(
            f"{path}: an unclosed comment or processing instruction before the root element"
        )
    return k + len(end)


def _doctype_end(text, start, path):
    """Index after the DOCTYPE's closing '>', its internal subset [...] and quotes skipped."""
    depth, quote, k = 0, None, start + len("<!DOCTYPE")
    while k < len(text):
        c = text[k]
        if quote:
            if c == quote:
                quote = None
        elif c in "\"'":
            quote = c
        elif c == "[":
            depth += 1
        elif c == "]":
            depth -= 1
        elif c == ">" and depth <= 0:
            return k + 1
        k += 1
    raise InputError(f"{path}: the DOCTYPE does not end within {PROLOG_LIMIT // 2**20} MiB")


def refuse_entities(path):
    """InputError where the file's DOCTYPE declares entities (general or parameter ones):
    no reader of this project expands them. Returns the Prolog."""
    prolog = Prolog(path)
    if prolog.doctype is not None and "<!ENTITY" in prolog.doctype:
        raise InputError(
            f"{path}: its DOCTYPE declares entities, which are refused "
            "(entity expansion can exhaust memory: a 'billion laughs' file)"
        )
    return prolog
