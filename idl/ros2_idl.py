#!/usr/bin/env python3
"""ROS 2's forms of idl/swarm.idl, generated so that they cannot drift from it.

  --idl FILE     the same types in ROS 2's DDS layout (module swarm_msgs::msg::dds_, types
                 Pose_, ...), which `swarm run --ros2` publishes under (docs/INTEROP.md, "ROS 2");
  --layout FILE  a C++ header of static_asserts that each ROS-layout C type idlc makes is
                 binary-identical to swarm's (size and every member's offset), so that the dds
                 layer writes and takes swarm's C samples through either descriptor;
  --msg DIR      one ROS .msg file per struct (ros2/swarm_msgs/msg/);
  --check PKG    exits 1 unless PKG (ros2/swarm_msgs) holds exactly the .msg files --msg would
                 write, each equal, and its CMakeLists.txt lists each (the test
                 ros2_swarm_msgs_match_idl).

ROS message rules it applies: enumerations become uint32 with the enumerators as constants
(ROS .msg has no enums; a 32-bit enum and a uint32 are the same 4 bytes in XCDR1); member
names that ROS's generators reserve are renamed (RENAMES); `_component` (an escaped IDL
keyword) is `component`; bounded sequences are `T[<=N]`. Keys stay @key in the ROS-layout IDL
(swarm's per-instance histories and instance states need them); a .msg file cannot say it.
"""
import argparse
import re
import sys

PRIMITIVES = {"double": "float64", "uint32": "uint32", "uint64": "uint64", "int32": "int32",
              "boolean": "bool", "string": "string"}
# Member names ROS 2's generated code cannot use (Python keywords: rosidl_generator_py).
RENAMES = {"from": "from_mode", "to": "to_mode"}
MSG_NAME = re.compile(r"^[a-z][a-z0-9_]*$")


class Member:
    def __init__(self, type_, name, key, comment, bound=None, seq=False):
        self.type, self.name, self.key, self.comment, self.bound, self.seq = type_, name, key, comment, bound, seq

    @property
    def c_name(self):  # the C member idlc generates (a leading underscore escapes a keyword)
        return self.name[1:] if self.name.startswith("_") else self.name

    @property
    def ros_name(self):
        return RENAMES.get(self.c_name, self.c_name)


def parse(text):
    consts, enums, structs, order = {}, {}, {}, []
    comment_of = lambda line: line.split("//", 1)[1].strip() if "//" in line else ""
    lines = text.splitlines()
    i = 0
    while i < len(lines):
        raw = lines[i]
        code = raw.split("//", 1)[0].strip()
        i += 1
        if m := re.match(r"const\s+(\w+)\s+(\w+)\s*=\s*(\d+)\s*;", code):
            consts[m.group(2)] = int(m.group(3))
        elif m := re.match(r"enum\s+(\w+)\s*\{", code):
            names = []
            while "};" not in lines[i]:
                c = lines[i].split("//", 1)[0].strip().rstrip(",").strip()
                if c:
                    names.append(c)
                i += 1
            i += 1
            enums[m.group(1)] = names
        elif m := re.match(r"struct\s+(\w+)\s*\{", code):
            name, members = m.group(1), []
            while lines[i].strip() != "};":
                line = lines[i]
                c = line.split("//", 1)[0].strip()
                i += 1
                if not c:
                    continue
                key = c.startswith("@key")
                c = c.removeprefix("@key").strip()
                if s := re.match(r"sequence<\s*(\w+)\s*,\s*(\w+)\s*>\s+(\w+)\s*;$", c):
                    bound = consts[s.group(2)] if s.group(2) in consts else int(s.group(2))
                    members.append(Member(s.group(1), s.group(3), key, comment_of(line), bound, True))
                elif s := re.match(r"(\w+)\s+(\w+)\s*;$", c):
                    members.append(Member(s.group(1), s.group(2), key, comment_of(line)))
                else:
                    sys.exit(f"ros2_idl.py: cannot read member '{c}' of struct {name}")
            i += 1
            structs[name] = members
            order.append(name)
    for name in order:
        for m in structs[name]:
            if m.type not in PRIMITIVES and m.type not in enums and m.type not in structs:
                sys.exit(f"ros2_idl.py: {name}.{m.name}: unknown type {m.type}")
            if not MSG_NAME.match(m.ros_name) or "__" in m.ros_name or m.ros_name.endswith("_"):
                sys.exit(f"ros2_idl.py: {name}.{m.name}: '{m.ros_name}' is not a ROS field name")
    return consts, enums, structs, order


def idl_type(m, enums):
    if m.type in enums:
        t = "uint32"
    elif m.type in PRIMITIVES:
        t = m.type
    else:
        t = f"swarm_msgs::msg::dds_::{m.type}_"
    return f"sequence<{t}, {m.bound}>" if m.seq else t


def enums_used(members, enums):
    seen = []
    for m in members:
        if m.type in enums and m.type not in seen:
            seen.append(m.type)
    return seen


def write_idl(path, consts, enums, structs, order):
    out = ["// Generated from idl/swarm.idl by idl/ros2_idl.py: do not edit.",
           "// swarm's types in ROS 2's DDS layout (what rosidl generates for ros2/swarm_msgs),",
           "// binary-identical to swarm.idl's (static_asserts in swarm_ros2_layout.hpp).",
           "module swarm_msgs {", "module msg {"]
    for k, v in consts.items():
        out.append(f"const uint32 {k} = {v};")
    out.append("module dds_ {")
    for name in order:
        members = structs[name]
        used = enums_used(members, enums)
        if used:
            out.append(f"module {name}_Constants {{")
            for e in used:
                for n, enumerator in enumerate(enums[e]):
                    out.append(f"  const uint32 {enumerator} = {n};")
            out.append("};")
        out.append(f"struct {name}_ {{")
        for m in members:
            out.append(f"  {'@key ' if m.key else ''}{idl_type(m, enums)} {m.ros_name};")
        out.append("};")
    out += ["};  // module dds_", "};  // module msg", "};  // module swarm_msgs", ""]
    open(path, "w").write("\n".join(out))


def write_layout(path, structs, order):
    out = ["// Generated from idl/swarm.idl by idl/ros2_idl.py: do not edit.",
           "// Every ROS-layout type is binary-identical to swarm's, member by member.",
           "#pragma once", "#include <cstddef>", ""]
    for name in order:
        a, b = f"swarm_msg_{name}", f"swarm_msgs_msg_dds__{name}_"
        out.append(f'static_assert(sizeof({a}) == sizeof({b}) && alignof({a}) == alignof({b}), "{name}: size");')
        for m in structs[name]:
            out.append(f'static_assert(offsetof({a}, {m.c_name}) == offsetof({b}, {m.ros_name}) && '
                       f'sizeof({a}::{m.c_name}) == sizeof({b}::{m.ros_name}), "{name}.{m.c_name}");')
    out.append("")
    open(path, "w").write("\n".join(out))


def msg_type(m, enums):
    t = "uint32" if m.type in enums else PRIMITIVES.get(m.type, m.type)
    return f"{t}[<={m.bound}]" if m.seq else t


def msg_texts(enums, structs, order):
    texts = {}
    for name in order:
        members = structs[name]
        out = ["# Generated from idl/swarm.idl by idl/ros2_idl.py: do not edit (the test",
               "# ros2_swarm_msgs_match_idl fails when this file differs from the IDL)."]
        keys = [m.ros_name for m in members if m.key]
        if keys:
            out.append(f"# DDS key: {', '.join(keys)} (swarm's topics are keyed; a .msg cannot say so)")
        for e in enums_used(members, enums):
            out.append(f"# {e} (an IDL enum in swarm.idl)")
            for n, enumerator in enumerate(enums[e]):
                out.append(f"uint32 {enumerator}={n}")
        if enums_used(members, enums):
            out.append("")
        for m in members:
            line = f"{msg_type(m, enums)} {m.ros_name}"
            out.append(f"{line}  # {m.comment}" if m.comment else line)
        texts[f"{name}.msg"] = "\n".join(out) + "\n"
    return texts


def write_msgs(directory, enums, structs, order):
    for file, text in msg_texts(enums, structs, order).items():
        open(f"{directory}/{file}", "w").write(text)


def check_package(package, enums, structs, order):
    import os
    want = msg_texts(enums, structs, order)
    have = {f for f in os.listdir(f"{package}/msg") if f.endswith(".msg")}
    cmake = open(f"{package}/CMakeLists.txt").read()
    errors = [f"{package}/msg/{f}: no struct of the IDL is named so" for f in sorted(have - set(want))]
    for f, text in want.items():
        if f not in have:
            errors.append(f"{package}/msg/{f}: missing")
        elif open(f"{package}/msg/{f}").read() != text:
            errors.append(f"{package}/msg/{f}: differs from the IDL")
        if f'"msg/{f}"' not in cmake:
            errors.append(f"{package}/CMakeLists.txt: does not list msg/{f}")
    for e in errors:
        print(e)
    if errors:
        print("regenerate: cmake --build --preset release --target swarm_msgs_update (and list new files)")
        sys.exit(1)
    print(f"{package}: {len(want)} msg files equal to the IDL's")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("idl_in")
    ap.add_argument("--idl")
    ap.add_argument("--layout")
    ap.add_argument("--msg")
    ap.add_argument("--check")
    a = ap.parse_args()
    consts, enums, structs, order = parse(open(a.idl_in).read())
    if not order:
        sys.exit(f"ros2_idl.py: no struct in {a.idl_in}")
    if a.idl:
        write_idl(a.idl, consts, enums, structs, order)
    if a.layout:
        write_layout(a.layout, structs, order)
    if a.msg:
        write_msgs(a.msg, enums, structs, order)
    if a.check:
        check_package(a.check, enums, structs, order)


if __name__ == "__main__":
    main()
