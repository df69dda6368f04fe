#!/usr/bin/env python3
"""Fuzzing harness for the `brakefe` binary.

Generates mutated case files from the shipped seed cases (every case `*.toml` under
`cases/seeds/<family>/`, read by directory, and every case a study file `*.study.toml`
there generates, written out by `brakefe study FILE --write DIR`), runs each with the real binary under an
address-space cap (`prlimit --as`) and a wall-time cap, and classifies the outcome:

  error      exit 2, one `error:` message naming the case file and a `key`, nothing left
             in the output directory                                    (fine)
  ok         exit 0, every output file complete and finite              (fine)
  panic      exit 101 or "panicked" on stderr                           (defect)
  killed     killed by a signal, "memory allocation … failed" (OOM)     (defect)
  timeout    past the wall-time cap                                     (defect)
  nonfinite  exit 0 with NaN/inf in an output file                      (defect)
  incomplete exit 0 with a missing, truncated or unreadable output file (defect)
  leftover   a staging directory or a result left behind on an error    (defect)
  unclear    exit 2 with a message naming no key (an analysis or write failure:
             some input was not validated); syntax and read errors name the
             file and position                                          (defect)
  other      any other exit code                                        (defect)

Any defect fails the run (exit 1); each offending case file is kept under `--keep`
for reproduction (`brakefe run KEPT.toml`). Standard library only (plus numpy when
present, to check VTU arrays faster).

    python3 validation/fuzz/fuzz.py [--cases 2000] [--seed N] [--jobs 2]
                                    [--binary target/debug/brakefe] [--keep DIR]

The random seed is printed first; `BRAKEFE_FUZZ_SEED` or `--seed` repeat a run, and
`--show K` prints case K of that run. Seeds are reduced before mutation (fewer steps,
one sector layer, a coarser sector mesh, a sector element budget of 20 000) so that the
accepted mutations stay cheap; each case runs with `--max-seconds 5` (the run-time
estimate's limit), so an accepted case that passes the 60 s wall cap is a defect of the
estimate, not a legitimately long run.
"""

import argparse
import copy
import json
import math
import os
import random
import re
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import threading
import time
import tomllib
import xml.etree.ElementTree as ET
import zlib
from concurrent.futures import ThreadPoolExecutor

try:
    import numpy as np
except ImportError:  # the check falls back to struct
    np = None

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DEFECTS = ["panic", "killed", "timeout", "nonfinite", "incomplete", "leftover", "unclear", "other"]

# ---------------------------------------------------------------- TOML writer


def toml_str(s):
    out = ['"']
    for c in s:
        o = ord(c)
        if c == '"':
            out.append('\\"')
        elif c == "\\":
            out.append("\\\\")
        elif o < 0x20 or o == 0x7F:
            out.append("\\u%04x" % o)
        elif 0xD800 <= o <= 0xDFFF:
            out.append("?")
        else:
            out.append(c)
    out.append('"')
    return "".join(out)


def toml_key(k):
    return k if re.fullmatch(r"[A-Za-z0-9_-]+", k) else toml_str(k)


def toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        r = repr(v)
        return r if any(c in r for c in ".en") else r + ".0"
    if isinstance(v, str):
        return toml_str(v)
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{toml_key(k)} = {toml_value(x)}" for k, x in v.items()) + " }"
    raise TypeError(type(v))


def to_toml(doc):
    """Top-level scalars and arrays first, then one `[table]` section per table (nested
    tables inline), so that line-level mutations hit single keys."""
    lines, sections = [], []
    for k, v in doc.items():
        if isinstance(v, dict):
            sections.append((k, v))
        else:
            lines.append(f"{toml_key(k)} = {toml_value(v)}")
    for k, t in sections:
        lines.append("")
        lines.append(f"[{toml_key(k)}]")
        for kk, v in t.items():
            lines.append(f"{toml_key(kk)} = {toml_value(v)}")
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------- seeds


def study_cases(binary, study, work, fam):
    """The case files a study generates, written by the binary into a fresh directory
    named after the family (the summary groups cases by their directory's name)."""
    d = os.path.join(work, "studies", os.path.basename(study), fam)
    os.makedirs(d)
    r = subprocess.run([binary, "study", study, "--write", d], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"fuzz: `brakefe study {study} --write` failed: {r.stderr.strip()}")
    return [os.path.join(d, f) for f in sorted(os.listdir(d)) if f.endswith(".toml")]


def load_seeds(seed_dir, binary, work):
    """{family: [(path, table)]}: every parseable case `*.toml` under each sub-directory,
    and the cases of every study file there."""
    families = {}
    for fam in sorted(os.listdir(seed_dir)):
        d = os.path.join(seed_dir, fam)
        if not os.path.isdir(d):
            continue
        for root, _, files in os.walk(d):
            paths = []
            for f in sorted(files):
                if f.endswith(".study.toml"):
                    paths.extend(study_cases(binary, os.path.join(root, f), work, fam))
                elif f.endswith(".toml"):
                    paths.append(os.path.join(root, f))
            for p in paths:
                try:
                    with open(p, "rb") as fh:
                        t = tomllib.load(fh)
                except (OSError, tomllib.TOMLDecodeError):
                    continue
                if isinstance(t.get("model"), str):
                    families.setdefault(fam, []).append((p, t))
    return families


def reduce_seed(t):
    """A cheaper variant of a seed case of the same structure."""
    t = copy.deepcopy(t)
    model = t.get("model")
    if model in ("strip2d", "sector3d"):
        tm = t.setdefault("time", {})
        steps = min(int(tm.get("steps", 200)), 40 if model == "strip2d" else 16)
        tm["steps"] = steps
        tm["output_every"] = max(1, steps // 4)
    if model == "sector3d":
        m = t.setdefault("mesh", {})
        m["layers"] = 1
        # the mesher's own budget then refuses a mutated size within its estimate, before
        # a point is placed (a seed of 1 layer has ~3 000 bricks)
        m["max_elements"] = min(int(m.get("max_elements", 200000)), 20000)
        cmp = t.setdefault("compare", {})
        cmp.setdefault("radial_elements", 20)
    return t


def coarse_sector(t):
    """A coarser sector mesh (tried first; kept only when the unmutated case runs)."""
    t = copy.deepcopy(t)
    m = t.setdefault("mesh", {})
    m["size"] = max(float(m.get("size", 0.004)), 0.008)
    return t


# ---------------------------------------------------------------- mutations

EXTREMES = [0, -1, 0.0, -0.0, -1.0, 1e-308, -1e-308, 5e-324, 1e308, -1e308, 1.7976931348623157e308,
            float("nan"), float("inf"), float("-inf"), 2**63 - 1, -(2**63), 10**18, 1e7, 1e9, 1e-9,
            1e-6, 1e6, 3, 1, 2]
GARBAGE = ["", " ", "x", "nan", "inf", "-1", "1e308", "../../etc/passwd", "a/b", ".", "..",
           "summary.csv", "é\u00e9\u4e2d\u6587", "\u202e\u0000\u0007", "x" * 300, "auto", "stop",
           "peak", "all", "rear_wheel", "wheel", "ALL", "UX", "cast_iron", "pad", "strip2d",
           "sector3d", "frame2d", "bounce_pitch", "🔥" * 10, "\\", "'", '"', "${HOME}", "%s%n"]


def leaves(obj, path=()):
    """Every (path, value) inside obj, containers included (path () is the document)."""
    yield path, obj
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield from leaves(v, path + (k,))
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            yield from leaves(v, path + (i,))


def get_parent(doc, path):
    o = doc
    for p in path[:-1]:
        o = o[p]
    return o


def set_at(doc, path, value):
    get_parent(doc, path)[path[-1]] = value


def random_value(rng):
    kind = rng.randrange(7)
    if kind == 0:
        return rng.choice(EXTREMES)
    if kind == 1:
        return rng.choice(GARBAGE)
    if kind == 2:
        return rng.choice([True, False])
    if kind == 3:
        return rng.choice([[], [1, 2], [0.1, "x"], [{}], [[1.0]], [{"r": 0.1}]])
    if kind == 4:
        return rng.choice([{}, {"x": 1}, {"r": 0.05, "x": 0.0}])
    if kind == 5:
        return rng.uniform(-1, 1) * 10 ** rng.uniform(-12, 12)
    return rng.randint(-10, 10**6)


def m_delete(doc, rng):
    paths = [p for p, _ in leaves(doc) if p]
    if paths:
        p = rng.choice(paths)
        par = get_parent(doc, p)
        del par[p[-1]]
    return "delete"


def m_duplicate_in_array(doc, rng):
    arrs = [(p, v) for p, v in leaves(doc) if isinstance(v, list) and v]
    if arrs:
        p, v = rng.choice(arrs)
        i = rng.randrange(len(v))
        for _ in range(rng.choice([1, 1, 2, 50])):
            v.insert(i, copy.deepcopy(v[i]))
    return "duplicate-element"


def m_wrong_value(doc, rng):
    paths = [p for p, _ in leaves(doc) if p]
    if paths:
        set_at(doc, rng.choice(paths), random_value(rng))
    return "value"


def m_scale_number(doc, rng):
    nums = [p for p, v in leaves(doc) if p and isinstance(v, (int, float)) and not isinstance(v, bool)]
    if nums:
        p = rng.choice(nums)
        v = get_parent(doc, p)[p[-1]]
        f = rng.choice([-1, 0, 1e-300, 1e-9, 1e-3, 0.5, 2, 10, 1e3, 1e9, 1e300])
        nv = v * f
        if isinstance(v, int) and abs(nv) < 2**63:
            nv = int(nv)
        set_at(doc, p, nv)
    return "scale"


def m_unknown_key(doc, rng):
    tables = [(p, v) for p, v in leaves(doc) if isinstance(v, dict)]
    p, t = rng.choice(tables)
    t[rng.choice(["extra", "typo_key", "radius", "Steps", "mesh_size", "ñ", ""])] = random_value(rng)
    return "unknown-key"


def m_swap_values(doc, rng):
    nums = [p for p, v in leaves(doc) if p and isinstance(v, (int, float, str)) and not isinstance(v, bool)]
    if len(nums) >= 2:
        a, b = rng.sample(nums, 2)
        va, vb = get_parent(doc, a)[a[-1]], get_parent(doc, b)[b[-1]]
        set_at(doc, a, vb)
        set_at(doc, b, va)
    return "swap"


def m_radii(doc, rng):
    disc, pad = doc.setdefault("disc", {}), doc.setdefault("pad", {})
    c = rng.randrange(6)
    ri, ro = disc.get("inner_radius", 0.04), disc.get("outer_radius", 0.125)
    if c == 0:
        disc["inner_radius"], disc["outer_radius"] = ro, ri
    elif c == 1:
        disc["inner_radius"] = disc["outer_radius"] = ri
    elif c == 2:
        disc["half_thickness"] = rng.choice([1e-9, 1e-6, 0.5, 1.0, 1e-4, 0.1])
    elif c == 3:
        disc["outer_radius"] = rng.choice([2.0, 2.0000001, 10.0, 0.041, 1e-3])
    elif c == 4:
        disc["inner_radius"] = rng.choice([1e-308, 1e-9, 1e-4, 0.0, 0.124, 0.126])
    else:
        pad.pop("effective_radius", None)
        pad["inner_radius"], pad["outer_radius"] = 0.1, 0.06
    return "radii"


def m_pad(doc, rng):
    pad = doc.setdefault("pad", {})
    c = rng.randrange(5)
    if c == 0:
        pad["effective_radius"] = rng.choice([0.0, 0.03, 0.2, 0.125, 0.04, 1e-308, 1e308])
    elif c == 1:
        pad["width"] = rng.choice([0.0, -0.01, 1.0, 1e-12, 0.085, 0.17])
    elif c == 2:
        pad.pop("effective_radius", None)
        pad.pop("width", None)
        pad["inner_radius"] = rng.choice([0.03, 0.04, 0.1, 0.125])
        pad["outer_radius"] = rng.choice([0.04, 0.125, 0.13, 0.05])
    elif c == 3:
        pad["inner_radius"] = 0.05  # both forms at once
    else:
        pad["material"] = rng.choice(["unobtainium", {"base": "pad", "conductivity": -1.0},
                                      {"conductivity": 1.0}, {"base": "pad", "density": 1e308}])
    return "pad"


def m_probe(doc, rng):
    probes = doc.setdefault("probe", [])
    p = {"name": rng.choice(["p", "surface", "time", "", "a,b", "x" * 200, "q"]),
         "r": rng.choice([0.055, 0.0, -0.1, 0.125, 0.12500001, 1e308, 0.04, 3.0]),
         "x": rng.choice([0.0, 0.003, 0.0030001, -1e-9, 0.0015, 1.0])}
    if rng.random() < 0.4:
        p["theta_deg"] = rng.choice([0.0, 30.0, 60.0, 60.0001, -1.0, 360.0, 1e308])
    probes.append(p)
    if rng.random() < 0.2:
        probes.append(dict(p))  # duplicate name
    return "probe"


def m_holes(doc, rng):
    sector = doc.setdefault("sector", {})
    holes = sector.setdefault("holes", [])
    c = rng.randrange(7)
    if c == 0 and holes:
        holes.append(dict(holes[0]))  # overlap
    elif c == 1:
        holes.append({"r": 0.124, "theta_deg": 30.0, "diameter": 0.006})  # at the rim
    elif c == 2:
        holes.append({"r": 0.08, "theta_deg": rng.choice([0.0, 0.1, 59.9, 60.0, 400.0]), "diameter": 0.006})
    elif c == 3 and holes:
        holes[rng.randrange(len(holes))]["diameter"] = rng.choice([1e-308, 1e-9, 1e-5, 0.0, 0.2, 0.05])
    elif c == 4:
        sector["holes"] = [{"r": 0.05 + 0.001 * i, "theta_deg": 1.0 + 0.5 * i, "diameter": 0.0004}
                           for i in range(rng.choice([20, 100, 1000]))]
    elif c == 5:
        sector["angle_deg"] = rng.choice([1e-6, 0.5, 1.0, 1.5, 5.0, 359.9, 360.0, 720.0])
    else:
        sector["holes"] = []
    return "holes"


def m_mesh(doc, rng):
    mesh = doc.setdefault("mesh", {})
    if doc.get("model") == "sector3d":
        k = rng.choice(["size", "hole_size_ratio", "chord_tolerance", "layers", "max_elements",
                        "cell_points", "face_points"])
        vals = {"size": [1e-308, 1e-8, 1e-4, 5e-4, 0.1, 1.0, 1e308],
                "hole_size_ratio": [1e-308, 1e-6, 1e-3, 1.0, 2.0],
                "chord_tolerance": [1e-308, 1e-12, 1e-7, 0.01, 1.0],
                "layers": [0, 1, 20, 100, 10**6, 2**63 - 1],
                "max_elements": [0, 1, 10, 10**7, 2**63 - 1],
                "cell_points": [0, 1, 2, 5, 6, 100], "face_points": [0, 1, 5, 6]}
    else:
        k = rng.choice(["radial_elements", "axial_elements", "radial_size", "axial_size",
                        "axial_grading", "cell_points"])
        vals = {"radial_elements": [0, 1, 10**5, 10**5 + 1, 10**9, 2**63 - 1],
                "axial_elements": [0, 1, 10**5, 10**9, 1000],
                "radial_size": [1e-308, 1e-8, 1e-5, 1.0, 1e308],
                "axial_size": [1e-308, 1e-9, 1e-6, 1.0],
                "axial_grading": [1e-308, 1e-3, 1e3, 1e6, 0.0],
                "cell_points": [0, 1, 2, 5, 6]}
    if k.endswith("_size"):
        mesh.pop(k.replace("_size", "_elements"), None)
    mesh[k] = rng.choice(vals[k])
    return "mesh"


def m_time(doc, rng):
    if doc.get("model") in ("strip2d", "sector3d"):
        tm = doc.setdefault("time", {})
        k = rng.choice(["steps", "end", "output_every", "scheme", "theta"])
        vals = {"steps": [0, 1, 2, 10**7, 10**7 + 1, 10**12, 2**63 - 1],
                "end": [0.0, -1.0, 1e-308, 1e-9, 1e7, 1e308, "stop", "later"],
                "output_every": [0, 1, 10**9, 2**63 - 1],
                "scheme": ["theta", "bdf2", "rk4"], "theta": [0.0, 0.5, 1.0, 1.5]}
        tm[k] = rng.choice(vals[k])
    else:
        steps = doc.get("load_steps") or [{}]
        s = rng.choice(steps)
        k = rng.choice(["time_step", "end_time"])
        s[k] = rng.choice([0.0, -0.01, 1e-308, 1e-9, 1e-7, 1e9, 1e308])
        if rng.random() < 0.3:
            doc.setdefault("transient", {})["frame_every"] = rng.choice([0, 1, 10**9])
    return "time"


def m_stress(doc, rng):
    if doc.get("model") in ("strip2d", "sector3d"):
        st = doc.setdefault("stress", {})
        st["enabled"] = True
        c = rng.randrange(5)
        if c == 4:
            st["linear"] = rng.choice(["multigrid", "cholesky", "auto", "lu", 3])
            if rng.random() < 0.5:
                st["pcg_tolerance"] = rng.choice([1e-10, 0.0, -1.0, 1.0, 1e-20, "tight"])
        elif c == 0:
            st["times"] = rng.choice([["all"], ["peak"], [1e9], [-1.0], [], ["later"]])
        elif c == 1:
            st["idealisation"] = rng.choice(["plane_stress", "plane_strain", "axisymmetric", "solid", "x"])
        elif c == 2:
            st["constraints"] = rng.choice([[], [{"set": "nowhere", "component": "axial"}],
                                            [{"set": "mid_plane", "component": "q"}],
                                            [{"set": "inner_rim", "component": "r", "value": 1e308}]])
        else:
            st["hub_constraint"] = rng.choice([True, False, 1])
    return "stress"


def m_load(doc, rng):
    if doc.get("model") in ("strip2d", "sector3d"):
        ld = doc.setdefault("load", {})
        c = rng.randrange(4)
        if c == 0:
            ld["speed_kmph"] = rng.choice([0.0, 0.1, 500.0, 500.1, 1e308])
            ld["mass"] = rng.choice([1.0, 1e5, 1e5 + 1, 0.5])
        elif c == 1:
            doc["load"] = {"model": "flux", "peak_flux": rng.choice([1e6, 0.0, -1.0, 1e308]),
                           "duration": rng.choice([1.0, 0.0, 1e-9, 1e9])}
        elif c == 2:
            doc["load"] = {"model": "flux", "table": rng.choice([[[0.0, 1e6], [1.0, 0.0]], [], [[0.0]],
                                                               [[1.0, 1e6], [0.0, 0.0]], [[0.0, 1e308]]])}
        else:
            doc["load"] = {"model": "pressure", "friction_coefficient": 0.4, "pressure": 1e6,
                           "omega0": rng.choice([100.0, 0.0, 1e9]), "stop_time": 5.0,
                           "pad_angle_deg": rng.choice([60.0, 0.0, 400.0])}
    else:
        br = doc.setdefault("braking", {})
        br[rng.choice(["mass", "cg_height", "wheelbase", "friction", "rear_load_fraction"])] = \
            rng.choice(EXTREMES)
    return "load"


def m_solver(doc, rng):
    if doc.get("model") in ("strip2d", "sector3d"):
        sv = doc.setdefault("solver", {})
        c = rng.randrange(4)
        if c == 0:
            sv["linear"] = rng.choice(["auto", "cholesky", "cholesky_f32", "multigrid", "pcg",
                                       "amg"])
        elif c == 1:
            sv["memory_limit_gb"] = rng.choice([0.0, 0.01, 0.02, 0.05, 1.0, 1e4, 1e5, -1.0])
        elif c == 2:
            sv["projection"] = rng.choice([0, 1, 3, 64, 65, -1, 2.5, 10**12, "many"])
            sv["linear"] = rng.choice(["auto", "cholesky", "cholesky_f32", "multigrid", "pcg"])
        else:
            sv["pcg_tolerance"] = rng.choice([0.0, 1e-16, 1e-15, 1e-6, 1e-3, 1.0])
            sv["linear"] = rng.choice(["cholesky_f32", "multigrid", "pcg"])
    return "solver"


def m_model_swap(doc, rng):
    doc["model"] = rng.choice(["strip2d", "sector3d", "frame2d", "bounce_pitch", "STRIP2D", 3])
    return "model"


STRUCT_MUTATIONS = [m_delete, m_duplicate_in_array, m_wrong_value, m_wrong_value, m_scale_number,
                    m_scale_number, m_unknown_key, m_swap_values, m_radii, m_pad, m_probe, m_holes,
                    m_mesh, m_mesh, m_time, m_time, m_stress, m_load, m_solver, m_model_swap]


def text_mutation(text, rng):
    """Line and byte level: duplicated/deleted/swapped lines, truncation, binary."""
    lines = text.split("\n")
    c = rng.randrange(8)
    if c == 0 and len(lines) > 1:
        i = rng.randrange(len(lines))
        lines.insert(i, lines[i])  # duplicate key (a TOML error) or section
        return "\n".join(lines), "dup-line"
    if c == 1 and len(lines) > 1:
        del lines[rng.randrange(len(lines))]
        return "\n".join(lines), "del-line"
    if c == 2:
        b = text.encode()
        return b[: rng.randrange(len(b) + 1)], "truncate"
    if c == 3:
        b = bytearray(text.encode())
        for _ in range(rng.randint(1, 20)):
            b[rng.randrange(len(b))] = rng.randrange(256)
        return bytes(b), "bitflip"
    if c == 4:
        return bytes(rng.randrange(256) for _ in range(rng.choice([0, 1, 100, 5000]))), "binary"
    if c == 5:
        return "\ufeff" + text.replace("\n", "\r\n"), "bom-crlf"
    if c == 6 and len(lines) > 2:
        i, j = rng.sample(range(len(lines)), 2)
        lines[i], lines[j] = lines[j], lines[i]
        return "\n".join(lines), "swap-lines"
    return text + "\n" + rng.choice(["[disc]", "x = ", "[[probe]]", "= 1", "[mesh]\nsize = 1"]) + "\n", "append"


def make_case(rng, seeds, index):
    """(bytes, description, seed path) of case `index`: families in turn."""
    fams = sorted(seeds)
    fam = fams[index % len(fams)]
    path, table = rng.choice(seeds[fam])
    doc = copy.deepcopy(table)
    kinds = []
    if rng.random() < 0.03:
        kinds.append("unmutated")
    else:
        for _ in range(rng.choice([1, 1, 1, 2, 3])):
            m = rng.choice(STRUCT_MUTATIONS)
            try:
                kinds.append(m(doc, rng))
            except (TypeError, AttributeError, KeyError, IndexError, ValueError):
                # an earlier mutation changed the shape this one expects
                kinds.append(m_wrong_value(doc, rng))
    data = to_toml(doc).encode()
    if rng.random() < 0.12:
        data, k = text_mutation(data.decode(), rng)
        kinds.append(k)
        if isinstance(data, str):
            data = data.encode("utf-8", "surrogatepass")
    return data, "+".join(kinds), path


# ---------------------------------------------------------------- output checks


def vtu_problem(path):
    """None, or why the VTU file is incomplete or holds a non-finite number."""
    with open(path, "rb") as f:
        data = f.read()
    mark = data.find(b"<AppendedData")
    if mark < 0:
        return "no AppendedData"
    start = data.find(b"_", mark) + 1
    end = data.rfind(b"</AppendedData>")
    if start <= 0 or end < 0 or not data.rstrip().endswith(b"</VTKFile>"):
        return "truncated"
    try:
        head = ET.fromstring(data[:mark] + b"</VTKFile>")
    except ET.ParseError as e:
        return f"XML: {e}"
    compressed = head.get("compressor") == "vtkZLibDataCompressor"
    blob = data[start:end]
    for da in head.iter("DataArray"):
        name, typ = da.get("Name"), da.get("type")
        if da.get("format") == "ascii":
            vals = (da.text or "").split()
            try:
                bad = [v for v in vals if not math.isfinite(float(v))]
            except ValueError:
                return f"{name}: not a number"
            if bad:
                return f"{name}: {bad[0]}"
            continue
        if da.get("format") != "appended":
            continue
        off = int(da.get("offset"))
        try:
            if compressed:
                nb, _, _ = struct.unpack_from("<QQQ", blob, off)
                sizes = struct.unpack_from(f"<{nb}Q", blob, off + 24)
                pos, raw = off + 24 + 8 * nb, b""
                for s in sizes:
                    raw += zlib.decompress(blob[pos:pos + s])
                    pos += s
            else:
                (n,) = struct.unpack_from("<Q", blob, off)
                raw = blob[off + 8:off + 8 + n]
        except (struct.error, zlib.error) as e:
            return f"{name}: {e}"
        if typ in ("Float64", "Float32"):
            fmt = "<f8" if typ == "Float64" else "<f4"
            if np is not None:
                a = np.frombuffer(raw, dtype=fmt)
                if not np.isfinite(a).all():
                    return f"{name}: non-finite value"
            else:
                w = 8 if typ == "Float64" else 4
                for (x,) in struct.iter_unpack("<d" if w == 8 else "<f", raw):
                    if not math.isfinite(x):
                        return f"{name}: {x}"
    return None


def json_problem(path):
    def bad_constant(c):
        raise ValueError(f"non-finite {c}")

    try:
        with open(path) as f:
            doc = json.load(f, parse_constant=bad_constant)
    except (ValueError, OSError) as e:
        return str(e)
    for p, v in leaves(doc):
        if isinstance(v, float) and not math.isfinite(v):
            return f"{'.'.join(map(str, p))}: {v}"
    return None


def csv_problem(path):
    with open(path) as f:
        rows = f.read().split("\n")
    if not rows or rows[-1] != "":
        return "no final newline (truncated?)"
    header = rows[0].split(",")
    for i, row in enumerate(rows[1:-1], 2):
        cells = row.split(",")
        if len(cells) != len(header):
            return f"line {i}: {len(cells)} cells, header has {len(header)}"
        for c in cells:
            if c == "":
                return f"line {i}: empty cell"
            try:
                x = float(c)
            except ValueError:
                continue  # text column (summary.csv)
            if not math.isfinite(x):
                return f"line {i}: {c}"
    return None


def result_problem(out):
    """(kind, why) of a successful run's output directory, or None."""
    entries = os.listdir(out)
    hidden = [e for e in entries if e.startswith(".")]
    if hidden:
        return "leftover", f"hidden entries {hidden}"
    if len(entries) != 1:
        return "incomplete", f"expected one result directory, found {entries}"
    res = os.path.join(out, entries[0])
    files = os.listdir(res)
    if "summary.json" not in files:
        return "incomplete", "no summary.json"
    for f in sorted(files):
        p = os.path.join(res, f)
        why = None
        if f.endswith(".json"):
            why = json_problem(p)
        elif f.endswith(".csv"):
            why = csv_problem(p)
        elif f.endswith(".vtu"):
            why = vtu_problem(p)
        elif f.endswith(".pvd"):
            try:
                for ds in ET.parse(p).getroot().iter("DataSet"):
                    if not os.path.exists(os.path.join(res, ds.get("file"))):
                        why = f"missing {ds.get('file')}"
            except ET.ParseError as e:
                why = f"XML: {e}"
        if why:
            kind = "nonfinite" if re.search(r"non-finite|nan|inf", why, re.I) else "incomplete"
            return kind, f"{f}: {why}"
    return None


# ---------------------------------------------------------------- running


def classify(case_path, out, proc, timed_out):
    err = proc["stderr"]
    if timed_out:
        return "timeout", ""
    rc = proc["rc"]
    if rc == 101 or "panicked" in err:
        return "panic", err.strip()[-600:]
    if rc < 0 or "memory allocation of" in err:
        sig = -rc if rc < 0 else 0
        name = signal.Signals(sig).name if sig else ""
        return "killed", f"{name} {err.strip()[-300:]}"
    if rc == 0:
        p = result_problem(out)
        return p if p else ("ok", "")
    if rc == 2:
        left = os.listdir(out) if os.path.isdir(out) else []
        if left:
            return "leftover", f"{left} after an error: {err.strip()[-300:]}"
        msg = err.strip()
        if not msg.startswith("error:") or "\n" in msg:
            return "unclear", msg[-300:]
        if case_path not in msg:
            return "unclear", msg[-300:]
        # a key in backticks, a TOML syntax error at FILE:LINE:COLUMN, or an unreadable
        # file; an analysis or write failure means some input was not validated
        rest = msg[len("error: "):]
        if not (re.search(r"`[^`]+`", rest)
                or re.match(re.escape(case_path) + r":\d+:\d+: not valid TOML", rest)
                or rest.startswith(case_path + ": cannot read")):
            return "unclear", msg[-300:]
        return "error", msg
    return "other", f"exit {rc}: {err.strip()[-300:]}"


def mem_bytes(text):
    """"3G" → 3 × 2³⁰ (prlimit itself takes bytes only)."""
    m = re.fullmatch(r"(\d+)([KMG]?)", text.strip().upper())
    if not m:
        sys.exit(f"fuzz: --mem {text!r}: give bytes or a K/M/G suffix")
    return int(m.group(1)) << {"": 0, "K": 10, "M": 20, "G": 30}[m.group(2)]


def run_one(binary, case_path, out, wall, mem, max_seconds):
    cmd = ["prlimit", f"--as={mem_bytes(mem)}", "--", binary, "run", case_path, "--out", out,
           "--max-seconds", str(max_seconds)]
    env = dict(os.environ, RAYON_NUM_THREADS="1", RUST_BACKTRACE="0")
    t0 = time.monotonic()
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env,
                         start_new_session=True)
    try:
        _, err = p.communicate(timeout=wall)
        timed_out = False
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        _, err = p.communicate()
        timed_out = True
    return {"rc": p.returncode, "stderr": err.decode("utf-8", "replace")}, timed_out, time.monotonic() - t0


def prepare_seeds(binary, seeds, work, wall, mem, max_seconds):
    """Reduce every seed; a sector seed gets the coarse mesh only if it still runs."""
    out = {}
    for fam, items in seeds.items():
        out[fam] = []
        for path, t in items:
            r = reduce_seed(t)
            mesh = r.get("mesh")
            if r.get("model") == "mesh" and isinstance(mesh, dict) and isinstance(mesh.get("file"), str):
                # the mutated case is written elsewhere: its mesh file by absolute path
                mesh["file"] = os.path.join(os.path.dirname(os.path.abspath(path)), mesh["file"])
            if t.get("model") == "sector3d":
                c = coarse_sector(r)
                probe = os.path.join(work, "probe.toml")
                with open(probe, "w") as f:
                    f.write(to_toml(c))
                d = tempfile.mkdtemp(dir=work)
                proc, _, _ = run_one(binary, probe, d, wall, mem, max_seconds)
                shutil.rmtree(d, ignore_errors=True)
                if proc["rc"] == 0:
                    r = c
            out[fam].append((path, r))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cases", type=int, default=2000)
    ap.add_argument("--seed", type=int, default=None, help="default: $BRAKEFE_FUZZ_SEED or random")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 2)
    ap.add_argument("--binary", default=os.path.join(ROOT, "target", "debug", "brakefe"))
    ap.add_argument("--seeds", default=os.path.join(ROOT, "cases", "seeds"))
    ap.add_argument("--keep", default=os.path.join(ROOT, "target", "fuzz-findings"))
    ap.add_argument("--wall", type=float, default=60.0, help="seconds per case")
    ap.add_argument("--mem", default="3G", help="address-space cap per case (prlimit --as)")
    ap.add_argument("--max-estimate", type=float, default=5.0,
                    help="run-time limit passed as `brakefe run --max-seconds`: accepted cases "
                         "are estimated below it, so one past --wall is an estimate defect")
    ap.add_argument("--verbose", action="store_true")
    ap.add_argument("--show", type=int, default=None, metavar="K",
                    help="print case K of this seed (after the seed preparation) and exit")
    a = ap.parse_args()
    seed = a.seed if a.seed is not None else int(os.environ.get("BRAKEFE_FUZZ_SEED") or random.SystemRandom().randrange(2**32))
    log = sys.stderr if a.show is not None else sys.stdout
    print(f"fuzz: seed {seed} (repeat with BRAKEFE_FUZZ_SEED={seed}), {a.cases} cases, {a.jobs} jobs, "
          f"binary {a.binary}, caps {a.mem} / {a.wall:.0f} s", file=log, flush=True)
    if not os.access(a.binary, os.X_OK):
        sys.exit(f"fuzz: no binary at {a.binary} (cargo build --bin brakefe)")
    t_start = time.monotonic()
    work = tempfile.mkdtemp(prefix="brakefe-fuzz-")
    seeds = load_seeds(a.seeds, a.binary, work)
    if not seeds:
        sys.exit(f"fuzz: no seed cases under {a.seeds}")
    seeds = prepare_seeds(a.binary, seeds, work, a.wall, a.mem, a.max_estimate)
    print("fuzz: seed families " + ", ".join(f"{k} ({len(v)})" for k, v in sorted(seeds.items())),
          file=log, flush=True)
    rng = random.Random(seed)
    cases = [make_case(rng, seeds, i) for i in range(max(a.cases, (a.show or 0) + 1))]
    if a.show is not None:
        data, kinds, seed_path = cases[a.show]
        print(f"# case {a.show}: {kinds} of {os.path.relpath(seed_path, ROOT)}", flush=True)
        sys.stdout.buffer.write(data)
        shutil.rmtree(work, ignore_errors=True)
        return
    counts, findings, by_model, lock = {}, [], {}, threading.Lock()
    slowest = []

    def job(i):
        data, kinds, seed_path = cases[i]
        case_path = os.path.join(work, f"case{i:05d}.toml")
        with open(case_path, "wb") as f:
            f.write(data)
        out = os.path.join(work, f"out{i:05d}")
        proc, timed_out, secs = run_one(a.binary, case_path, out, a.wall, a.mem, a.max_estimate)
        kind, why = classify(case_path, out, proc, timed_out)
        fam = os.path.basename(os.path.dirname(seed_path))
        with lock:
            counts[kind] = counts.get(kind, 0) + 1
            by_model.setdefault(fam, {}).setdefault(kind, 0)
            by_model[fam][kind] += 1
            slowest.append((secs, i, kind))
            if kind in DEFECTS:
                os.makedirs(a.keep, exist_ok=True)
                kept = os.path.join(a.keep, f"seed{seed}-case{i:05d}.toml")
                shutil.copyfile(case_path, kept)
                findings.append((i, kind, kinds, seed_path, kept, why))
                print(f"fuzz: {kind.upper()} case {i} ({kinds} of {os.path.relpath(seed_path, ROOT)}): "
                      f"{why}\n      kept: {kept}", flush=True)
            elif a.verbose:
                print(f"{i} {kind} {secs:.2f}s {kinds}: {why[:200]}")
        shutil.rmtree(out, ignore_errors=True)
        os.remove(case_path)

    with ThreadPoolExecutor(max_workers=a.jobs) as pool:
        list(pool.map(job, range(a.cases)))
    shutil.rmtree(work, ignore_errors=True)
    total = time.monotonic() - t_start
    print(f"fuzz: {a.cases} cases in {total:.0f} s (seed {seed})")
    for fam in sorted(by_model):
        print(f"  {fam:<10} " + ", ".join(f"{k} {v}" for k, v in sorted(by_model[fam].items())))
    print("  total      " + ", ".join(f"{k} {counts.get(k, 0)}" for k in ["error", "ok"] + DEFECTS))
    slowest.sort(reverse=True)
    print("  slowest    " + ", ".join(f"case {i} {s:.1f} s ({k})" for s, i, k in slowest[:3]))
    if findings:
        print(f"fuzz: FAILED, {len(findings)} defects; reproduce with `brakefe run FILE --out DIR` "
              f"on a kept file under {a.keep}")
        sys.exit(1)
    print("fuzz: clean")


if __name__ == "__main__":
    main()
