// The ROS 2 definitions of tandem_msgs as a ROS 2 tool builds them: each .msg of the generated
// package read as it is, its dependencies appended in rosbag2's form ("MSG: pkg/Type"), parsed
// by @foxglove/rosmsg in ROS 2 mode. Shared by cdr_check.mjs and mcap_check.mjs.
import { parse } from "@foxglove/rosmsg";
import fs from "node:fs";
import path from "node:path";

export function definitionText(pkgDir, type) {
  const read = (t) => fs.readFileSync(path.join(pkgDir, "msg", `${t}.msg`), "utf8");
  const parts = [read(type)];
  const seen = new Set([type]);
  const deps = (text) => {
    for (const line of text.split("\n")) {
      const code = line.split("#")[0].trim();
      const m = /^([A-Z]\w*)(\[[^\]]*\])?\s+\w+$/.exec(code);
      if (m && !seen.has(m[1])) {
        seen.add(m[1]);
        const t = read(m[1]);
        parts.push("=".repeat(80) + `\nMSG: tandem_msgs/${m[1]}\n` + t);
        deps(t);
      }
    }
  };
  deps(parts[0]);
  return parts.join("\n");
}

export function definitions(pkgDir, type) {
  return parse(definitionText(pkgDir, type), { ros2: true });
}
