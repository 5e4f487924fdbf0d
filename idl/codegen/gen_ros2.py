"""Emits tandem's types in ROS 2's conventions, from the IDL model and the topic table.

Usage:
  gen_ros2.py package IDL TOPICS_JSON OUT_DIR     the interface package tandem_msgs (colcon builds it)
  gen_ros2.py dds-idl IDL OUT_IDL                 the same types as DDS sees them under ROS 2
  gen_ros2.py header IDL TOPICS_JSON OUT_HEADER   the bridge's table (C++)
  gen_ros2.py mapping IDL TOPICS_JSON             the mapping table of docs/ros2.md (Markdown)
  gen_ros2.py cyclone-table IDL TANDEM_H ROS2_H OUT_CPP   Cyclone's descriptors of the ROS 2 names

ROS 2 types are keyless and their names follow its rules (design.ros2.org, "Topic and Service
name mapping to DDS"; rosidl's .msg grammar):
- one .msg per struct (nested structs are messages of their own), type names CamelCase as in
  the IDL, field names lower snake_case (potential_V -> potential_v);
- @key fields become ordinary fields, in place: the CDR layout of a @final struct does not
  depend on its keys, so a tandem sample's XCDR1 payload *is* the ROS 2 message's payload;
- double[N] -> float64[N], sequence<T, N> -> T[<=N], string<N> -> string<=N, boolean -> bool,
  octet -> byte; an enum becomes int32 (its CDR size) with one int32 constant per enumerator
  in the message that uses it;
- on DDS the type tandem::msg::X is tandem_msgs::msg::dds_::X_.

The ROS 2 topic of a tandem topic: rt/ + the topic name; a keyed topic is split into one ROS 2
topic per key value, tandem/<entity>_<value>/<rest>, where <entity> is the first key field
without its _id and <rest> is the topic name without a leading "<entity>_" (tandem/vehicle_state,
vehicle_id 1 -> rt/tandem/vehicle_1/state).
"""
from __future__ import annotations

import json
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from idl_model import IdlError, Struct, parse_file, write_if_changed  # noqa: E402

PACKAGE = "tandem_msgs"

ROS_PRIMITIVES = {
    "boolean": "bool",
    "octet": "byte",
    "char": "char",
    "int8": "int8",
    "uint8": "uint8",
    "int16": "int16",
    "uint16": "uint16",
    "int32": "int32",
    "uint32": "uint32",
    "int64": "int64",
    "uint64": "uint64",
    "short": "int16",
    "unsigned short": "uint16",
    "long": "int32",
    "unsigned long": "uint32",
    "long long": "int64",
    "unsigned long long": "uint64",
    "float": "float32",
    "double": "float64",
}

# The topics the bridge republishes unless a deployment chooses: the run's state at its rates.
# Not bridged by default: run_config (a JSON document, not data to plot), progress (the
# lock-step protocol) and the single obstacle_track events (one ROS 2 topic per track).
DEFAULT_BRIDGED = [
    "tandem/vehicle_state", "tandem/hook_state", "tandem/load_force", "tandem/payload_state",
    "tandem/cable_shape", "tandem/obstacle_tracks", "tandem/velocity_command", "tandem/reference",
    "tandem/formation_telemetry", "tandem/wind_field",
]

# What the bridge takes from ROS 2 into the run: obstacle tracks of declared external sources.
INBOUND = [("rt/tandem/external/obstacle_tracks", "tandem/obstacle_tracks")]

_FIELD_OK = re.compile(r"^(?!.*__)(?!.*_$)[a-z][a-z0-9_]*$")
_TYPE_OK = re.compile(r"^[A-Z][A-Za-z0-9]*$")


def ros_field_name(name: str) -> str:
    out = re.sub(r"(?<=[a-z0-9])([A-Z])", r"_\1", name).lower()
    if not _FIELD_OK.match(out):
        raise IdlError(f"field {name!r}: {out!r} is no valid ROS 2 field name")
    return out


def ros_type_name(s) -> str:
    if not _TYPE_OK.match(s.name):
        raise IdlError(f"type {s.name!r} is no valid ROS 2 message name")
    return s.name


def dds_type_name(s: Struct) -> str:
    return f"{PACKAGE}::msg::dds_::{ros_type_name(s)}_"


def reachable(model) -> list:
    """Every struct a topic struct uses, and the topic structs, in IDL order."""
    seen = set()

    def visit(s):
        if s.name in seen:
            return
        seen.add(s.name)
        for f in s.fields:
            t = f.type.element if f.type.kind == "sequence" else f.type
            if t.kind == "struct":
                visit(model.find(t.name))

    for s in model.topic_structs():
        visit(s)
    return [s for s in model.structs if s.name in seen]


def used_structs(model, s) -> list:
    out = []
    for f in s.fields:
        t = f.type.element if f.type.kind == "sequence" else f.type
        if t.kind == "struct" and t.name not in out:
            out.append(t.name)
    return out


def msg_type(t) -> str:
    if t.kind == "primitive":
        return ROS_PRIMITIVES[t.name]
    if t.kind == "string":
        return f"string<={t.bound}" if t.bound else "string"
    if t.kind == "enum":
        return "int32"
    return t.name  # a message of this package


def msg_text(model, s: Struct) -> str:
    lines = []
    if s.comment:
        lines += ["# " + c for c in s.comment.splitlines()]
    enums = []
    for f in s.fields:
        t = f.type.element if f.type.kind == "sequence" else f.type
        if t.kind == "enum" and t.name not in enums:
            enums.append(t.name)
    for e in enums:
        lines.append(f"# {e} (the values of the int32 fields of that enum)")
        for i, v in enumerate(model.find(e).values):
            lines.append(f"int32 {v}={i}")
    for f in s.fields:
        if f.type.kind == "sequence":
            el = msg_type(f.type.element)
            typ = f"{el}[<={f.type.bound}]" if f.type.bound else f"{el}[]"
        else:
            typ = msg_type(f.type) + (f"[{f.array}]" if f.array else "")
        note = []
        if f.key:
            note.append("key of the tandem topic")
        if f.comment:
            note.append(f.comment)
        lines.append(f"{typ} {ros_field_name(f.name)}" + (f"  # {'; '.join(note)}" if note else ""))
    return "\n".join(lines) + "\n"


def bare_msg_text(model, s: Struct) -> str:
    """The definition without comments: what MCAP's ros2msg schemas and the npm tools read."""
    out = []
    for line in msg_text(model, s).splitlines():
        code = line.split("#", 1)[0].rstrip()
        if code:
            out.append(code)
    return "\n".join(out) + "\n"


def schema_text(model, s: Struct) -> str:
    """A ros2msg MCAP schema: the message's definition, then each dependency's (rosbag2's form)."""
    parts = [bare_msg_text(model, s)]
    seen = set()

    def deps(x):
        for name in used_structs(model, x):
            if name in seen:
                continue
            seen.add(name)
            d = model.find(name)
            parts.append("=" * 80 + f"\nMSG: {PACKAGE}/{d.name}\n" + bare_msg_text(model, d))
            deps(d)

    deps(s)
    return "\n".join(p.rstrip("\n") for p in parts) + "\n"


def load_topics(path: str) -> list:
    with open(path, encoding="utf-8") as f:
        return json.load(f)["topics"]


def ros_topic_pattern(topic: dict) -> str:
    """rt/ name of a tandem topic; a keyed one has {key} where the key value goes."""
    name = topic["name"]
    if not topic["key"]:
        return "rt/" + name
    entity = topic["key"][0]
    if not entity.endswith("_id"):
        raise IdlError(f"topic {name}: key field {entity!r} does not end in _id")
    entity = entity[: -len("_id")]
    prefix, _, rest = name.partition("/")
    if rest.startswith(entity + "_"):
        rest = rest[len(entity) + 1:]
    extra = "".join(f"/{k[:-3] if k.endswith('_id') else k}_{{{k}}}" for k in topic["key"][1:])
    return f"rt/{prefix}/{entity}_{{{topic['key'][0]}}}{extra}/{rest}"


def struct_of(model, topic: dict) -> Struct:
    name = topic["type"].split("::")[-1]
    s = model.find(name)
    if not isinstance(s, Struct) or s.scoped != topic["type"]:
        raise IdlError(f"topic {topic['name']}: type {topic['type']} is not in the IDL")
    return s


def emit_package(model, topics, out_dir: str) -> None:
    structs = reachable(model)
    msg_files = []
    for s in structs:
        write_if_changed(os.path.join(out_dir, "msg", s.name + ".msg"),
                         f"# tandem_msgs/msg/{s.name}: generated from {os.path.basename(model.path)} "
                         "(idl/codegen/gen_ros2.py). Do not edit.\n" + msg_text(model, s))
        msg_files.append(f'  "msg/{s.name}.msg"')
    write_if_changed(os.path.join(out_dir, "CMakeLists.txt"), "\n".join([
        "# Generated by tandem (idl/codegen/gen_ros2.py) from the project's IDL. Do not edit.",
        "cmake_minimum_required(VERSION 3.8)",
        f"project({PACKAGE})",
        "find_package(ament_cmake REQUIRED)",
        "find_package(rosidl_default_generators REQUIRED)",
        "rosidl_generate_interfaces(${PROJECT_NAME}",
        *msg_files,
        ")",
        "ament_export_dependencies(rosidl_default_runtime)",
        "ament_package()",
        "",
    ]))
    write_if_changed(os.path.join(out_dir, "package.xml"), "\n".join([
        '<?xml version="1.0"?>',
        '<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>',
        '<package format="3">',
        f"  <name>{PACKAGE}</name>",
        "  <version>0.1.0</version>",
        "  <description>tandem's topic types (two rotorcraft carrying one cable-suspended payload), "
        "generated from the project's IDL; the tandem ros2_bridge publishes them.</description>",
        '  <maintainer email="tandem@example.org">tandem</maintainer>',
        "  <license>Apache-2.0</license>",
        "  <buildtool_depend>ament_cmake</buildtool_depend>",
        "  <buildtool_depend>rosidl_default_generators</buildtool_depend>",
        "  <exec_depend>rosidl_default_runtime</exec_depend>",
        "  <member_of_group>rosidl_interface_packages</member_of_group>",
        "  <export>",
        "    <build_type>ament_cmake</build_type>",
        "  </export>",
        "</package>",
        "",
    ]))


def emit_dds_idl(model) -> str:
    """The types as rmw sees them on DDS: module tandem_msgs::msg::dds_, struct X_, no keys."""
    out = [f"// Generated by idl/codegen/gen_ros2.py from {os.path.basename(model.path)}. Do not edit.",
           f"module {PACKAGE} {{ module msg {{ module dds_ {{"]
    for s in reachable(model):
        out.append(f"@final struct {s.name}_ {{")
        for f in s.fields:
            t = f.type.element if f.type.kind == "sequence" else f.type
            if t.kind == "primitive":
                base = t.name
            elif t.kind == "string":
                base = f"string<{t.bound}>" if t.bound else "string"
            elif t.kind == "enum":
                base = "int32"
            else:
                base = t.name + "_"
            if f.type.kind == "sequence":
                base = f"sequence<{base}, {f.type.bound}>" if f.type.bound else f"sequence<{base}>"
            arr = f"[{f.array}]" if f.array else ""
            out.append(f"  {base} {ros_field_name(f.name)}{arr};")
        out.append("};")
    out.append("}; }; };")
    return "\n".join(out) + "\n"


def c_string(text: str) -> str:
    return 'R"ROS2(' + text + ')ROS2"'


def emit_header(model, topics) -> str:
    out = [
        f"// Generated by idl/codegen/gen_ros2.py from {os.path.basename(model.path)} and topics.json. Do not edit.",
        "#pragma once",
        "#include <algorithm>",
        "#include <cstdint>",
        "#include <stdexcept>",
        "#include <string>",
        "#include <string_view>",
        "#include <utility>",
        "#include <vector>",
        "",
        "namespace tandem::ros2 {",
        "",
        "/// One tandem type as ROS 2 sees it.",
        "struct Ros2Type {",
        "  std::string_view tandem_type;  // tandem::msg::VehicleState (the payload's layout)",
        "  std::string_view msg_name;     // tandem_msgs/msg/VehicleState",
        "  std::string_view dds_name;     // tandem_msgs::msg::dds_::VehicleState_",
        "  std::string_view schema;       // ros2msg text: the definition, then its dependencies",
        "};",
        "",
        "inline constexpr Ros2Type kRos2Types[] = {",
    ]
    for s in reachable(model):
        out.append(f'    {{"{s.scoped}", "{PACKAGE}/msg/{s.name}", "{dds_type_name(s)}", {c_string(schema_text(model, s))}}},')
    out += [
        "};",
        "",
        "/// One tandem topic as ROS 2 sees it.",
        "struct Ros2Topic {",
        "  std::string_view tandem_topic;   // tandem/vehicle_state",
        "  std::string_view pattern;        // rt/tandem/vehicle_{vehicle_id}/state ({key field} = its value)",
        "  bool bridged_by_default;",
        "};",
        "",
        "inline constexpr Ros2Topic kRos2Topics[] = {",
    ]
    for t in topics:
        struct_of(model, t)
        dflt = "true" if t["name"] in DEFAULT_BRIDGED else "false"
        out.append(f'    {{"{t["name"]}", "{ros_topic_pattern(t)}", {dflt}}},')
    out += ["};", "", "/// What the bridge takes from ROS 2: the ROS 2 topic and the tandem topic it feeds.",
            "struct Ros2Inbound {", "  std::string_view ros2_topic;", "  std::string_view tandem_topic;", "};",
            "inline constexpr Ros2Inbound kRos2Inbound[] = {"]
    for r, t in INBOUND:
        out.append(f'    {{"{r}", "{t}"}},')
    out += ["};", "",
            "/// The ROS 2 view of a tandem type (by tandem_type, msg_name or dds_name); nullptr if none.",
            "inline const Ros2Type* find_ros2_type(std::string_view name) {",
            "  for (const auto& t : kRos2Types)",
            "    if (t.tandem_type == name || t.msg_name == name || t.dds_name == name) return &t;",
            "  return nullptr;",
            "}",
            "/// Whether `dds_name` is the ROS 2 DDS name of the tandem type `tandem_type`.",
            "inline bool is_foreign_name_of(std::string_view dds_name, std::string_view tandem_type) {",
            "  const Ros2Type* t = find_ros2_type(dds_name);",
            "  return t && t->dds_name == dds_name && t->tandem_type == tandem_type;",
            "}",
            "/// The ROS 2 view of a tandem topic; nullptr if none.",
            "inline const Ros2Topic* find_ros2_topic(std::string_view tandem_topic) {",
            "  for (const auto& t : kRos2Topics)",
            "    if (t.tandem_topic == tandem_topic) return &t;",
            "  return nullptr;",
            "}",
            "/// A ROS 2 topic name from its pattern (\"rt/tandem/vehicle_{vehicle_id}/state\") and a sample's",
            "/// key values by field name. Throws std::invalid_argument for a key the sample lacks.",
            "inline std::string ros2_topic_name(std::string_view pattern, const std::vector<std::pair<std::string, uint32_t>>& keys) {",
            "  std::string out;",
            "  std::size_t at = 0;",
            "  while (at < pattern.size()) {",
            "    const std::size_t open = pattern.find('{', at);",
            "    if (open == std::string_view::npos) {",
            "      out += pattern.substr(at);",
            "      break;",
            "    }",
            "    const std::size_t close = pattern.find('}', open);",
            "    if (close == std::string_view::npos) throw std::invalid_argument(\"ROS 2 topic pattern without '}': \" + std::string(pattern));",
            "    out += pattern.substr(at, open - at);",
            "    const std::string_view field = pattern.substr(open + 1, close - open - 1);",
            "    const auto it = std::find_if(keys.begin(), keys.end(), [&](const auto& k) { return k.first == field; });",
            "    if (it == keys.end())",
            "      throw std::invalid_argument(\"ROS 2 topic pattern \" + std::string(pattern) + \": no key field '\" + std::string(field) + \"'\");",
            "    out += std::to_string(it->second);",
            "    at = close + 1;",
            "  }",
            "  return out;",
            "}",
            "", "}  // namespace tandem::ros2", ""]
    return "\n".join(out)


def emit_mapping(model, topics) -> str:
    rows = ["| tandem topic | ROS 2 topic | ROS 2 type | default | QoS (ros2 / topic) |", "|---|---|---|---|---|"]
    for t in topics:
        s = struct_of(model, t)
        pat = "/" + ros_topic_pattern(t)[3:].replace("{", "<").replace("}", ">")
        dflt = "yes" if t["name"] in DEFAULT_BRIDGED else "no"
        rows.append(f"| `{t['name']}` | `{pat}` | `{PACKAGE}/msg/{s.name}` | {dflt} | "
                    f"reliable, volatile, keep last 10 / `{t['qos']['lockstep']}`, `{t['qos']['async']}` |")
    for r, tt in INBOUND:
        s = struct_of(model, next(t for t in topics if t["name"] == tt))
        rows.append(f"| `{tt}` (from ROS 2) | `/{r[3:]}` | `{PACKAGE}/msg/{s.name}` | in | reliable, volatile, keep last 10 |")
    return "\n".join(rows) + "\n"


def emit_cyclone_table(model, tandem_h: str, ros2_h: str) -> str:
    """Cyclone: the idlc descriptors of the ROS 2 DDS types, by name, each beside the tandem type
    whose C struct has the same layout (same member types in the same order), which is checked
    here at compile time, member by member: the backend converts with the tandem type's converters
    and hands Cyclone the struct under the ROS 2 descriptor."""
    out = [f"// Generated by idl/codegen/gen_ros2.py from {os.path.basename(model.path)}. Do not edit.",
           "#include <cstddef>", "", f'#include "{tandem_h}"', f'#include "{ros2_h}"',
           '#include "cyclonedds_types.hpp"', "", "namespace tandem::transport::cyclonedds {", ""]
    for s in reachable(model):
        a = s.c_name
        b = f"{PACKAGE}_msg_dds__{s.name}_"
        out.append(f"static_assert(sizeof({a}) == sizeof({b}) && alignof({a}) == alignof({b}));")
        for f in s.fields:
            out.append(f"static_assert(offsetof({a}, {f.name}) == offsetof({b}, {ros_field_name(f.name)}));")
    out += ["", "std::span<const ForeignCycloneType> foreign_cyclone_types() {",
            "  static const ForeignCycloneType types[] = {"]
    for s in reachable(model):
        out.append(f'      {{"{dds_type_name(s)}", "{s.scoped}", &{PACKAGE}_msg_dds__{s.name}__desc}},')
    out += ["  };", "  return types;", "}", "", "}  // namespace tandem::transport::cyclonedds", ""]
    return "\n".join(out)


def main(argv):
    try:
        if len(argv) == 5 and argv[1] == "package":
            emit_package(parse_file(argv[2]), load_topics(argv[3]), argv[4])
        elif len(argv) == 4 and argv[1] == "dds-idl":
            write_if_changed(argv[3], emit_dds_idl(parse_file(argv[2])))
        elif len(argv) == 5 and argv[1] == "header":
            write_if_changed(argv[4], emit_header(parse_file(argv[2]), load_topics(argv[3])))
        elif len(argv) == 6 and argv[1] == "cyclone-table":
            write_if_changed(argv[5], emit_cyclone_table(parse_file(argv[2]), argv[3], argv[4]))
        elif len(argv) == 4 and argv[1] == "mapping":
            sys.stdout.write(emit_mapping(parse_file(argv[2]), load_topics(argv[3])))
        else:
            sys.exit(__doc__)
    except IdlError as e:
        sys.exit(f"gen_ros2.py: {e}")


if __name__ == "__main__":
    main(sys.argv)
