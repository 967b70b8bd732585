#!/usr/bin/env python3
"""The TEXMESH_adaptive_streaming conformance suite (cases.json beside this file).

Makes the valid bundles by converting a generated scan with each option set and checks that `validate --deep`
accepts every one; then for every case copies its bundle, applies the edits, and checks that `validate`
exits as expected and reports the case's rule, JSON pointer and message. With --khronos it checks the
valid bundles an earlier run left in OUT with the Khronos glTF-Validator instead (0 errors, 0 warnings),
so both consumers judge the same bundles, made once.

Usage: run_conformance.py CLI MAKE_TEST_SCAN OUT [--khronos]
"""
import json
import os
import shutil
import struct
import subprocess
import sys

here = os.path.dirname(os.path.abspath(__file__))
cli, make_scan, out = sys.argv[1:4]
khronos = "--khronos" in sys.argv[4:]
E = "/extensions/TEXMESH_adaptive_streaming"
with open(os.path.join(here, "cases.json")) as f:
    suite = json.load(f)
failures = 0


def expect(ok, what):
    global failures
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    failures += not ok


def run(cmd, timeout=300):
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stdout, p.stderr


def resolve(pointer):
    return pointer.replace("E/", E + "/", 1) if pointer.startswith("E/") or pointer == "E" else pointer


def walk(doc, pointer):
    """(parent, key) of a JSON pointer in doc."""
    parts = [p.replace("~1", "/").replace("~0", "~") for p in resolve(pointer).split("/")[1:]]
    node = doc
    for p in parts[:-1]:
        node = node[int(p)] if isinstance(node, list) else node[p]
    last = parts[-1]
    return node, (int(last) if isinstance(node, list) else last)


def core_file(bundle):
    return next(os.path.join(bundle, f) for f in sorted(os.listdir(bundle)) if f.endswith((".gltf", ".glb")))


def patch_binary(doc, bundle, edit):
    """Writes one element of the buffer data an accessor or a buffer view reference points at."""
    parent, key = walk(doc, edit["patch"])
    index = parent[key]
    size = struct.calcsize(edit["format"])
    is_accessor = edit["patch"].endswith("indices") or "/attributes/" in edit["patch"] or "/vertices/" in edit["patch"]
    offset = 0
    if is_accessor:
        acc = doc["accessors"][index]
        offset, index = acc.get("byteOffset", 0), acc["bufferView"]
    view = doc["bufferViews"][index]
    offset += view.get("byteOffset", 0) + edit["element"] * view.get("byteStride", size)
    path = os.path.join(bundle, doc["buffers"][view["buffer"]]["uri"])
    with open(path, "r+b") as f:
        f.seek(offset)
        f.write(struct.pack(edit["format"], edit["value"]))


def apply(bundle, edits):
    core = core_file(bundle)
    doc = None
    if any(k in e for e in edits for k in ("set", "remove", "copy", "add", "patch")):
        with open(core) as f:
            doc = json.load(f)
    for e in edits:
        if "set" in e:
            parent, key = walk(doc, e["set"])
            parent[key] = e["value"]
        elif "remove" in e:
            parent, key = walk(doc, e["remove"])
            del parent[key]
        elif "copy" in e:
            src, skey = walk(doc, e["copy"])
            dst, dkey = walk(doc, e["to"])
            dst[dkey] = src[skey]
        elif "add" in e:
            parent, key = walk(doc, e["add"])
            parent[key] += e["value"]
        elif "patch" in e:
            patch_binary(doc, bundle, e)
        elif "truncate" in e:
            with open(os.path.join(bundle, e["truncate"]), "r+b") as f:
                f.truncate(e["bytes"])
        elif "overwrite" in e:
            with open(os.path.join(bundle, e["overwrite"]), "r+b") as f:
                f.seek(e["offset"])
                f.write(bytes.fromhex(e["hex"]))
        elif "append" in e:
            with open(os.path.join(bundle, e["append"]), "ab") as f:
                f.write(bytes.fromhex(e["hex"]))
        elif "duplicate" in e:
            shutil.copyfile(os.path.join(bundle, e["duplicate"]), os.path.join(bundle, e["over"]))
        elif "delete" in e:
            os.remove(os.path.join(bundle, e["delete"]))
        elif "replace" in e:
            with open(os.path.join(bundle, e["replace"]), "w") as f:
                f.write(e["text"] * e.get("times", 1))
        else:
            raise ValueError(f"unknown edit {e}")
    if doc is not None:
        with open(core, "w") as f:
            json.dump(doc, f)


if khronos:
    valid = os.path.join(out, "valid")
    names = sorted(os.listdir(valid)) if os.path.isdir(valid) else []
    expect(sorted(suite["bundles"]) == names, f"the valid bundles of a conformance run are in {valid} ({len(names)} of {len(suite['bundles'])})")
    files = [core_file(os.path.join(valid, n)) for n in names]
    code, stdout, stderr = run(["node", os.path.join(here, "..", "js", "validate.mjs"), *files])
    print("\n".join(line for line in stdout.splitlines() if not line.startswith("  [info]")))
    expect(code == 0 and files, f"Khronos glTF-Validator: 0 errors, 0 warnings on the {len(files)} valid bundles")
    print(f"{failures} check(s) failed" if failures else "all valid bundles pass the Khronos glTF-Validator")
    sys.exit(1 if failures else 0)

shutil.rmtree(out, ignore_errors=True)
os.makedirs(out)
scans = {}
bundles = {}
for name, options in suite["bundles"].items():
    texture = options[options.index("--texture") + 1]
    convert_options = [o for i, o in enumerate(options) if o != "--texture" and (i == 0 or options[i - 1] != "--texture")]
    if texture not in scans:
        scans[texture] = os.path.join(out, f"scan-{texture}")
        code, _, err = run([make_scan, "-o", scans[texture], "--name", "vase", "--triangles", "3000", "--texture", texture])
        expect(code == 0, f"generated scan with a {texture}^2 texture ({err.strip()})")
    bundles[name] = os.path.join(out, "valid", name)
    code, _, err = run([cli, "-q", "convert", os.path.join(scans[texture], "vase.obj"), "-o", bundles[name], *convert_options])
    if not expect(code == 0, f"bundle '{name}' converted ({' '.join(options)}) {err.strip()}"):
        continue
    code, stdout, _ = run([cli, "validate", core_file(bundles[name]), "--deep", "--json"])
    report = json.loads(stdout) if stdout.strip() else {}
    expect(code == 0 and report.get("valid") and report.get("tilesDecoded", 0) > 0,
           f"bundle '{name}' is valid with --deep ({report.get('filesChecked')} files, {report.get('tilesDecoded')} tiles decoded; {report.get('violations', [])[:2]})")

covered = set()
for i, case in enumerate(suite["cases"]):
    bundle = os.path.join(out, "cases", f"{i:02d}")
    shutil.copytree(bundles[case["bundle"]], bundle)
    apply(bundle, case["edits"])
    code, stdout, stderr = run([cli, "validate", core_file(bundle), "--json"] + (["--deep"] if case.get("deep") else []), timeout=120)
    want_exit = case.get("exit", 1)
    label = f"case {i:02d} '{case['name']}'"
    if want_exit == 2:
        lines = stderr.strip().splitlines()
        expect(code == 2 and len(lines) == 1 and case["message"] in lines[0], f"{label}: exit 2, one line with '{case['message']}' ({code}: {lines[:2]})")
        continue
    violations = json.loads(stdout)["violations"] if code in (0, 1) and stdout.strip() else []
    pointer = resolve(case["pointer"])
    hit = [v for v in violations if v["rule"] == case["rule"] and v["pointer"] == pointer and case["message"] in v["message"]]
    others = sorted({v["rule"] for v in violations} - {case["rule"]})
    expect(code == 1 and hit and not others,
           f"{label}: rule {case['rule']} at {pointer or '(document)'}: '{case['message']}'" +
           ("" if hit and not others else f" -- got exit {code}: {violations[:3]} {stderr.strip()[:200]}"))
    if hit and not others:
        covered.add(case["rule"])

missing = sorted(set(range(1, 13)) - {6} - covered)
expect(not missing, f"every rule but 6 has a passing case that breaks it alone (missing: {missing})")
print(f"{failures} check(s) failed" if failures else f"all {len(suite['cases'])} cases passed")
sys.exit(1 if failures else 0)
