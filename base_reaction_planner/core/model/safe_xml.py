"""A small element tree from XML text, with the standard library's expat, refusing DTDs.

``robot_description`` arrives over the network (a parameter anyone on the ROS
graph may set), so the parser must not expand entities: a document with a
``<!DOCTYPE …>`` (where every entity declaration, internal or external, lives)
is refused before any of it is read. Without a DTD expat defines only the five
predefined entities and character references, so neither an entity-expansion
bomb ("billion laughs") nor an external entity (a local file, a URL) can be
expressed. Element text is not kept: URDF carries its data in attributes.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from xml.parsers import expat


class XMLError(ValueError):
    """Text that is not well-formed XML, or XML with a DTD."""


@dataclass
class Element:
    """One XML element: tag, attributes, child elements, the line it starts on."""

    tag: str
    attrib: dict[str, str]
    line: int
    children: list["Element"] = field(default_factory=list)

    def find_all(self, tag: str) -> list["Element"]:
        """Direct children with this tag, in document order."""
        return [child for child in self.children if child.tag == tag]


class _Refused(Exception):
    """Raised inside an expat handler to stop the parse."""


def parse_xml(text: str | bytes, what: str = "document") -> Element:
    """The root element of ``text``; :class:`XMLError` for malformed XML or any DTD."""
    parser = expat.ParserCreate()
    parser.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
    stack: list[Element] = []
    roots: list[Element] = []

    def start(tag, attrib):
        element = Element(tag, dict(attrib), parser.CurrentLineNumber)
        (stack[-1].children if stack else roots).append(element)
        stack.append(element)

    def end(_tag):
        stack.pop()

    def refuse_dtd(*_args):
        raise _Refused(f"{what}: line {parser.CurrentLineNumber}: a DTD (<!DOCTYPE …>) is not accepted: "
                       "it could declare entities (expansion bombs, external files)")

    def refuse_entity(*_args):
        raise _Refused(f"{what}: line {parser.CurrentLineNumber}: entity declarations are not accepted")

    parser.StartElementHandler = start
    parser.EndElementHandler = end
    parser.StartDoctypeDeclHandler = refuse_dtd
    parser.EntityDeclHandler = refuse_entity
    parser.UnparsedEntityDeclHandler = refuse_entity
    parser.ExternalEntityRefHandler = refuse_entity
    try:
        parser.Parse(text, True)
    except _Refused as exc:
        raise XMLError(str(exc)) from None
    except expat.ExpatError as exc:
        raise XMLError(f"{what} is not well-formed XML: {expat.ErrorString(exc.code)} "
                       f"at line {exc.lineno}, column {exc.offset + 1}") from None
    if not roots:
        raise XMLError(f"{what} is empty")
    return roots[0]
