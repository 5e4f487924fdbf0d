"""Parser for the IDL subset that tandem's topic types use.

The subset: nested modules, enums, @final structs, @key fields, the IDL primitive types,
string and string<N>, sequence<T> and sequence<T, N>, fixed one-dimensional arrays, and
references to earlier structs and enums. Anything else is an error naming the file and line,
so the generators never guess.

Every emitter (project C++ structs, Fast DDS converters, Cyclone converters, MCAP schemas)
reads this one model, so the IDL is the single source of the types.
"""
from __future__ import annotations

import os
import re
import sys
from dataclasses import dataclass, field
from typing import Optional

PRIMITIVES = {
    # IDL name -> C++ type of the project's structs
    "boolean": "bool",
    "octet": "uint8_t",
    "char": "char",
    "int8": "int8_t",
    "uint8": "uint8_t",
    "int16": "int16_t",
    "uint16": "uint16_t",
    "int32": "int32_t",
    "uint32": "uint32_t",
    "int64": "int64_t",
    "uint64": "uint64_t",
    "short": "int16_t",
    "unsigned short": "uint16_t",
    "long": "int32_t",
    "unsigned long": "uint32_t",
    "long long": "int64_t",
    "unsigned long long": "uint64_t",
    "float": "float",
    "double": "double",
}



def write_if_changed(path: str, text: str) -> None:
    """Writes `text` to `path` only when it differs, so that dependants are not rebuilt needlessly."""
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    if os.path.exists(path):
        with open(path, encoding="utf-8") as f:
            if f.read() == text:
                return
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)


class IdlError(Exception):
    pass


@dataclass
class TypeRef:
    """A field's type. kind is one of: primitive, string, sequence, struct, enum."""

    kind: str
    name: str = ""  # primitive IDL name, or the struct/enum name
    bound: int = 0  # string<N> / sequence<T, N>; 0 = unbounded
    element: Optional["TypeRef"] = None  # for sequences

    def cpp(self, ns: str = "") -> str:
        if self.kind == "primitive":
            return PRIMITIVES[self.name]
        if self.kind == "string":
            return "std::string"
        if self.kind == "sequence":
            return f"std::vector<{self.element.cpp(ns)}>"
        return (ns + "::" if ns else "") + self.name


@dataclass
class Field:
    name: str
    type: TypeRef
    array: int = 0  # fixed array length; 0 = not an array
    key: bool = False
    comment: str = ""

    def cpp_type(self, ns: str = "") -> str:
        t = self.type.cpp(ns)
        return f"std::array<{t}, {self.array}>" if self.array else t


@dataclass
class Enum:
    name: str
    modules: list[str]
    values: list[str]

    @property
    def scoped(self) -> str:
        return "::".join(self.modules + [self.name])


@dataclass
class Struct:
    name: str
    modules: list[str]
    fields: list[Field]
    extensibility: str
    comment: str = ""

    @property
    def scoped(self) -> str:
        """The registered DDS type name, e.g. tandem::msg::VehicleState (identical on both vendors)."""
        return "::".join(self.modules + [self.name])

    @property
    def c_name(self) -> str:
        """Cyclone idlc's C struct name, e.g. tandem_msg_VehicleState."""
        return "_".join(self.modules + [self.name])

    @property
    def keys(self) -> list[Field]:
        return [f for f in self.fields if f.key]


@dataclass
class Model:
    path: str
    structs: list[Struct] = field(default_factory=list)
    enums: list[Enum] = field(default_factory=list)

    def find(self, name: str):
        for s in self.structs:
            if s.name == name:
                return s
        for e in self.enums:
            if e.name == name:
                return e
        return None

    def topic_structs(self) -> list[Struct]:
        """Structs that carry a FrameHeader or a key: the ones that are published on a topic."""
        return [s for s in self.structs if s.keys or any(f.name == "header" for f in s.fields)]


_TOKEN = re.compile(
    r"\s*(?:(//[^\n]*)|(/\*.*?\*/)|(@\w+)|([A-Za-z_]\w*)|(\d+)|(::)|([{}<>\[\];,=()]))", re.S
)


def _tokenize(text: str, path: str):
    pos, line = 0, 1
    tokens = []
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if not m:
            rest = text[pos:].lstrip()
            if not rest:
                break
            line += text[pos : len(text) - len(rest)].count("\n")
            raise IdlError(f"{path}:{line}: unexpected character {rest[0]!r}")
        line += text[pos : m.start(0) + (len(m.group(0)) - len(m.group(0).lstrip()))].count("\n")
        tok = m.group(0).strip()
        if m.group(1):
            tokens.append(("comment", tok[2:].strip(), line))
        elif m.group(2):
            pass
        elif m.group(3):
            tokens.append(("annot", tok[1:], line))
        elif m.group(5):
            tokens.append(("int", tok, line))
        else:
            tokens.append(("word" if m.group(4) else "punct", tok, line))
        line += tok.count("\n")
        pos = m.end(0)
    return tokens


class _Parser:
    def __init__(self, path: str, text: str):
        self.path = path
        self.toks = _tokenize(text, path)
        self.i = 0
        self.model = Model(path)
        self.pending_comment = ""

    def err(self, msg: str):
        line = self.toks[min(self.i, len(self.toks) - 1)][2] if self.toks else 0
        raise IdlError(f"{self.path}:{line}: {msg}")

    def peek(self, skip_comments=True):
        j = self.i
        while skip_comments and j < len(self.toks) and self.toks[j][0] == "comment":
            j += 1
        return self.toks[j] if j < len(self.toks) else ("eof", "", 0)

    def next(self):
        while self.i < len(self.toks) and self.toks[self.i][0] == "comment":
            self.i += 1
        if self.i >= len(self.toks):
            self.err("unexpected end of file")
        t = self.toks[self.i]
        self.i += 1
        return t

    def expect(self, value: str):
        t = self.next()
        if t[1] != value:
            self.i -= 1
            self.err(f"expected {value!r}, found {t[1]!r}")
        return t

    def trailing_comment(self, line: int) -> str:
        if self.i < len(self.toks) and self.toks[self.i][0] == "comment" and self.toks[self.i][2] == line:
            c = self.toks[self.i][1]
            self.i += 1
            return c
        return ""

    def parse(self) -> Model:
        self.parse_body([])
        if self.peek()[0] != "eof":
            self.err(f"unexpected {self.peek()[1]!r}")
        return self.model

    def parse_body(self, modules: list[str]):
        annots: list[str] = []
        while True:
            t = self.peek()
            if t[0] == "eof" or t[1] == "}":
                return
            t = self.next()
            if t[0] == "annot":
                annots.append(t[1])
                continue
            if t[1] == "module":
                name = self.next()[1]
                self.expect("{")
                self.parse_body(modules + [name])
                self.expect("}")
                self.expect(";")
            elif t[1] == "struct":
                self.parse_struct(modules, annots)
            elif t[1] == "enum":
                self.parse_enum(modules)
            else:
                self.i -= 1
                self.err(f"unsupported declaration {t[1]!r}")
            annots = []

    def parse_enum(self, modules):
        name = self.next()[1]
        self.expect("{")
        values = []
        while True:
            values.append(self.next()[1])
            t = self.next()
            if t[1] == "}":
                break
            if t[1] != ",":
                self.i -= 1
                self.err("expected ',' or '}' in enum")
        self.expect(";")
        self.model.enums.append(Enum(name, modules, values))

    def parse_type(self) -> TypeRef:
        t = self.next()
        w = t[1]
        if w == "unsigned":
            w2 = self.next()[1]
            if w2 == "long" and self.peek()[1] == "long":
                self.next()
                return TypeRef("primitive", "unsigned long long")
            return TypeRef("primitive", "unsigned " + w2)
        if w == "long" and self.peek()[1] == "long":
            self.next()
            return TypeRef("primitive", "long long")
        if w in PRIMITIVES:
            return TypeRef("primitive", w)
        if w == "string":
            bound = 0
            if self.peek()[1] == "<":
                self.next()
                bound = int(self.next()[1])
                self.expect(">")
            return TypeRef("string", bound=bound)
        if w == "sequence":
            self.expect("<")
            elem = self.parse_type()
            bound = 0
            if self.peek()[1] == ",":
                self.next()
                bound = int(self.next()[1])
            self.expect(">")
            if elem.kind == "sequence":
                self.err("nested sequences are not in the subset")
            return TypeRef("sequence", bound=bound, element=elem)
        ref = self.model.find(w)
        if ref is None:
            self.i -= 1
            self.err(f"unknown type {w!r}")
        return TypeRef("struct" if isinstance(ref, Struct) else "enum", w)

    def parse_struct(self, modules, annots):
        name = self.next()[1]
        ext = [a for a in annots if a in ("final", "appendable", "mutable")]
        other = [a for a in annots if a not in ("final", "appendable", "mutable")]
        if other:
            self.err(f"struct {name}: unsupported annotation @{other[0]}")
        if ext != ["final"]:
            self.err(f"struct {name} must be annotated @final (XCDR1 interop between the vendors)")
        self.expect("{")
        fields: list[Field] = []
        while self.peek()[1] != "}":
            key = False
            while self.peek()[0] == "annot":
                a = self.next()[1]
                if a != "key":
                    self.err(f"unsupported field annotation @{a}")
                key = True
            ftype = self.parse_type()
            fname_tok = self.next()
            if fname_tok[0] != "word":
                self.i -= 1
                self.err("expected a field name")
            arr = 0
            if self.peek()[1] == "[":
                self.next()
                arr = int(self.next()[1])
                self.expect("]")
                if self.peek()[1] == "[":
                    self.err("multi-dimensional arrays are not in the subset")
            semi = self.expect(";")
            comment = self.trailing_comment(semi[2])
            if any(f.name == fname_tok[1] for f in fields):
                self.err(f"struct {name}: duplicate field {fname_tok[1]!r}")
            fields.append(Field(fname_tok[1], ftype, arr, key, comment))
        self.expect("}")
        self.expect(";")
        self.model.structs.append(Struct(name, modules, fields, ext[0]))


def parse_file(path: str) -> Model:
    with open(path, encoding="utf-8") as f:
        return _Parser(path, f.read()).parse()


if __name__ == "__main__":
    m = parse_file(sys.argv[1])
    for s in m.structs:
        print(s.scoped, [(f.name, f.cpp_type(), f.key) for f in s.fields])
