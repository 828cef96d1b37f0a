"""Object names and labels for a city's worth of objects, each in constant time.

FreeCAD (0.20 and 1.0) finds a free name by scanning every object of the document ("Building"
taken: Building001, Building002, ...), and with Document > DuplicateLabels off (the
default) checks each new label against every object's. Adding N objects so costs N^2: at
12,000 objects each name and each label took 1.3 ms (0.01 ms with both checks skipped).
While `bulk(doc)` is on, both checks are made here against sets, with FreeCAD's own
pattern, and FreeCAD's label check is off (the user's setting comes back afterwards)."""

import contextlib
import re

import FreeCAD

_PARAMS = "User parameter:BaseApp/Preferences/Document"
_BULK = {}  # document name -> _Taken, while bulk() is on


class _Taken:
    def __init__(self, doc, duplicates_ok):
        self.names = {o.Name for o in doc.Objects}
        self.labels = {o.Label for o in doc.Objects}
        self.duplicates_ok = duplicates_ok  # the user lets labels repeat: so do we
        self.next = {}  # (kind, stem) -> the number to try first


def _free(text, taken, counters, kind):
    """`text` if not taken, else the stem (trailing digits dropped) with the first free
    three-digit number, as FreeCAD numbers them (House, House001, House002, ...)."""
    if text not in taken:
        return text
    stem = re.sub(r"\d+$", "", text)
    n = counters.get((kind, stem), 1)
    while f"{stem}{n:03d}" in taken:
        n += 1
    counters[(kind, stem)] = n + 1
    return f"{stem}{n:03d}"


@contextlib.contextmanager
def bulk(doc):
    """Names and labels of the objects made through add_object / set_label in `doc` are
    checked here, in constant time, until the block ends."""
    if doc.Name in _BULK:  # nested: the outer block holds
        yield
        return
    params = FreeCAD.ParamGet(_PARAMS)
    before = params.GetBool("DuplicateLabels", False)
    _BULK[doc.Name] = _Taken(doc, before)
    params.SetBool("DuplicateLabels", True)
    try:
        yield
    finally:
        params.SetBool("DuplicateLabels", before)
        del _BULK[doc.Name]


def add_object(doc, type_, name):
    """doc.addObject(type_, name), with a free name found here while bulk() is on."""
    taken = _BULK.get(doc.Name)
    if taken is None:
        return doc.addObject(type_, name)
    obj = doc.addObject(type_, _free(name, taken.names, taken.next, "name"))
    taken.names.add(obj.Name)
    taken.labels.add(obj.Label)  # its name, until set_label
    return obj


def set_label(obj, text):
    """obj.Label = text, made unique as FreeCAD would (unless the user allows repeats)."""
    taken = _BULK.get(obj.Document.Name)
    if taken is None:
        obj.Label = text
        return
    if taken.duplicates_ok:
        obj.Label = text
        return
    if obj.Label == text:
        return
    if obj.Label != obj.Name:  # a label set before, now replaced (the name stays reserved)
        taken.labels.discard(obj.Label)
    obj.Label = _free(text, taken.labels, taken.next, "label")
    taken.labels.add(obj.Label)
