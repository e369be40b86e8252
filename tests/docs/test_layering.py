#!/usr/bin/env python3
"""The layers hold: no #include points up a layer, or across to a library the including one does not
link. The linker checks only what is compiled and linked; this checks every include of every source
and header, header-only code included (engine/sim/step.h, engine/random/counter_rng.h, ...).

A folder is a library: each CMakeLists.txt under engine/ metrics/ methods/ harness/ reports/ python/
that declares a library (atlas_library, add_library, add_executable, nanobind_add_module) makes its folder that library, and
its target_link_libraries name what it links. A file may include
  * the headers of its own library;
  * those of a library its library links (PUBLIC or PRIVATE), and those that library links PUBLIC,
    and so on down;
and never a header of a higher layer: engine < metrics < methods < harness < python (the Python
extension, over harness/run and reports); reports sits above the engine and links neither
metrics, methods nor harness.

Usage: test_layering.py ROOT   (exit 1 with a line per bad include; first it checks itself on a
small tree with an upward include, which it must refuse)
"""
import os
import re
import sys
import tempfile

LAYERS = {"engine": 0, "metrics": 1, "methods": 2, "reports": 2, "harness": 3, "python": 4}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
DECLARE = re.compile(r"\b(?:atlas_library|add_library|add_executable|nanobind_add_module)\(\s*([A-Za-z0-9_\-]+)")
LINKS = re.compile(r"\btarget_link_libraries\(\s*([A-Za-z0-9_\-]+)([^)]*)\)", re.S)
# Headers written into the build tree, by the folder that owns them.
GENERATED = {"harness/run/version.h": "harness/run", "reports/store_schemas.h": "reports"}


def read_libraries(root):
    """folder -> library name, and library -> {"PUBLIC": set, "PRIVATE": set} of atlas targets."""
    folder_of_lib, lib_of_folder, links = {}, {}, {}
    for top in LAYERS:
        for here, _, files in os.walk(os.path.join(root, top)):
            if "CMakeLists.txt" not in files:
                continue
            text = re.sub(r"#.*", "", open(os.path.join(here, "CMakeLists.txt")).read())
            folder = os.path.relpath(here, root)
            for name in DECLARE.findall(text):
                if not name.startswith(("atlas_", "atlas-")):
                    continue
                folder_of_lib[name] = folder
                lib_of_folder.setdefault(folder, name)  # the folder's first library is its library
            for name, rest in LINKS.findall(text):
                scope = "PUBLIC"
                entry = links.setdefault(name, {"PUBLIC": set(), "PRIVATE": set()})
                for word in rest.split():
                    if word in ("PUBLIC", "PRIVATE", "INTERFACE"):
                        scope = "PRIVATE" if word == "PRIVATE" else "PUBLIC"
                    elif word.startswith(("atlas_", "atlas-")):
                        entry[scope].add(word)
    return folder_of_lib, lib_of_folder, links


def allowed(lib, links):
    """The libraries whose headers `lib`'s files may include."""
    def public_closure(name, seen):
        if name in seen:
            return
        seen.add(name)
        for dep in links.get(name, {}).get("PUBLIC", ()):
            public_closure(dep, seen)
    out = {lib}
    direct = links.get(lib, {"PUBLIC": set(), "PRIVATE": set()})
    for dep in direct["PUBLIC"] | direct["PRIVATE"]:
        public_closure(dep, out)
    return out


def owner(path, lib_of_folder):
    """The folder (a library's) that holds `path` (relative to the root): the deepest that is one."""
    folder = os.path.dirname(path)
    while folder and folder not in lib_of_folder:
        folder = os.path.dirname(folder)
    return folder or None


def check(root):
    """One line per include that breaks the layering."""
    folder_of_lib, lib_of_folder, links = read_libraries(root)
    problems = []
    for top in LAYERS:
        for here, _, files in os.walk(os.path.join(root, top)):
            for f in sorted(files):
                if not f.endswith((".h", ".cpp", ".hpp", ".cc")):
                    continue
                rel = os.path.relpath(os.path.join(here, f), root)
                src_folder = owner(rel, lib_of_folder)
                if src_folder is None:
                    problems.append(f"{rel}: lies in no library's folder (add it to a CMakeLists.txt)")
                    continue
                lib = lib_of_folder[src_folder]
                ok = allowed(lib, links)
                text = open(os.path.join(root, rel), encoding="utf-8").read()
                for m in INCLUDE.finditer(text):
                    inc = m.group(1)
                    top_inc = inc.split("/")[0]
                    if top_inc not in LAYERS:
                        continue
                    line = text.count("\n", 0, m.start()) + 1
                    inc_folder = GENERATED.get(inc) or owner(inc, lib_of_folder)
                    if inc_folder is None:
                        problems.append(f"{rel}:{line}: includes {inc}, which is in no library's folder")
                        continue
                    target = lib_of_folder[inc_folder]
                    if LAYERS[top_inc] > LAYERS[rel.split("/")[0]]:
                        problems.append(f"{rel}:{line}: includes {inc}: {top_inc}/ is a layer above {rel.split('/')[0]}/")
                    elif target not in ok:
                        problems.append(f"{rel}:{line}: includes {inc} of {target} ({inc_folder}/), which {lib} "
                                        f"({src_folder}/) does not link")
    return problems


def self_test():
    """The checker on a tree with one upward and one unlinked include must name both."""
    with tempfile.TemporaryDirectory() as tmp:
        def write(path, text):
            os.makedirs(os.path.dirname(os.path.join(tmp, path)), exist_ok=True)
            open(os.path.join(tmp, path), "w").write(text)
        write("engine/mesh/CMakeLists.txt", "atlas_library(atlas_mesh mesh.cpp)\n")
        write("engine/query/CMakeLists.txt", "atlas_library(atlas_query q.cpp)\n")
        write("metrics/CMakeLists.txt", "atlas_library(atlas_metrics trd.cpp)\ntarget_link_libraries(atlas_metrics PUBLIC atlas_mesh)\n")
        write("engine/mesh/mesh.cpp", '#include "metrics/trd.h"\n#include "engine/query/q.h"\n')
        write("engine/query/q.h", "")
        write("metrics/trd.h", '#include "engine/mesh/mesh.h"\n')
        write("engine/mesh/mesh.h", "")
        found = check(tmp)
        return (len(found) == 2 and "a layer above" in found[0] and "does not link" in found[1]), found


def main():
    root = sys.argv[1]
    ok, found = self_test()
    if not ok:
        print("FAIL the checker does not refuse an upward include and an unlinked one:", found)
        return 1
    problems = check(root)
    for p in problems:
        print("FAIL " + p)
    if not problems:
        _, lib_of_folder, _ = read_libraries(root)
        print(f"layering holds: {len(lib_of_folder)} library folders, every include within its links")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
