#!/usr/bin/env python3
"""The API-docs test (CTest `api_docs`; docs/api.md).

    scripts/api_docs_test.py DOXYGEN DOXYFILE XML_DIR SOURCE_DIR

Runs Doxygen over the public headers (docs/Doxyfile.in: undocumented entities and
documentation errors are warnings, and warnings fail the run), then closes the two gaps
Doxygen leaves open: it warns about an undocumented function, alias, enumeration or constant
at namespace scope only when the namespace itself is documented, and about one at global scope
only when its file is. So every namespace of the public headers must be documented
(docs/namespaces.dox) and nothing may be declared at global scope undocumented.
"""
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path


def described(element):
    """True when a compounddef or memberdef has a brief or detailed description."""
    for tag in ("briefdescription", "detaileddescription"):
        node = element.find(tag)
        if node is not None and "".join(node.itertext()).strip():
            return True
    return False


def main():
    if len(sys.argv) != 5:
        sys.exit("usage: api_docs_test.py DOXYGEN DOXYFILE XML_DIR SOURCE_DIR")
    doxygen, doxyfile, xml_dir, source_dir = sys.argv[1:]
    run = subprocess.run([doxygen, doxyfile], cwd=source_dir)
    if run.returncode != 0:
        sys.exit("api_docs: Doxygen failed (the warnings above: document every public entity)")

    problems = []
    index = ET.parse(Path(xml_dir) / "index.xml").getroot()
    for compound in index.findall("compound"):
        kind, name = compound.get("kind"), compound.findtext("name")
        if kind not in ("namespace", "file"):
            continue
        definition = ET.parse(Path(xml_dir) / (compound.get("refid") + ".xml")).getroot()
        compounddef = definition.find("compounddef")
        if kind == "namespace":
            # Namespaces only referred to (std, boost: location "[generated]") declare nothing.
            declares = compounddef.find(".//memberdef") is not None or compounddef.find("innerclass") is not None
            if declares and not described(compounddef):
                problems.append(f"namespace {name} is not documented (add it to docs/namespaces.dox)")
            continue
        # A file compound's own members are those at global scope.
        for member in compounddef.iter("memberdef"):
            if not described(member):
                location = member.find("location")
                where = f"{location.get('file')}:{location.get('line')}" if location is not None else name
                problems.append(f"{where}: {member.get('kind')} {member.findtext('name')} at global "
                                "scope is not documented")
    for problem in problems:
        print(f"api_docs: {problem}", file=sys.stderr)
    if problems:
        sys.exit(1)
    print("api_docs: every public entity is documented")


if __name__ == "__main__":
    main()
