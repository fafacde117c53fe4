#!/usr/bin/env python3
"""Generates Lookout's C++ message types from the project's IDL files.

idlc (Cyclone DDS) generates the C types and topic descriptors that go on the wire; this
script generates, for the same IDL, the C++ structs that components use (std::string,
std::vector, std::array, ROS 2 style names: sensor_msgs::msg::Image for the wire type
sensor_msgs::msg::dds_::Image_) and their TypeSupport: conversion to the C type (borrowing
buffers, no copy) and from it, a visitor of the fields (which idl/cdr.hpp reads CDR with), and
a readable printer.

It reads the subset of IDL the project uses: modules, @final structs, constants in
<Type>_Constants modules, primitive types, string, sequence<T>, fixed arrays, scoped names.
Anything else is an error naming the file and line.

usage: generate_cpp.py OUT_DIR IDL...   (writes OUT_DIR/<name>.hpp and OUT_DIR/all_types.hpp)
"""
import os
import re
import sys

PRIMITIVES = {
    "boolean": "bool", "octet": "uint8_t", "char": "char",
    "int8": "int8_t", "uint8": "uint8_t", "int16": "int16_t", "uint16": "uint16_t",
    "int32": "int32_t", "uint32": "uint32_t", "int64": "int64_t", "uint64": "uint64_t",
    "short": "int16_t", "long": "int32_t", "float": "float", "double": "double",
}


class IdlError(Exception):
    pass


def tokenize(path, text):
    tokens = []
    pattern = re.compile(
        r'(?P<ws>[ \t\r]+)|(?P<nl>\n)|(?P<lc>//[^\n]*)|(?P<bc>/\*.*?\*/)|'
        r'(?P<pp>#[^\n]*)|(?P<str>"[^"]*")|(?P<num>-?[0-9][0-9.eExX+a-fA-F]*)|'
        r'(?P<id>[A-Za-z_][A-Za-z0-9_]*)|(?P<scope>::)|(?P<ann>@)|(?P<p>[{};<>\[\]=,()])',
        re.S)
    line, pos = 1, 0
    while pos < len(text):
        m = pattern.match(text, pos)
        if not m:
            raise IdlError(f"{path}:{line}: unexpected character {text[pos]!r}")
        kind = m.lastgroup
        value = m.group(kind)
        if kind not in ("ws", "nl", "lc", "bc"):
            tokens.append((kind, value, line))
        line += value.count("\n")
        pos = m.end()
    return tokens


class Parser:
    def __init__(self, path, tokens):
        self.path, self.tokens, self.i = path, tokens, 0
        self.includes, self.structs, self.constants = [], [], {}

    def error(self, msg):
        line = self.tokens[min(self.i, len(self.tokens) - 1)][2] if self.tokens else 0
        raise IdlError(f"{self.path}:{line}: {msg}")

    def peek(self):
        return self.tokens[self.i][1] if self.i < len(self.tokens) else None

    def take(self, expected=None):
        if self.i >= len(self.tokens):
            self.error(f"unexpected end of file, expected {expected or 'more'}")
        kind, value, _ = self.tokens[self.i]
        if expected is not None and value != expected:
            self.error(f"expected '{expected}', found '{value}'")
        self.i += 1
        return value

    def parse(self):
        while self.i < len(self.tokens):
            self.definition([])
        return self

    def definition(self, scope):
        kind, value, _ = self.tokens[self.i]
        if kind == "pp":
            m = re.match(r'#include\s+"([^"]+)\.idl"', value)
            if not m:
                self.error(f"unsupported preprocessor line {value!r}")
            self.includes.append(m.group(1))
            self.i += 1
        elif value == "module":
            self.take()
            name = self.take()
            self.take("{")
            while self.peek() != "}":
                self.definition(scope + [name])
            self.take("}")
            self.take(";")
        elif value == "@":
            self.take()
            annotation = self.take()
            if annotation not in ("final", "appendable"):
                self.error(f"unsupported annotation @{annotation}")
        elif value == "struct":
            self.struct(scope)
        elif value == "const":
            self.const(scope)
        else:
            self.error(f"unsupported definition '{value}'")

    def type_spec(self):
        name = self.take()
        if name == "sequence":
            self.take("<")
            inner = self.type_spec()
            self.take(">")
            return ("sequence", inner)
        if name == "string":
            return ("string",)
        if name == "unsigned":
            base = self.take()
            if base == "long" and self.peek() == "long":
                self.take()
                return ("prim", "uint64")
            return ("prim", {"short": "uint16", "long": "uint32"}[base])
        if name == "long" and self.peek() == "long":
            self.take()
            return ("prim", "int64")
        if name in PRIMITIVES:
            return ("prim", name)
        parts = [name]
        while self.peek() == "::":
            self.take()
            parts.append(self.take())
        return ("struct", parts)

    def struct(self, scope):
        self.take("struct")
        name = self.take()
        self.take("{")
        members = []
        while self.peek() != "}":
            line = self.tokens[self.i][2]
            t = self.type_spec()
            member = self.take()
            array = None
            if self.peek() == "[":
                self.take()
                array = int(self.take())
                self.take("]")
            self.take(";")
            if t[0] == "sequence" and t[1] == ("prim", "boolean"):
                raise IdlError(f"{self.path}:{line}: sequence<boolean> is not supported "
                               "(std::vector<bool> has no contiguous buffer); use uint8")
            members.append((t, member, array))
        self.take("}")
        self.take(";")
        self.structs.append({"scope": scope, "name": name, "members": members})

    def const(self, scope):
        self.take("const")
        t = self.type_spec()
        name = self.take()
        self.take("=")
        value = self.take()
        self.take(";")
        if not scope or not scope[-1].endswith("_Constants"):
            self.error("constants must live in a <Type>_Constants module")
        owner = tuple(scope[:-1] + [scope[-1][: -len("_Constants")] + "_"])
        self.constants.setdefault(owner, []).append((t, name, value))


def cpp_namespace(scope):
    """sensor_msgs::msg::dds_ -> sensor_msgs::msg (ROS 2's C++ names)."""
    return "::".join(p for p in scope if p != "dds_")


def cpp_name(name):
    return name[:-1] if name.endswith("_") else name


def c_name(scope, name):
    return "_".join(scope + [name])


def cpp_type(t):
    if t[0] == "prim":
        return PRIMITIVES[t[1]]
    if t[0] == "string":
        return "std::string"
    if t[0] == "sequence":
        return f"std::vector<{cpp_type(t[1])}>"
    parts = t[1]
    return "::" + cpp_namespace(parts[:-1]) + "::" + cpp_name(parts[-1])


def emit_struct(s, constants):
    scope, name = s["scope"], s["name"]
    cname = c_name(scope, name)
    cpp = cpp_name(name)
    full = "::" + cpp_namespace(scope) + "::" + cpp
    out = [f"namespace {cpp_namespace(scope)} {{", f"struct {cpp} {{"]
    for t, cname_, value in constants.get(tuple(scope + [name]), []):
        ctype = "const char*" if t[0] == "string" else cpp_type(t)
        out.append(f"  static constexpr {ctype} {cname_} = {value};")
    for t, member, array in s["members"]:
        base = cpp_type(t)
        if array is not None:
            out.append(f"  std::array<{base}, {array}> {member}{{}};")
        else:
            out.append(f"  {base} {member}{{}};")
    out.append(f"  bool operator==(const {cpp}&) const = default;")
    out.append("};")
    out.append(f"}}  // namespace {cpp_namespace(scope)}")
    out.append("")
    out.append("namespace lookout::idl {")
    out.append("template <>")
    out.append(f"struct TypeSupport<{full}> {{")
    out.append(f"  using Message = {full};")
    out.append(f"  using CType = {cname};")
    out.append(f"  static constexpr const char* kTypeName = \"{'::'.join(scope + [name])}\";")
    ros = "/".join(p for p in scope if p != "dds_") + "/" + cpp
    out.append(f"  static constexpr const char* kRosName = \"{ros}\";")
    out.append(f"  static const dds_topic_descriptor_t* descriptor() {{ return &{cname}_desc; }}")
    # to_c
    out.append("  static void to_c(const Message& m, CType& c, BorrowArena& arena) {")
    out.append("    (void)arena;")
    for t, member, array in s["members"]:
        if array is not None:
            if t[0] == "struct":
                out.append(f"    for (std::size_t i = 0; i < {array}; ++i) "
                           f"TypeSupport<{cpp_type(t)}>::to_c(m.{member}[i], c.{member}[i], arena);")
            elif t[0] == "string":
                out.append(f"    for (std::size_t i = 0; i < {array}; ++i) "
                           f"c.{member}[i] = borrow_string(m.{member}[i]);")
            else:
                out.append(f"    std::copy(m.{member}.begin(), m.{member}.end(), c.{member});")
        elif t[0] == "prim":
            out.append(f"    c.{member} = m.{member};")
        elif t[0] == "string":
            out.append(f"    c.{member} = borrow_string(m.{member});")
        elif t[0] == "struct":
            out.append(f"    TypeSupport<{cpp_type(t)}>::to_c(m.{member}, c.{member}, arena);")
        else:
            out.append(f"    borrow_sequence(m.{member}, c.{member}, arena);")
    out.append("  }")
    # from_c
    out.append("  static void from_c(const CType& c, Message& m) {")
    for t, member, array in s["members"]:
        if array is not None:
            if t[0] == "struct":
                out.append(f"    for (std::size_t i = 0; i < {array}; ++i) "
                           f"TypeSupport<{cpp_type(t)}>::from_c(c.{member}[i], m.{member}[i]);")
            elif t[0] == "string":
                out.append(f"    for (std::size_t i = 0; i < {array}; ++i) "
                           f"m.{member}[i] = copy_string(c.{member}[i]);")
            else:
                out.append(f"    std::copy(c.{member}, c.{member} + {array}, m.{member}.begin());")
        elif t[0] == "prim":
            out.append(f"    m.{member} = c.{member};")
        elif t[0] == "string":
            out.append(f"    m.{member} = copy_string(c.{member});")
        elif t[0] == "struct":
            out.append(f"    TypeSupport<{cpp_type(t)}>::from_c(c.{member}, m.{member});")
        else:
            out.append(f"    copy_sequence(c.{member}, m.{member});")
    out.append("  }")
    # visit: each field with its name, for code generic over every message (idl/cdr.hpp)
    out.append("  // Calls f(name, field) for each field in order; M is Message or const Message.")
    out.append("  template <class M, class F>")
    out.append("  static void visit(M& m, F&& f) {")
    if not s["members"]:
        out.append("    (void)m; (void)f;")
    for t, member, array in s["members"]:
        out.append(f"    f(\"{member}\", m.{member});")
    out.append("  }")
    # print
    out.append("  static void print(std::ostream& os, const Message& m, int indent) {")
    if not s["members"]:
        out.append("    (void)os; (void)m; (void)indent;")
    for t, member, array in s["members"]:
        out.append(f"    print_field(os, indent, \"{member}\", m.{member});")
    out.append("  }")
    out.append("};")
    out.append("}  // namespace lookout::idl")
    out.append("")
    return "\n".join(out)


ROS2MSG_TYPES = {
    "boolean": "bool", "octet": "byte", "char": "char",
    "int8": "int8", "uint8": "uint8", "int16": "int16", "uint16": "uint16",
    "int32": "int32", "uint32": "uint32", "int64": "int64", "uint64": "uint64",
    "short": "int16", "long": "int32", "float": "float32", "double": "float64",
}


def ros2msg_name(scope, name):
    """(sensor_msgs, msg, dds_), Image_ -> sensor_msgs/Image, as .msg files name a type."""
    return scope[0] + "/" + cpp_name(name)


def ros2msg_type(t):
    if t[0] == "prim":
        return ROS2MSG_TYPES[t[1]]
    if t[0] == "string":
        return "string"
    if t[0] == "sequence":
        return ros2msg_type(t[1]) + "[]"
    return ros2msg_name(t[1][:-1], t[1][-1])


def ros2msg_text(s, constants):
    """The struct as a ROS 2 .msg file: constants, then fields."""
    lines = []
    for t, name, value in constants.get(tuple(s["scope"] + [s["name"]]), []):
        lines.append(f"{ros2msg_type(t)} {name}={value}")
    for t, member, array in s["members"]:
        suffix = f"[{array}]" if array is not None else ""
        lines.append(f"{ros2msg_type(t)}{suffix} {member}")
    return "".join(line + "\n" for line in lines)


def ros2msg_definition(s, structs, constants):
    """The schema rosbag2 writes: the type's .msg text, then each type it uses (depth first,
    once each) after a line of 80 '=' and 'MSG: pkg/Name'."""
    def dependencies(struct):
        for t, _, _ in struct["members"]:
            while t[0] == "sequence":
                t = t[1]
            if t[0] == "struct":
                yield ros2msg_name(t[1][:-1], t[1][-1])

    seen = set()

    def text(struct):
        out = ros2msg_text(struct, constants)
        for dep in dependencies(struct):
            if dep in seen:
                continue
            seen.add(dep)
            if dep not in structs:
                raise IdlError(f"{ros2msg_name(struct['scope'], struct['name'])} uses {dep}, "
                               "which no IDL file defines")
            out += "\n" + "=" * 80 + "\nMSG: " + dep + "\n" + text(structs[dep])
        return out

    return text(s)


def main():
    if len(sys.argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    out_dir = sys.argv[1]
    os.makedirs(out_dir, exist_ok=True)
    every = []
    structs, constants = {}, {}  # every file's, for the .msg definitions
    try:
        for path in sys.argv[2:]:
            with open(path, encoding="utf-8") as f:
                parsed = Parser(path, tokenize(path, f.read())).parse()
            stem = os.path.splitext(os.path.basename(path))[0]
            constants.update(parsed.constants)
            lines = [
                f"// Generated from {os.path.basename(path)} by idl/generate_cpp.py. Do not edit.",
                "#pragma once",
                "#include <array>",
                "#include <cstdint>",
                "#include <string>",
                "#include <vector>",
                "",
                f'#include "{stem}.h"',
                '#include "idl/cdr.hpp"',
                '#include "idl/type_support.hpp"',
            ]
            lines += [f'#include "msg/{inc}.hpp"' for inc in parsed.includes]
            lines.append("")
            for s in parsed.structs:
                structs[ros2msg_name(s["scope"], s["name"])] = s
                lines.append(emit_struct(s, parsed.constants))
                every.append(("::" + cpp_namespace(s["scope"]) + "::" + cpp_name(s["name"]), stem, s))
            text = "\n".join(lines) + "\n"
            target = os.path.join(out_dir, stem + ".hpp")
            # Rewriting an unchanged header would rebuild everything that includes it.
            if not os.path.exists(target) or open(target, encoding="utf-8").read() != text:
                with open(target, "w", encoding="utf-8") as f:
                    f.write(text)
    except IdlError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    stems = sorted({stem for _, stem, _ in every})
    lines = ["// Generated by idl/generate_cpp.py. Do not edit.", "#pragma once", ""]
    lines += [f'#include "msg/{stem}.hpp"' for stem in stems]
    lines += ["", "namespace lookout::idl {",
              "// Calls f.template operator()<T>() for every message type of the project.",
              "template <class F>", "void for_each_message_type(F&& f) {"]
    lines += [f"  f.template operator()<{name}>();" for name, _, _ in every]
    lines += ["}", "",
              "// The type's ROS 2 message definition with its dependencies, as rosbag2 writes it",
              "// into an MCAP schema (encoding ros2msg).",
              "template <class T>", "struct Ros2MessageDefinition;"]
    try:
        for name, _, s in every:
            lines += ["template <>", f"struct Ros2MessageDefinition<{name}> {{",
                      f'  static constexpr const char* kText = R"msg({ros2msg_definition(s, structs, constants)})msg";',
                      "};"]
    except IdlError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    lines += ["}  // namespace lookout::idl", ""]
    text = "\n".join(lines)
    target = os.path.join(out_dir, "all_types.hpp")
    if not os.path.exists(target) or open(target, encoding="utf-8").read() != text:
        with open(target, "w", encoding="utf-8") as f:
            f.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
