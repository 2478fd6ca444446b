#!/usr/bin/env python3
"""scripts/check-layers: the real tree passes; a copy of it with planted violations fails, and
every violation is named with its file, line and rule.

  check_layers_test.py REPOSITORY
"""

import os
import shutil
import subprocess
import sys
import tempfile

SOURCE_SUFFIXES = (".h", ".hpp", ".cpp", ".cc", ".in")

# (file to create, its text, the rule check-layers must name)
PLANTED = [
    ("graph/planted_scene_use.h", '#pragma once\n#include "scene/mesh.h"\n', "graph"),
    ("scene/planted_graph_use.cpp", '#include "../graph/packet.h"\n', "scene-below-index"),
    ("scene/planted_index_use.cpp", '#include "scene/index/scene_index.h"\n', "scene-below-index"),
    ("scene/index/planted_node_use.cpp", '#include "nodes/common/labeling.h"\n', "scene"),
    ("nodes/ray_refine/planted_bake_use.cpp", '#include "nodes/bake/bake_tile.h"\n', "node-folder"),
    ("nodes/common/planted_eval_use.h", '#pragma once\n#include "eval/compare.h"\n', "nodes-common"),
    ("eval/planted_node_use.cpp", '// a comment line first\n#include <nodes/bake/bake_tile.h>\n', "eval"),
    ("distributed/planted_node_use.cpp", '#include "nodes/common/run_inputs.h"\n', "distributed"),
    ("bench/planted_app_use.cpp", '#include "apps/utexgen/commands.h"\n', "no-apps"),
    ("nodes/bake/planted_testing_use.cpp", '#include "nodes/vertex_adjust/testing/colour_test_scene.h"\n',
     "testing-helpers"),
]


def copy_sources(repo, into):
    for dirpath, dirnames, filenames in os.walk(repo):
        rel = os.path.relpath(dirpath, repo)
        dirnames[:] = [d for d in dirnames if not d.startswith(".") and not (rel == "." and (d.startswith("build") or d == "data"))]
        for name in filenames:
            if name.endswith(SOURCE_SUFFIXES):
                os.makedirs(os.path.join(into, rel), exist_ok=True)
                shutil.copy(os.path.join(dirpath, name), os.path.join(into, rel, name))


def run(script, root):
    return subprocess.run([sys.executable, script, "--root", root], capture_output=True, text=True)


def main():
    repo = os.path.abspath(sys.argv[1])
    script = os.path.join(repo, "scripts", "check-layers")
    failures = []

    real = run(script, repo)
    if real.returncode != 0:
        failures.append("the repository itself does not pass:\n" + real.stdout + real.stderr)

    with tempfile.TemporaryDirectory() as tmp:
        copy_sources(repo, tmp)
        clean = run(script, tmp)
        if clean.returncode != 0:
            failures.append("the unchanged copy does not pass:\n" + clean.stdout + clean.stderr)
        for path, text, _ in PLANTED:
            with open(os.path.join(tmp, path), "w") as f:
                f.write(text)
        planted = run(script, tmp)
        if planted.returncode != 1:
            failures.append(f"exit status {planted.returncode} with planted violations, expected 1")
        lines = planted.stdout.splitlines()
        for path, text, rule in PLANTED:
            line_number = next(i for i, l in enumerate(text.splitlines(), 1) if "#include" in l)
            wanted = f"{path}:{line_number}: "
            if not any(l.startswith(wanted) and f": {rule}: " in l for l in lines):
                failures.append(f"no report of {wanted}... naming rule '{rule}' in:\n" + planted.stdout)
        if len(lines) != len(PLANTED):
            failures.append(f"{len(lines)} reports for {len(PLANTED)} planted violations:\n" + planted.stdout)

    for f in failures:
        print("FAIL:", f)
    print("check-layers test:", "failed" if failures else "passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
