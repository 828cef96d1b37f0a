"""Entity bombs in every XML reader (CityGML, OSM, FG-GML, and GML that goes to GDAL): a
DOCTYPE that declares entities is refused before any parser reads it, in a child process
held to 1 GiB and 60 s, whether the bomb sits in text, in an attribute or in parameter
entities; and a long prolog does not hide the format."""

import json
import os
import resource
import subprocess
import sys

import pytest
from conftest import REPO

LAUGHS = "".join(
    f'<!ENTITY lol{i} "{("&lol%d;" % (i - 1)) * 10 if i else "lol"}">' for i in range(10)
)
PARAMETER = (
    '<!ENTITY % pe0 "xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx">'
    + "".join(f'<!ENTITY % pe{i} "{("%pe" + str(i - 1) + ";") * 10}">' for i in range(1, 9))
    + '<!ENTITY big "%pe8;">'
)
CITYGML = """<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE core:CityModel [{dtd}]>
<core:CityModel xmlns:core="http://www.opengis.net/citygml/2.0"
 xmlns:bldg="http://www.opengis.net/citygml/building/2.0" xmlns:gml="http://www.opengis.net/gml"
 xmlns:gen="http://www.opengis.net/citygml/generics/2.0">
<core:cityObjectMember><bldg:Building gml:id="{attr}">
<gen:stringAttribute name="x"><gen:value>{text}</gen:value></gen:stringAttribute>
<bldg:lod0FootPrint><gml:MultiSurface srsName="EPSG:25832"><gml:surfaceMember><gml:Polygon>
<gml:exterior><gml:LinearRing><gml:posList>0 0 0 10 0 0 10 10 0 0 10 0 0 0 0</gml:posList>
</gml:LinearRing></gml:exterior></gml:Polygon></gml:surfaceMember></gml:MultiSurface>
</bldg:lod0FootPrint></bldg:Building></core:cityObjectMember></core:CityModel>
"""
OSM = """<?xml version="1.0"?>
<!DOCTYPE osm [{dtd}]>
<osm version="0.6">
<node id="1" lat="56.31" lon="38.13"/><node id="2" lat="56.31" lon="38.1302"/>
<node id="3" lat="56.3102" lon="38.1302"/>
<way id="9"><nd ref="1"/><nd ref="2"/><nd ref="3"/><nd ref="1"/>
<tag k="building" v="{attr}"/><tag k="name" v="x"/></way>
</osm>
"""
FGGML = """<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE Dataset [{dtd}]>
<Dataset xmlns="http://fgd.gsi.go.jp/spec/2008/FGD_GMLSchema" xmlns:gml="http://www.opengis.net/gml/3.2">
<BldA gml:id="{attr}"><fid>f1</fid><type>{text}</type></BldA></Dataset>
"""
PLAIN_GML = """<?xml version="1.0"?>
<!DOCTYPE FeatureCollection [{dtd}]>
<FeatureCollection xmlns:gml="http://www.opengis.net/gml" a="{attr}">{text}</FeatureCollection>
"""
TEMPLATES = {
    "citygml": (CITYGML, ".gml"),
    "osm": (OSM, ".osm"),
    "fggml": (FGGML, ".xml"),
    "gml": (PLAIN_GML, ".gml"),
}
BOMBS = {
    "text": (LAUGHS, "x", "&lol9;"),
    "attribute": (LAUGHS, "&lol9;", "x"),
    "parameter": (PARAMETER, "&big;", "&big;"),
    "repeated": ('<!ENTITY k "' + "k" * 5000 + '">', "&k;" * 1000, "&k;" * 100000),
}

CHILD = """
import json, resource, sys
resource.setrlimit(resource.RLIMIT_AS, (2**30, 2**30))
sys.path.insert(0, {repo!r})
from UrbanWB.readers import InputError, read_features
try:
    read_features(sys.argv[1])
    print(json.dumps({{"refused": False}}))
except InputError as e:
    print(json.dumps({{"refused": True, "message": str(e)}}))
"""


@pytest.mark.parametrize("fmt", sorted(TEMPLATES))
@pytest.mark.parametrize("bomb", sorted(BOMBS))
def test_entity_bombs_are_refused_before_parsing(tmp_path, fmt, bomb):
    template, suffix = TEMPLATES[fmt]
    dtd, attr, text = BOMBS[bomb]
    path = tmp_path / f"bomb{suffix}"
    path.write_text(template.format(dtd=dtd, attr=attr, text=text))
    r = subprocess.run(
        [sys.executable, "-c", CHILD.format(repo=REPO), str(path)],
        capture_output=True,
        text=True,
        timeout=60,
        preexec_fn=lambda: resource.setrlimit(resource.RLIMIT_CPU, (60, 60)),
    )
    assert r.returncode == 0, r.stderr[-2000:]
    out = json.loads(r.stdout.strip().splitlines()[-1])
    assert out["refused"] and "declares entities" in out["message"], out
    assert "Traceback" not in r.stderr


def test_an_external_entity_is_refused_and_its_file_not_read(tmp_path):
    from UrbanWB.readers import InputError, read_features

    secret = tmp_path / "secret.txt"
    secret.write_text("TOPSECRET")
    path = tmp_path / "x.xml"
    path.write_text(
        FGGML.format(dtd=f'<!ENTITY xxe SYSTEM "file://{secret}">', attr="b", text="&xxe;")
    )
    with pytest.raises(InputError, match="declares entities") as e:
        read_features(str(path))
    assert "TOPSECRET" not in str(e.value)


def test_a_doctype_without_entities_and_a_long_comment_before_the_root_still_read(tmp_path):
    """A DOCTYPE that only names the root is harmless; a 25 kB comment before the root does
    not hide the format (detection read only the first 8 kB)."""
    from UrbanWB.readers import detect_format, read_features

    body = CITYGML.replace(
        "<!DOCTYPE core:CityModel [{dtd}]>\n",
        "<!DOCTYPE core:CityModel>\n<!-- " + "c" * 25000 + " -->\n",
    )
    path = tmp_path / "long.xml"
    path.write_text(body.format(attr="b1", text="plain"))
    assert detect_format(str(path)) == "citygml"
    result = read_features(str(path), crs="EPSG:25832")
    assert [f.id for f in result.features] == ["b1"]
    assert os.path.getsize(path) > 25000
