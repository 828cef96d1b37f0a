"""An lxml parser that never resolves entities or touches the network (no XXE, no bombs)."""

from lxml import etree

from .errors import InputError


def iter_elements(path, local_names):
    """Yield elements whose local name is in `local_names`, streaming, then free them."""
    try:
        context = etree.iterparse(
            path,
            events=("end",),
            resolve_entities=False,
            no_network=True,
            load_dtd=False,
            huge_tree=True,
            remove_comments=True,
        )
        for _, el in context:
            if etree.QName(el).localname in local_names:
                yield el
                parent = el.getparent()
                el.clear(keep_tail=False)
                if parent is not None and el.getprevious() is not None:
                    del parent[: parent.index(el)]
    except etree.XMLSyntaxError as e:
        raise InputError(f"broken XML in {path}: {e}") from None


def sniff(path, size=4096):
    with open(path, "rb") as f:
        return f.read(size).decode("utf-8", errors="replace")


def gml_id(el):
    """The element's gml:id (any GML version), or None."""
    for key, value in el.attrib.items():
        if key.endswith("}id") or key == "id":
            return value
    return None


def local(el):
    return etree.QName(el).localname


def children(el, name):
    return [c for c in el if isinstance(c.tag, str) and local(c) == name]


def descendants(el, name):
    return [c for c in el.iter() if isinstance(c.tag, str) and local(c) == name]


def parse_tree(path):
    """Whole-document parse with the same safety settings."""
    parser = etree.XMLParser(
        resolve_entities=False,
        no_network=True,
        load_dtd=False,
        huge_tree=True,
        remove_comments=True,
    )
    try:
        return etree.parse(path, parser)
    except etree.XMLSyntaxError as e:
        raise InputError(f"broken XML in {path}: {e}") from None
