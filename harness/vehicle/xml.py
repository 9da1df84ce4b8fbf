"""Reading a JSBSim aircraft file strictly: the XML without a DTD, with
JSBSim's data lines and the line of every element, JSBSim's unit
conversions and number syntax, and `VehicleError`, which names the file,
the element and its line."""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable
from xml.parsers import expat




# --------------------------------------------------------------------------
# Errors


class VehicleError(ValueError):
    """A vehicle file the harness cannot evaluate exactly as JSBSim does,
    with the file, the element and its line."""

    def __init__(self, path, message: str, element: str | None = None, line: int | None = None):
        self.path = str(path)
        self.element = element
        self.line = line
        self.message = message
        where = self.path
        if line is not None:
            where += f":{line}"
        if element is not None:
            where += f": <{element}>"
        super().__init__(f"{where}: {message}")



# Unit conversions, FGXMLElement.cpp Element::Element(): convert[from][to],
# written with the same floating-point expressions so each factor is the
# same double.  Only the conversions to the target units this reader uses.
_M_FT = 3.2808399
_CM_FT = 0.032808399
_KM_FT = 3280.8399
_IN_FT = 1.0 / 12.0
_LBS_KG = 0.45359237
_SLUG_KG = 14.59390
_CONVERT = {
    "FT": {"FT": 1.0, "M": _M_FT, "CM": _CM_FT, "KM": _KM_FT, "IN": _IN_FT},
    "IN": {"IN": 1.0, "FT": 12.0, "M": _M_FT * 12.0},
    "FT2": {"FT2": 1.0, "M2": _M_FT * _M_FT, "CM2": _CM_FT * _CM_FT, "IN2": 1.0 / 144.0},
    "LBS": {"LBS": 1.0, "KG": 1.0 / _LBS_KG, "SLUG": _SLUG_KG / _LBS_KG, "N": 0.22482},
    "SLUG*FT2": {"SLUG*FT2": 1.0, "KG*M2": 1.0 / 1.35594},
    "RAD": {"RAD": 1.0, "DEG": 1.0 / (180.0 / math.pi)},
}

# atof_locale_c (src/input_output/string_utilities.cpp): the only numbers JSBSim reads.
_NUMBER_RE = re.compile(r"^\s*[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?\s*$", re.ASCII)
TOKEN_RE = re.compile(r"^[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?$", re.ASCII)
# A property path: SimGear names (a letter or '_', then letters, digits,
# '_', '-', '.'), joined by '/'.  No leading '/', no '..', no [index].
_PROPERTY_RE = re.compile(r"^[A-Za-z_][A-Za-z0-9_.\-]*(/[A-Za-z_][A-Za-z0-9_.\-]*)*$", re.ASCII)
_C_SPACE = " \t\n\v\f\r"  # isspace() in the C locale, JSBSim's trim()


# --------------------------------------------------------------------------
# XML without a DTD, with JSBSim's data lines and the line of every element


@dataclass
class El:
    tag: str
    attrib: dict
    line: int
    children: list
    lines: list  # JSBSim data lines: text split at '\n', trimmed, empties dropped
    _text: list


class _Refused(Exception):
    pass


# The deepest element nesting a vehicle file may have: JSBSim's own files
# nest about 15 deep; the function compiler recurses once per level.
MAX_DEPTH = 200


class _TooDeep(Exception):
    pass


def parse_xml(path: Path, external_doctype: bool = False) -> El:
    """Parse with expat (the parser under ElementTree), refusing any DOCTYPE
    before its internal subset is read, so no entity is ever declared,
    expanded or fetched.  Data lines as FGXMLParse::dumpDataLines makes them.
    With `external_doctype` a DOCTYPE that only names an external DTD (a
    PUBLIC or SYSTEM identifier, no internal subset: DAVE-ML files name
    theirs) is let through; that DTD is never read."""
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise VehicleError(path, f"cannot read: {exc.strerror}") from None
    parser = expat.ParserCreate()
    parser.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
    stack: list[El] = []
    root: list[El] = []

    def refuse(what):
        def handler(*_args):
            raise _Refused(f"{what} refused: the vehicle file must not declare a DTD or entities (no entity is expanded)")
        return handler

    def dump(el):
        if el._text:
            for piece in "".join(el._text).split("\n"):
                piece = piece.strip(_C_SPACE)
                if piece:
                    el.lines.append(piece)
            el._text.clear()

    def start(tag, attrib):
        if len(stack) >= MAX_DEPTH:
            raise _TooDeep(tag)
        el = El(tag, dict(attrib), parser.CurrentLineNumber, [], [], [])
        if stack:
            dump(stack[-1])
            stack[-1].children.append(el)
        else:
            root.append(el)
        stack.append(el)

    def end(_tag):
        dump(stack.pop())

    def text(chunk):
        if stack:
            stack[-1]._text.append(chunk)

    def doctype(_name, _system_id, _public_id, has_internal_subset):
        if has_internal_subset or not external_doctype:
            refuse("DOCTYPE declaration")()

    parser.StartDoctypeDeclHandler = doctype
    parser.EntityDeclHandler = refuse("entity declaration")
    parser.UnparsedEntityDeclHandler = refuse("entity declaration")
    parser.NotationDeclHandler = refuse("notation declaration")
    parser.ExternalEntityRefHandler = refuse("external entity reference")
    parser.StartElementHandler = start
    parser.EndElementHandler = end
    parser.CharacterDataHandler = text
    try:
        parser.Parse(data, True)
    except _Refused as exc:
        raise VehicleError(path, str(exc), "!DOCTYPE", parser.CurrentLineNumber) from None
    except _TooDeep as exc:
        raise VehicleError(path, f"elements nested deeper than {MAX_DEPTH} (a JSBSim file needs about 15)", str(exc), parser.CurrentLineNumber) from None
    except expat.ExpatError as exc:
        raise VehicleError(path, f"not well-formed XML: {expat.ErrorString(exc.code)} (column {exc.offset})", line=exc.lineno) from None
    return root[0]


# --------------------------------------------------------------------------
# Reading elements strictly


class Reader:
    """Element access that fails with the file, the element and its line
    (as `error`, VehicleError or a subclass)."""

    error = VehicleError

    def __init__(self, path: Path):
        self.path = path

    def fail(self, el: El, message: str):
        raise self.error(self.path, message, el.tag, el.line)

    def attrs(self, el: El, allowed: Iterable[str]):
        allowed = tuple(allowed)
        for key in el.attrib:
            if key not in allowed:
                known = f" (known here: {', '.join(allowed)})" if allowed else ""
                self.fail(el, f"attribute {key!r} is not supported{known}")

    def children(self, el: El, allowed: Iterable[str]):
        allowed = tuple(allowed)
        for child in el.children:
            if child.tag not in allowed:
                known = f" (known here: {', '.join(allowed)})" if allowed else ""
                self.fail(child, f"element not supported inside <{el.tag}>{known}")

    def no_text(self, el: El):
        if el.lines:
            self.fail(el, f"unexpected text {el.lines[0]!r}")

    def once(self, el: El, tag: str, required: bool = False) -> El | None:
        found = [c for c in el.children if c.tag == tag]
        if len(found) > 1:
            self.fail(found[1], f"given twice in <{el.tag}> (first at line {found[0].line}); JSBSim reads only one")
        if not found:
            if required:
                self.fail(el, f"<{tag}> is missing (required)")
            return None
        return found[0]

    def leaf_text(self, el: El) -> str:
        self.children(el, ())
        if len(el.lines) != 1:
            self.fail(el, "expects exactly one line of text" if el.lines else "is empty")
        return el.lines[0]

    def number_text(self, el: El, text: str, what: str = "value") -> float:
        # atof_locale_c: the regex, then strtod; +-HUGE_VAL with ERANGE is refused.
        if not _NUMBER_RE.match(text):
            self.fail(el, f"{what} {text!r} is not a number")
        value = float(text.strip(_C_SPACE))
        if math.isinf(value):
            self.fail(el, f"{what} {text!r} is too large")
        return value

    def number(self, el: El) -> float:
        return self.number_text(el, self.leaf_text(el))

    def unit_factor(self, el: El, target: str) -> float:
        """FindElementValueAsNumberConvertTo: the factor from the element's
        unit attribute (none: the value is already in `target`)."""
        unit = el.attrib.get("unit")
        if unit is None:
            return 1.0
        table = _CONVERT[target]
        if unit not in table:
            self.fail(el, f"unit {unit!r} is not supported here (to {target}: {', '.join(table)})")
        return table[unit]

    def quantity(self, el: El, target: str) -> float:
        self.attrs(el, ("unit",))
        value = self.number(el)
        factor = self.unit_factor(el, target)
        return value * factor if "unit" in el.attrib else value

    def triplet(self, el: El, target: str, extra_attrs=()) -> tuple[float, float, float]:
        """FindElementTripletConvertTo: <x>, <y>, <z>, the element's unit."""
        self.attrs(el, ("unit", *extra_attrs))
        self.children(el, ("x", "y", "z"))
        self.no_text(el)
        factor = self.unit_factor(el, target)
        out = []
        for axis in "xyz":
            item = self.once(el, axis, required=True)
            self.attrs(item, ())
            value = self.number(item)
            out.append(value * factor if "unit" in el.attrib else value)
        return tuple(out)

    def prop_name(self, el: El, text: str) -> str:
        if not _PROPERTY_RE.fullmatch(text):
            self.fail(el, f"{text!r} is not a property name this reader supports (letters, digits, '_', '-', '.', joined by '/'; no index, no '#')")
        return text


