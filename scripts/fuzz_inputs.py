#!/usr/bin/python3
"""Deterministic mutation fuzzer of the `isph` inputs (issue 12, "hostile input").

Mode `cases`: mutants of the shipped case files (cases/*/case.yaml) -- byte and line edits,
hostile scalars, broken YAML structure, extreme polygons -- and `--set key=value` overrides with
hostile keys and values, each checked with `isph check`.
Mode `checkpoints`: mutants of small checkpoints written by `isph run` on shipped cases -- raw byte
damage and structured h5py edits of datasets and attributes -- each restarted with `isph run
--restart` a few steps beyond the checkpoint's time.

The promise checked (docs/hostile-input.md): a refusal is ONE line on stderr and exits 2 (bad case
input), 1 (a damaged file) or 3 (a run stopped with a diagnosis); accepted input exits 0. Never a
signal, a hang, a multi-line error, an exception text, an MPI abort or a stack trace.

    scripts/fuzz_inputs.py --mode all --count 150 --checkpoint-count 10 --seed 1 \
        --isph build/bin/isph --keep-failures /tmp/fuzz_failures --summary /tmp/fuzz.csv

Mutant INDEX of a mode depends only on (seed, mode, INDEX): `--only INDEX` regenerates one mutant
(`--count` then must exceed INDEX). Exit status: 0 all OK, 1 any failure, 2 the fuzzer could not set
up (no binary, the base checkpoint run failed).
"""

import argparse
import csv
import errno
import json
import os
import random
import re
import resource
import shlex
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import zlib
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

# --------------------------------------------------------------------------------------------
# Hostile values (YAML text). `\udcXX` are raw bytes 0xXX (surrogateescape), i.e. not UTF-8.
# --------------------------------------------------------------------------------------------
HOSTILE_SCALARS = [
    "0", "-0", "-1", "1e-300", "1e300", "-1e300", "1e309", "-1e309", "5e-324", "2.2250738585072014e-308",
    "nan", ".nan", "NaN", "-.nan", "inf", ".inf", "-.inf", "+.inf", "Infinity", "-inf",
    "0x100000000", "4294967300", "4294967295", "4294967296", "2147483647", "2147483648", "-2147483649",
    "9223372036854775807", "9223372036854775808", "18446744073709551616", "99999999999999999999999",
    "-99999999999999999999999", "1" + "0" * 400, "0." + "0" * 400 + "1", "1_000", "0o17", "0b101", "+1",
    "1.", ".5", "1e", "e5", "0x", "0x1p3", "1e-9", "1e-20", "1e-12", "1e6", "1e9", "1e18", "1e-7", "1e-4",
    "'1'", '"nan"', "'1e-300'", "1,5", "1:2", "1 2", "0.0073 # trailing comment",
    "", "~", "null", "Null", "true", "false", "yes", "no", "on", "off", "y", "n",
    "[]", "{}", "[1, 2]", "[1, 2, 3]", "[[1, 2], [3, 4]]", "{a: 1}", "[nan, nan]", "[inf, -inf]",
    "[1e300, -1e300]", "[0x100000000, 1]", "[1]", "[[[]]]", "[~, ~]", "{x: 1, y: 2}", "[a, b]",
    "a" * 100000, '"' + "b" * 100000 + '"', "x" * 300, "a:b:c",
    '"ünïcødé 中文 🙂"', "ünïcødé", "\u202e\u202dspoof", '"\\0"', '"a\\x01b"', '"\\u0000"', '"\\t\\r\\n"',
    '"\\e[31mred"', "\x00", "a\x00b", "\x01", "\x1b[2J", "\x7f", "\r", "a\rb", "\t", "\udcff\udcfe",
    "caf\udce9", "\ufeff", "\u00a0", "\u2028", "&anchor 1", "*anchor", "*undefined_alias", "!!binary aGVsbG8=",
    "!!str 1", "!!int 1.5", "!!float abc", "!!map {}", "!!seq []", "!<tag:yaml.org,2002:int> 0x10",
    "!custom 1", "!! 1", "|\n  multi\n  line", ">-\n  folded", "|", ">", "- 1", "? a", "%YAML 1.2", "@", "`",
    "'unclosed", '"unclosed', "[1, 2", "{a: 1", "]", "}", ",", "&", "*", "!", "&a [*a]", "<<: {}",
    "... ", "--- ", "-", ":", "#",
]
HOSTILE_PATHS = ["/dev/zero", "/dev/null", "/dev/stdin", ".", "..", "/", "data", "/proc/self/mem",
                 "/proc/self/status", "nonexistent.dat", "", "a/" * 3000 + "x", "data/\x01.dat",
                 "/etc/shadow_nonexistent", "case.yaml", "../case.yaml", "~"]
HOSTILE_KEYS = ["a", "", " ", "\x01", "ünï", "isph", "isph.", ".isph", "isph..end_time", "isph.end_time.x",
                "regions.__new__.kind", "regions.column.polygon.-1", "regions.column.polygon.4",
                "regions.column.polygon.0.2", "regions.column.polygon.99999999999999999999",
                "walls.tank.polyline.4294967296", "walls.tank.polyline.0.0.0", "gravity.2", "gravity.-0",
                "domain.min.1e3", "probes.points.p q", "materials.\x1b.porosity", "x" * 5000,
                ".".join(["a"] * 2000), "regions.0", "isph.ppe.solver.x", "measured.profiles.p.file",
                "measured.profiles.p.time", "isph.schemes.XX", "reference.degree.0", "0", "~", "[a]", "{a: 1}",
                "name.x", "description.0"]

# YAML structure and whole-file hostiles (bytes).
def _deep(n):
    return b"name: deep\nx: " + b"[" * n + b"]" * n + b"\n"


def _deep_map(n):
    return b"name: deep\nx: " + b"{a: " * n + b"1" + b"}" * n + b"\n"


def _deep_block(n):
    return b"name: deep\n" + b"".join(b" " * i + b"k%d:\n" % i for i in range(n)) + b" " * n + b"v: 1\n"


def _alias_bomb(levels):
    out = [b"name: bomb", b"a0: &a0 [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]"]
    for i in range(1, levels):
        refs = b", ".join([b"*a%d" % (i - 1)] * 10)
        out.append(b"a%d: &a%d [%s]" % (i, i, refs))
    out.append(b"isph: *a%d" % (levels - 1))
    return b"\n".join(out) + b"\n"


# --------------------------------------------------------------------------------------------
# A tiny, indentation-based reader of key paths (no YAML library: stdlib only).
# --------------------------------------------------------------------------------------------
KEY_LINE = re.compile(rb"^(\s*)([A-Za-z0-9_\-]+):(\s*)(.*?)\s*(#.*)?$")


def key_paths(text):
    """Key paths of a block-style YAML text, flow maps one level in, flow lists by index."""
    paths = []
    stack = []
    for line in text.split(b"\n"):
        m = KEY_LINE.match(line)
        if not m or line.lstrip().startswith(b"#"):
            continue
        indent = len(m.group(1))
        while stack and stack[-1][0] >= indent:
            stack.pop()
        stack.append((indent, m.group(2).decode()))
        path = ".".join(k for _, k in stack)
        paths.append(path)
        value = m.group(4).strip()
        if value.startswith(b"{"):
            for k in re.findall(rb"[{,]\s*([A-Za-z0-9_\-]+)\s*:", value):
                paths.append(path + "." + k.decode())
        elif value.startswith(b"["):
            try:
                v = json.loads(value)
            except ValueError:
                v = None
            if isinstance(v, list):
                for i, e in enumerate(v):
                    paths.append("%s.%d" % (path, i))
                    if isinstance(e, list):
                        paths.extend("%s.%d.%d" % (path, i, j) for j in range(len(e)))
    return paths


def doc_keys():
    """The key paths of docs/case-format.md, `<name>` left in."""
    try:
        text = (ROOT / "docs" / "case-format.md").read_text(encoding="utf-8")
    except OSError:
        return []
    return re.findall(r"^\| `([A-Za-z0-9_.<>]+)` \|", text, re.M)


# --------------------------------------------------------------------------------------------
# Running isph and classifying the outcome.
# --------------------------------------------------------------------------------------------
EXCEPTION_TEXT = [b"terminate called", b"what()", b"Aborted", b"MPI_ABORT", b"Segmentation", b"stack trace",
                  b"Stack trace", b"HDF5-DIAG", b"core dumped", b"Assertion", b"assertion", b"--------------------"]
LEAKED = re.compile(rb"std::|vector::|basic_string|_M_|\bsto(?:i|l|ul|ll|ull|f|d|ld)\b|bad_alloc|bad_any_cast|"
                    rb"yaml-cpp|YAML::")


def limit_child(memory_bytes, cpu_seconds):
    def f():
        # The hang criterion is CPU time (SIGXCPU), not wall-clock time, so a loaded machine does not
        # turn slow mutants into timeouts.
        cpu = max(1, int(cpu_seconds + 0.999))
        resource.setrlimit(resource.RLIMIT_CPU, (cpu, cpu + 5))
        if memory_bytes > 0:
            resource.setrlimit(resource.RLIMIT_AS, (memory_bytes, memory_bytes))
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
    return f


BINARY_STAMP = {}


def wait_for_binary(path):
    """The binary may be relinked while the fuzzer runs: wait until it exists, is executable and has not
    changed for 15 s, and say so when it changed."""
    for _ in range(720):
        try:
            st = os.stat(path)
            if os.access(path, os.X_OK) and time.time() - st.st_mtime > 15:
                stamp = (st.st_mtime_ns, st.st_size)
                if BINARY_STAMP.setdefault(path, stamp) != stamp:
                    print("fuzz_inputs: %s changed (rebuilt); going on with the new one" % path, flush=True)
                    BINARY_STAMP[path] = stamp
                return
        except OSError:
            pass
        time.sleep(5)
    raise SystemExit("fuzz_inputs: %s did not come back within an hour" % path)


def run_isph(args, timeout, memory_bytes, cwd=None):
    env = dict(os.environ, OMP_NUM_THREADS="1", LC_ALL="C.UTF-8")
    for attempt in range(60):
        wait_for_binary(args[0])
        start = time.monotonic()
        usage = resource.getrusage(resource.RUSAGE_CHILDREN)
        try:
            p = subprocess.Popen(args, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                 start_new_session=True, preexec_fn=limit_child(memory_bytes, timeout), env=env, cwd=cwd)
            break
        except OSError as e:  # being relinked: EACCES, ENOENT, ETXTBSY, ENOEXEC
            if e.errno not in (errno.EACCES, errno.ENOENT, errno.ETXTBSY, errno.ENOEXEC) or attempt == 59:
                raise
            time.sleep(10)
    timed_out = False
    try:
        # wall clock only as a backstop (a process blocked without using CPU)
        _, err = p.communicate(timeout=max(10 * timeout, 120))
    except subprocess.TimeoutExpired:
        timed_out = True
        try:
            os.killpg(p.pid, signal.SIGKILL)  # only the process group this fuzzer started
        except ProcessLookupError:
            pass
        _, err = p.communicate()
    after = resource.getrusage(resource.RUSAGE_CHILDREN)  # one child at a time: the difference is its own
    cpu = (after.ru_utime + after.ru_stime) - (usage.ru_utime + usage.ru_stime)
    if p.returncode in (-signal.SIGXCPU, -signal.SIGKILL) and cpu >= timeout - 0.5:
        timed_out = True
    return {"code": p.returncode, "err": err or b"", "timed_out": timed_out, "seconds": time.monotonic() - start,
            "cpu": cpu}


def classify(r, mode, paths=()):
    """(classification, exit text). OK, or FAIL:kind, or WARN:kind (not counted as a failure).
    `paths`: the files a refusal should name (the case, the checkpoint)."""
    code = r["code"]
    lines = [l for l in r["err"].split(b"\n") if l.strip()]
    if r["timed_out"]:
        return "FAIL:timeout", "timeout"
    if code < 0:
        try:
            name = signal.Signals(-code).name
        except ValueError:
            name = "signal %d" % -code
        return "FAIL:signal_" + name, name
    exit_text = str(code)
    for pattern in EXCEPTION_TEXT:
        if pattern in r["err"]:
            return "FAIL:exception_text", exit_text
    if code not in (0, 1, 2, 3):
        return "FAIL:exit_code_%d" % code, exit_text
    if len(lines) > 1:
        return "FAIL:multiline", exit_text
    if code != 0 and not lines:
        return "FAIL:empty_stderr", exit_text
    if lines and re.search(rb"[\x00-\x08\x0b-\x1f\x7f]", lines[0]):
        return "FAIL:control_chars", exit_text
    if code != 0 and LEAKED.search(lines[0]):
        return "FAIL:leaked_exception", exit_text
    if mode == "cases" and code in (1, 3):
        return "FAIL:wrong_exit", exit_text  # bad case input is exit 2
    if code != 0:
        line = lines[0]
        named = [os.fsencode(str(p)) for p in paths]
        if code == 3:  # a run that stops: `isph: run stopped at step N, t = T s: ...`
            located = line.startswith(b"isph: run stopped")
        elif mode == "cases":
            located = any(line.startswith(p + b":") for p in named) or re.match(rb"^isph[ :]", line)
        else:
            located = any(p in line for p in named)
        if not located:
            return "WARN:unlocated", exit_text
    try:
        if lines:
            lines[0].decode("utf-8")
    except UnicodeDecodeError:
        return "WARN:not_utf8", exit_text
    return "OK", exit_text


def shown(value, limit=48):
    s = value if isinstance(value, str) else value.decode("utf-8", "surrogateescape")
    text = repr(s[:limit]) + ("…(%d chars)" % len(s) if len(s) > limit else "")
    return text.replace("\\udc", "\\x")


# --------------------------------------------------------------------------------------------
# Case mutants.
# --------------------------------------------------------------------------------------------
def polygon_value(rng):
    kind = rng.choice(["empty", "one", "two", "collinear", "duplicate", "bowtie", "circle1000", "circle10000",
                       "circle100000", "huge", "nan", "inf", "three_d", "one_d", "deep", "strings", "tiny",
                       "mixed", "map", "scalar", "degenerate_area", "far", "spike"])
    if kind == "empty":
        return kind, "[]"
    if kind == "one":
        return kind, "[[0.1, 0.1]]"
    if kind == "two":
        return kind, "[[0, 0], [0.1, 0.1]]"
    if kind == "collinear":
        return kind, "[[0, 0], [0.1, 0.1], [0.2, 0.2]]"
    if kind == "duplicate":
        return kind, "[[0, 0], [0, 0], [0.1, 0], [0.1, 0], [0.1, 0.1], [0, 0]]"
    if kind == "bowtie":
        return kind, "[[0, 0], [0.1, 0.1], [0.1, 0], [0, 0.1]]"
    if kind.startswith("circle"):
        import math
        n = int(kind[6:])
        pts = ", ".join("[%.9g, %.9g]" % (0.3 + 0.1 * math.cos(2 * math.pi * k / n), 0.3 + 0.1 * math.sin(2 * math.pi * k / n))
                        for k in range(n))
        return kind, "[" + pts + "]"
    if kind == "huge":
        return kind, "[[-1e300, -1e300], [1e300, -1e300], [1e300, 1e300], [-1e300, 1e300]]"
    if kind == "nan":
        return kind, "[[0, 0], [nan, 0], [0.1, 0.1]]"
    if kind == "inf":
        return kind, "[[0, 0], [.inf, 0], [0.1, -.inf]]"
    if kind == "three_d":
        return kind, "[[0, 0, 0], [0.1, 0, 0], [0.1, 0.1, 0]]"
    if kind == "one_d":
        return kind, "[[0], [0.1], [0.2]]"
    if kind == "deep":
        return kind, "[[[0, 0]], [[0.1, 0]], [[0.1, 0.1]]]"
    if kind == "strings":
        return kind, "[[a, b], [c, d], [e, f]]"
    if kind == "tiny":
        return kind, "[[0, 0], [1e-300, 0], [1e-300, 1e-300], [0, 1e-300]]"
    if kind == "mixed":
        return kind, "[[0, 0], 5, [0.1, 0.1], ~]"
    if kind == "map":
        return kind, "{a: [0, 0], b: [1, 1]}"
    if kind == "scalar":
        return kind, "0.5"
    if kind == "degenerate_area":
        return kind, "[[0, 0], [0.1, 0], [0.1, 1e-17], [0, 1e-17]]"
    if kind == "far":
        return kind, "[[1e15, 1e15], [1.0000001e15, 1e15], [1.0000001e15, 1.0000001e15]]"
    return kind, "[[0, 0], [0.5, 0], [0.5, 1e-12], [0.25, 1e12], [0, 1e-12]]"


def value_lines(lines):
    """Indices of lines `key: value` with a non-empty value."""
    out = []
    for i, line in enumerate(lines):
        m = KEY_LINE.match(line)
        if m and m.group(4).strip():
            out.append(i)
    return out


def mutate_case_bytes(data, rng, case_dir):
    """One mutation of a case file's bytes; returns (description, new bytes)."""
    lines = data.split(b"\n")
    op = rng.choice(["byte_flip", "byte_insert", "byte_delete", "span_delete", "line_delete", "line_duplicate",
                     "line_swap", "scalar", "scalar", "scalar", "scalar", "flow_number", "flow_number",
                     "indent", "quote", "anchor_alias", "duplicate_key", "second_document", "section_delete",
                     "polygon", "polygon", "type_confusion", "tag", "new_key", "path_value", "whole_file",
                     "crlf", "line_truncate"])
    if op == "byte_flip":
        b = bytearray(data)
        n = rng.randint(1, 4)
        where = []
        for _ in range(n):
            i = rng.randrange(len(b))
            bit = 1 << rng.randrange(8)
            b[i] ^= bit
            where.append("%d^%d" % (i, bit))
        return "byte_flip " + ",".join(where), bytes(b)
    if op == "byte_insert":
        i = rng.randrange(len(data) + 1)
        c = rng.choice([b":", b"[", b"]", b"{", b"}", b"-", b"#", b"&", b"*", b"!", b"|", b">", b'"', b"'", b"\t",
                        b"\n", b"\x00", b"\x01", b"\xff", b"%", b"@", b"`", b",", b"?", b" ", b"\r",
                        bytes([rng.randrange(256)])])
        return "byte_insert %d %s" % (i, shown(c)), data[:i] + c + data[i:]
    if op == "byte_delete":
        i = rng.randrange(len(data))
        return "byte_delete %d %s" % (i, shown(data[i:i + 1])), data[:i] + data[i + 1:]
    if op == "span_delete":
        i = rng.randrange(len(data))
        n = rng.randint(2, 200)
        return "span_delete %d+%d" % (i, n), data[:i] + data[i + n:]
    if op == "line_truncate":
        i = rng.randrange(len(lines))
        cut = rng.randrange(len(lines[i]) + 1)
        lines[i] = lines[i][:cut]
        return "line_truncate %d at %d" % (i + 1, cut), b"\n".join(lines)
    if op == "line_delete":
        i = rng.randrange(len(lines))
        gone = lines.pop(i)
        return "line_delete %d %s" % (i + 1, shown(gone.strip())), b"\n".join(lines)
    if op == "line_duplicate":
        i = rng.randrange(len(lines))
        lines.insert(i, lines[i])
        return "line_duplicate %d %s" % (i + 1, shown(lines[i].strip())), b"\n".join(lines)
    if op == "line_swap":
        i = rng.randrange(len(lines))
        j = i + 1 if rng.random() < 0.5 and i + 1 < len(lines) else rng.randrange(len(lines))
        lines[i], lines[j] = lines[j], lines[i]
        return "line_swap %d<->%d" % (i + 1, j + 1), b"\n".join(lines)
    if op in ("scalar", "type_confusion", "tag", "path_value"):
        candidates = value_lines(lines)
        if op == "path_value":
            candidates = [i for i in candidates if re.search(rb"\bfile:", lines[i])] or candidates
        i = rng.choice(candidates)
        m = KEY_LINE.match(lines[i])
        if op == "scalar":
            v = rng.choice(HOSTILE_SCALARS)
        elif op == "type_confusion":
            v = rng.choice(["[1, 2]", "{a: 1}", "[]", "{}", "~", "[[0, 0]]", "{kind: fluid}", "\n  - 1\n  - 2",
                            "\n  a: 1", "[" + ", ".join(["1"] * 1000) + "]"])
        elif op == "tag":
            v = rng.choice(["!!str", "!!int", "!!float", "!!bool", "!!null", "!!map", "!!seq", "!!binary",
                            "!local", "!<x>", "!!timestamp"]) + " " + m.group(4).decode("utf-8", "surrogateescape")
        else:
            v = rng.choice(HOSTILE_PATHS)
            if b"{" in lines[i]:
                fm = re.search(rb"file:\s*([^,}]*)", lines[i])
                if fm:
                    new = lines[i][:fm.start(1)] + v.encode("utf-8", "surrogateescape") + lines[i][fm.end(1):]
                    lines[i] = new
                    return "path_value line %d file=%s" % (i + 1, shown(v)), b"\n".join(lines)
        lines[i] = m.group(1) + m.group(2) + b": " + v.encode("utf-8", "surrogateescape")
        return "%s line %d %s=%s" % (op, i + 1, m.group(2).decode(), shown(v)), b"\n".join(lines)
    if op == "flow_number":
        spans = [(i, n) for i, line in enumerate(lines) if not line.lstrip().startswith(b"#")
                 for n in re.finditer(rb"(?<![\w.])-?\d+(?:\.\d*)?(?:e[-+]?\d+)?(?![\w.])", line)]
        i, n = rng.choice(spans)
        v = rng.choice(HOSTILE_SCALARS)
        lines[i] = lines[i][:n.start()] + v.encode("utf-8", "surrogateescape") + lines[i][n.end():]
        return "flow_number line %d %s->%s" % (i + 1, shown(n.group()), shown(v)), b"\n".join(lines)
    if op == "indent":
        i = rng.choice([k for k, l in enumerate(lines) if l.strip()])
        how = rng.choice(["+1", "+2", "-1", "-2", "tab", "zero", "+40"])
        line = lines[i]
        if how.startswith("+"):
            line = b" " * int(how[1:]) + line
        elif how.startswith("-"):
            line = line[min(int(how[1:]), len(line) - len(line.lstrip(b" "))):]
        elif how == "tab":
            line = b"\t" + line.lstrip(b" ")
        else:
            line = line.lstrip()
        lines[i] = line
        return "indent line %d %s" % (i + 1, how), b"\n".join(lines)
    if op == "quote":
        i = rng.choice(value_lines(lines))
        m = KEY_LINE.match(lines[i])
        q = rng.choice([b'"', b"'", b'"\\', b"'''", b'"\\x', b'"\\u12'])
        where = rng.choice(["value", "key", "end"])
        if where == "value":
            lines[i] = m.group(1) + m.group(2) + b": " + q + m.group(4)
        elif where == "key":
            lines[i] = m.group(1) + q + m.group(2) + b": " + m.group(4)
        else:
            lines[i] = lines[i] + b" " + q
        return "unclosed_quote line %d %s %s" % (i + 1, where, shown(q)), b"\n".join(lines)
    if op == "anchor_alias":
        vl = value_lines(lines)
        i, j = rng.choice(vl), rng.choice(vl)
        how = rng.choice(["scalar", "undefined", "section", "self", "merge", "anchor_only", "alias_key"])
        mi, mj = KEY_LINE.match(lines[i]), KEY_LINE.match(lines[j])
        if how == "scalar":
            lines[i] = mi.group(1) + mi.group(2) + b": &x " + mi.group(4)
            lines[j] = mj.group(1) + mj.group(2) + b": *x"
        elif how == "undefined":
            lines[j] = mj.group(1) + mj.group(2) + b": *nowhere"
        elif how == "section":
            tops = [k for k, l in enumerate(lines) if re.match(rb"^[a-z]+:\s*$", l)]
            if tops:
                k = rng.choice(tops)
                lines[k] = lines[k].rstrip() + b" &sec"
            lines[j] = mj.group(1) + mj.group(2) + b": *sec"
        elif how == "self":
            lines[j] = mj.group(1) + mj.group(2) + b": &s [*s]"
        elif how == "merge":
            tops = [k for k, l in enumerate(lines) if re.match(rb"^[a-z]+:\s*$", l)]
            if tops:
                k = rng.choice(tops)
                lines[k] = lines[k].rstrip() + b" &m"
                lines.insert(k + 1, b"  <<: *m")
        elif how == "anchor_only":
            lines[i] = mi.group(1) + mi.group(2) + b": &a &b " + mi.group(4)
        else:
            lines[i] = mi.group(1) + mi.group(2) + b": &k " + mi.group(2)
            lines.insert(j + 1, mj.group(1) + b"*k : 1")
        return "anchor_alias %s lines %d,%d" % (how, i + 1, j + 1), b"\n".join(lines)
    if op == "duplicate_key":
        i = rng.choice(value_lines(lines))
        m = KEY_LINE.match(lines[i])
        v = rng.choice(HOSTILE_SCALARS + [m.group(4).decode("utf-8", "surrogateescape")])
        lines.insert(i + 1, m.group(1) + m.group(2) + b": " + v.encode("utf-8", "surrogateescape"))
        return "duplicate_key line %d %s=%s" % (i + 1, m.group(2).decode(), shown(v)), b"\n".join(lines)
    if op == "second_document":
        how = rng.choice(["append", "middle", "start", "end_marker", "directive", "empty_second"])
        if how == "append":
            return "second_document append", data + b"\n---\nname: second\n"
        if how == "middle":
            i = rng.randrange(len(lines))
            lines.insert(i, b"---")
            return "second_document at line %d" % (i + 1), b"\n".join(lines)
        if how == "start":
            return "second_document start", b"---\n" + data
        if how == "end_marker":
            i = rng.randrange(len(lines))
            lines.insert(i, b"...")
            return "document_end_marker at line %d" % (i + 1), b"\n".join(lines)
        if how == "directive":
            return "yaml_directive", b"%YAML 9.9\n%TAG ! tag:x,2000:\n---\n" + data
        return "second_document empty", data + b"\n---\n"
    if op == "section_delete":
        tops = [k for k, l in enumerate(lines) if re.match(rb"^[A-Za-z_]+:", l)]
        k = rng.choice(tops)
        end = k + 1
        while end < len(lines) and (lines[end][:1] in (b" ", b"\t") or not lines[end].strip()):
            end += 1
        name = KEY_LINE.match(lines[k]).group(2).decode() if KEY_LINE.match(lines[k]) else "?"
        del lines[k:end]
        return "section_delete %s (lines %d-%d)" % (name, k + 1, end), b"\n".join(lines)
    if op == "polygon":
        cands = [i for i, l in enumerate(lines) if re.search(rb"\b(polygon|polyline|segment|min|max|gravity|lattice_origin):", l)]
        i = rng.choice(cands)
        m = KEY_LINE.match(lines[i])
        kind, v = polygon_value(rng)
        lines[i] = m.group(1) + m.group(2) + b": " + v.encode()
        return "polygon line %d %s=%s" % (i + 1, m.group(2).decode(), kind), b"\n".join(lines)
    if op == "new_key":
        i = rng.randrange(len(lines) + 1)
        indent = b""
        if i < len(lines):
            indent = lines[i][:len(lines[i]) - len(lines[i].lstrip(b" "))]
        k = rng.choice([b"particle_spacng", b"\xc3\xbcn\xc3\xaf", b'""', b"''", b"~", b"1", b"? [a, b]", b"[a]",
                        b"a\x01b", b"\xff", b"x" * 10000, b"<<", b"!!str k", b"&k k", b"k k", b"-k", b"_"])
        v = rng.choice(HOSTILE_SCALARS[:20]).encode()
        lines.insert(i, indent + k + b": " + v)
        return "new_key line %d %s" % (i + 1, shown(k)), b"\n".join(lines)
    if op == "crlf":
        how = rng.choice(["crlf", "cr", "bom", "utf16", "nul_end"])
        if how == "crlf":
            return "line_endings crlf", data.replace(b"\n", b"\r\n")
        if how == "cr":
            return "line_endings cr", data.replace(b"\n", b"\r")
        if how == "bom":
            return "utf8_bom", b"\xef\xbb\xbf" + data
        if how == "utf16":
            return "utf16", data.decode("utf-8", "surrogateescape").encode("utf-16", "surrogatepass")
        return "trailing_nul", data + b"\x00"
    # whole_file
    how = rng.choice(["empty", "space", "comments", "deep_seq", "deep_map", "deep_block", "alias_bomb",
                      "long_line", "binary", "scalar_doc", "list_doc", "many_keys", "huge_file", "null_doc"])
    if how == "empty":
        return "whole_file empty", b""
    if how == "space":
        return "whole_file whitespace", b" \n\t\n  \n"
    if how == "comments":
        return "whole_file comments", b"# only a comment\n# another\n"
    if how == "deep_seq":
        n = rng.choice([1000, 10000, 100000])
        return "whole_file deep_seq %d" % n, _deep(n)
    if how == "deep_map":
        n = rng.choice([1000, 10000, 100000])
        return "whole_file deep_map %d" % n, _deep_map(n)
    if how == "deep_block":
        n = rng.choice([500, 3000])
        return "whole_file deep_block %d" % n, _deep_block(n)
    if how == "alias_bomb":
        n = rng.choice([4, 6, 9])
        return "whole_file alias_bomb %d" % n, _alias_bomb(n) + data
    if how == "long_line":
        return "whole_file long_line", data + b"\ndescription2: " + b"y" * 5_000_000 + b"\n"
    if how == "binary":
        r = random.Random(rng.random())
        return "whole_file binary", bytes(r.randrange(256) for _ in range(4096))
    if how == "scalar_doc":
        return "whole_file scalar", b"42\n"
    if how == "list_doc":
        return "whole_file list", b"- name: x\n- 1\n"
    if how == "null_doc":
        return "whole_file null", b"~\n"
    if how == "huge_file":
        return "whole_file huge_description", data.replace(b"description:", b"description: " + b"z" * 2_000_000 + b" #", 1)
    return "whole_file many_keys", data + b"\nprobes2:\n" + b"".join(b"  k%d: %d\n" % (k, k) for k in range(100000))


def set_override(rng, case_text, docs):
    """A `--set key=value` with a hostile key or value; returns (description, ['--set', 'k=v', ...])."""
    args = []
    parts = []
    existing = key_paths(case_text)
    names = sorted(set(p.split(".")[1] for p in existing if p.startswith(("regions.", "walls.", "materials."))
                       and p.count(".") >= 1))
    for _ in range(rng.choice([1, 1, 1, 2, 3])):
        r = rng.random()
        if r < 0.45 and existing:
            key = rng.choice(existing)
        elif r < 0.85 and docs:
            key = rng.choice(docs)
            key = key.replace("<name>", rng.choice(names + ["new_name", "column", "dam"]) if names else "x")
        else:
            key = rng.choice(HOSTILE_KEYS)
        r = rng.random()
        if r < 0.8:
            value = rng.choice(HOSTILE_SCALARS)
        elif r < 0.9:
            value = polygon_value(rng)[1]
        else:
            value = rng.choice(HOSTILE_PATHS)
        value = value.replace("\x00", "\x01")[:100000]  # argv holds no NUL, nor an argument of 128 KiB
        key = key.replace("\x00", "\x01")
        form = rng.random()
        if form < 0.93:
            arg = key + "=" + value
        elif form < 0.96:
            arg = key  # no '='
        else:
            arg = "=" + value
        args += ["--set", arg]
        parts.append(shown(arg, 60))
    return "set " + " ".join(parts), args


def case_mutant(seed, index, case_files, docs):
    """Mutant `index`: (description, source case, mutant bytes or None, extra args)."""
    rng = random.Random("%s/cases/%d" % (seed, index))
    src = rng.choice(case_files)
    data = src.read_bytes()
    if rng.random() < 0.25:
        desc, extra = set_override(rng, data, docs)
        return desc, src, None, extra
    descs = []
    for _ in range(rng.choice([1, 1, 1, 1, 2, 2, 3])):
        if not data:
            break
        try:
            d, data = mutate_case_bytes(data, rng, src.parent)
        except Exception as e:  # a mutator that does not apply to this file
            d = "noop (%s)" % type(e).__name__
        descs.append(d)
    return "; ".join(descs), src, data, []


def fuzz_cases(opts, tmp, report):
    case_files = sorted((ROOT / "cases").glob("*/case.yaml"))
    if not case_files:
        raise SystemExit("fuzz_inputs: no cases/*/case.yaml under %s" % ROOT)
    # The mutants live in copies of the case folders, so data files resolve relative to them.
    copies = {}
    for c in case_files:
        dst = tmp / "cases" / c.parent.name
        shutil.copytree(c.parent, dst)
        copies[c] = dst
    docs = doc_keys()
    indices = [opts.only] if opts.only is not None else range(opts.case_start, opts.count)
    for index in indices:
        desc, src, data, extra = case_mutant(opts.seed, index, case_files, docs)
        desc = "%s: %s" % (src.parent.name, desc)
        if data is None:
            case_path = src
        else:
            case_path = copies[src] / ("mutant_%d.yaml" % index)
            case_path.write_bytes(data)
        args = [opts.isph, "check", str(case_path)] + extra
        r = run_isph(args, opts.timeout, opts.memory_limit)
        cls, exit_text = classify(r, "cases", [case_path])
        keep = None
        if not cls.startswith("OK") and opts.keep_failures:
            keep = Path(opts.keep_failures) / ("cases-%d" % index)
            if keep.exists():
                shutil.rmtree(keep)
            if data is None:
                keep.mkdir(parents=True)
                kept_args = args
            else:
                shutil.copytree(copies[src], keep, ignore=shutil.ignore_patterns("mutant_*.yaml"))
                (keep / "case.yaml").write_bytes(data)
                kept_args = [opts.isph, "check", str(keep / "case.yaml")] + extra
            write_keep(keep, kept_args, r, desc, cls, exit_text)
        if data is not None:
            case_path.unlink()
        report.add("cases", index, desc, exit_text, cls, r, keep)


# --------------------------------------------------------------------------------------------
# Checkpoint mutants.
# --------------------------------------------------------------------------------------------
# (case, base overrides, restart end time): small runs of a few seconds that write a checkpoint at
# t = 0.02 s; the restart goes a few steps beyond it.
CHECKPOINT_BASES = [
    ("dam_break", ["isph.end_time=0.02", "isph.output_interval=0.01", "isph.checkpoint_interval=0.01",
                   "isph.probe_interval=0.01"], "0.025"),
    ("hydrostatic_two_layer", ["isph.end_time=0.02", "isph.output_interval=0.01", "isph.checkpoint_interval=0.01",
                               "isph.probe_interval=0.01"], "0.03"),
    ("rockfill_dam", ["isph.end_time=0.02", "isph.output_interval=0.01", "isph.checkpoint_interval=0.01",
                      "isph.probe_interval=0.01"], "0.03"),
]


def restart_args(opts, base, checkpoint, out, end):
    name, sets, _ = base
    args = [opts.isph, "run", str(ROOT / "cases" / name / "case.yaml"), "-o", str(out), "--restart", str(checkpoint)]
    for s in sets:
        args += ["--set", s]
    args += ["--set", "isph.end_time=" + end, "--progress", "0", "--threads", "1"]
    return args


def make_base(opts, tmp, base):
    """Runs `base` to its checkpoint and checks that the unmutated checkpoint restarts."""
    if True:
        name, sets, _ = base
        out = tmp / ("base_" + name)
        args = [opts.isph, "run", str(ROOT / "cases" / name / "case.yaml"), "-o", str(out), "--progress", "0",
                "--threads", "1"]
        for s in sets:
            args += ["--set", s]
        r = run_isph(args, max(opts.timeout, 120), opts.memory_limit)
        if r["code"] != 0 or not (out / "checkpoint.h5").exists():
            raise SystemExit("fuzz_inputs: the base run of %s failed (exit %s): %s" %
                             (name, r["code"], r["err"].decode("utf-8", "replace").strip()))
        # the unmutated restart must pass, or every mutant would fail for nothing
        check = run_isph(restart_args(opts, base, out / "checkpoint.h5", tmp / ("base_restart_" + name), base[2]),
                         max(opts.timeout, 120), opts.memory_limit)
        if check["code"] != 0:
            raise SystemExit("fuzz_inputs: the restart of the unmutated %s checkpoint failed (exit %s): %s" %
                             (name, check["code"], check["err"].decode("utf-8", "replace").strip()))
        shutil.rmtree(tmp / ("base_restart_" + name), ignore_errors=True)
        return out / "checkpoint.h5"


def hostile_numbers(dtype, rng):
    import numpy as np
    if np.issubdtype(dtype, np.floating):
        return rng.choice([np.nan, np.inf, -np.inf, 1e300, -1e300, -1.0, 0.0, 5e-324, 1e-300, 1e20, -0.0, 2.0])
    if np.issubdtype(dtype, np.unsignedinteger):
        info = np.iinfo(dtype)
        return rng.choice([0, 1, 2, 3, 4, 5, 200, info.max, info.max - 1, 2 ** 31 if info.max > 2 ** 32 else info.max])
    info = np.iinfo(dtype)
    return rng.choice([-1, 0, 1, 5, 200, 1000, info.max, info.min, 2 ** 30 if info.max > 2 ** 31 else info.max])


def resign(f):
    """Recompute the `crc32` attribute (format 5: the CRC-32 of the dataset's bytes) of every dataset."""
    import numpy as np
    n = 0
    for name in list(f.keys()):
        d = f.get(name, getlink=False)
        if isinstance(d, __import__("h5py").Dataset) and "crc32" in d.attrs and d.shape is not None:
            a = np.ascontiguousarray(d[()])
            d.attrs.modify("crc32", np.uint32(zlib.crc32(a.tobytes()) & 0xFFFFFFFF))
            n += 1
    return n


def mutate_checkpoint(path, rng):
    """Mutates the checkpoint at `path` in place; returns a description."""
    import h5py
    import numpy as np
    op = rng.choice(["raw_flip", "raw_flip", "raw_truncate", "raw_zero_block", "raw_append",
                     "values", "values", "values", "zero_block", "truncate", "extend", "dtype", "shape", "delete",
                     "attr_delete", "attr_value", "attr_value", "attr_type", "kind", "kind", "ids", "csr", "csr",
                     "material", "group_link", "snapshots", "probes", "swap", "chunked"])
    if op.startswith("raw_"):
        b = bytearray(path.read_bytes())
        if op == "raw_flip":
            n = rng.choice([1, 1, 2, 4, 16, 64])
            region = rng.choice(["any", "head", "tail"])
            spots = []
            for _ in range(n):
                lo, hi = {"any": (0, len(b)), "head": (0, min(len(b), 4096)), "tail": (max(0, len(b) - 8192), len(b))}[region]
                i = rng.randrange(lo, hi)
                b[i] ^= 1 << rng.randrange(8)
                spots.append(i)
            path.write_bytes(bytes(b))
            return "raw_flip %d bytes (%s) at %s" % (n, region, ",".join(map(str, spots[:6])))
        if op == "raw_truncate":
            n = rng.choice([0, 8, 512, 2048, len(b) // 2, len(b) - 1, len(b) - 1000, rng.randrange(len(b))])
            path.write_bytes(bytes(b[:n]))
            return "raw_truncate to %d of %d bytes" % (n, len(b))
        if op == "raw_zero_block":
            i = rng.randrange(len(b))
            n = rng.choice([8, 64, 4096, 65536])
            b[i:i + n] = bytes(len(b[i:i + n]))
            path.write_bytes(bytes(b))
            return "raw_zero_block %d+%d" % (i, n)
        r = random.Random(rng.random())
        path.write_bytes(bytes(b) + bytes(r.randrange(256) for _ in range(rng.choice([1, 100, 10000]))))
        return "raw_append garbage"
    with h5py.File(path, "r+") as f:
        datasets = sorted(k for k in f.keys() if isinstance(f.get(k, getlink=False), h5py.Dataset))
        particle_sets = [k for k in datasets if f[k].shape and f[k].shape[0] == f["id"].shape[0]]
        desc = op
        if op == "values":
            name = rng.choice(datasets)
            d = f[name]
            a = d[()]
            if a.size == 0:
                return "values %s (empty, untouched)" % name
            flat = a.reshape(-1)
            v = hostile_numbers(a.dtype, rng)
            how = rng.choice(["one", "few", "all"])
            idx = {"one": [rng.randrange(flat.size)], "few": [rng.randrange(flat.size) for _ in range(5)],
                   "all": list(range(flat.size))}[how]
            flat[idx] = np.array(v).astype(a.dtype) if np.isfinite(v) or np.issubdtype(a.dtype, np.floating) else 0
            d[...] = a
            desc = "values %s %s=%r" % (name, how, v)
        elif op == "zero_block":
            name = rng.choice(datasets)
            d = f[name]
            a = d[()]
            if a.size:
                i = rng.randrange(a.shape[0])
                n = rng.randint(1, max(1, a.shape[0] // 4))
                a[i:i + n] = 0
                d[...] = a
            desc = "zero_block %s" % name
        elif op in ("truncate", "extend", "dtype", "shape", "chunked"):
            name = rng.choice(datasets)
            a = f[name][()]
            attrs = dict(f[name].attrs)
            if op == "truncate":
                n = rng.choice([0, 1, max(0, a.shape[0] - 1) if a.ndim else 0, a.shape[0] // 2 if a.ndim else 0])
                a = a[:n] if a.ndim else a
                desc = "truncate %s to %d rows" % (name, n)
            elif op == "extend":
                k = rng.choice([1, 7, a.shape[0] if a.ndim and a.shape[0] else 1])
                pad = np.zeros((k,) + a.shape[1:], a.dtype) if rng.random() < 0.5 else np.repeat(a[-1:], k, axis=0) if a.ndim and a.shape[0] else np.zeros((k,), a.dtype)
                a = np.concatenate([a, pad]) if a.ndim else pad
                desc = "extend %s by %d rows" % (name, k)
            elif op == "dtype":
                t = rng.choice(["f4", "f8", "i1", "u1", "i2", "i4", "u4", "i8", "u8", "f2", "str", "bool", "complex"])
                if t == "str":
                    a = np.array([b"x"] * max(1, a.shape[0] if a.ndim else 1), dtype="S4")
                elif t == "complex":
                    a = a.astype("c16") if a.dtype.kind in "fiu" else a
                else:
                    with np.errstate(all="ignore"):
                        a = a.astype(t)
                desc = "dtype %s -> %s" % (name, t)
            elif op == "shape":
                how = rng.choice(["flatten", "transpose", "three_columns", "scalar", "column"])
                if how == "flatten":
                    a = a.reshape(-1)
                elif how == "transpose":
                    a = a.T.copy() if a.ndim == 2 else a.reshape(1, -1)
                elif how == "three_columns":
                    a = np.zeros((a.shape[0] if a.ndim else 1, 3), a.dtype)
                elif how == "scalar":
                    a = np.array(a.reshape(-1)[0] if a.size else 0, a.dtype)
                else:
                    a = a.reshape(-1, 1)
                desc = "shape %s %s -> %s" % (name, how, a.shape)
            del f[name]
            if op == "chunked" and a.ndim and a.size:
                f.create_dataset(name, data=a, chunks=True, compression="gzip", shuffle=True)
                desc = "chunked+gzip %s (same values)" % name
            else:
                f.create_dataset(name, data=a)
            if rng.random() < 0.8:  # keep the attributes (the checksum) of the original
                for k, v in attrs.items():
                    f[name].attrs[k] = v
        elif op == "delete":
            name = rng.choice(datasets)
            del f[name]
            desc = "delete dataset %s" % name
        elif op in ("attr_delete", "attr_value", "attr_type"):
            name = rng.choice(sorted(f.attrs.keys()))
            old = f.attrs[name]
            if op == "attr_delete":
                del f.attrs[name]
                desc = "attr_delete %s" % name
            elif op == "attr_value":
                if isinstance(old, (bytes, str)):
                    s = old if isinstance(old, bytes) else old.encode()
                    new = rng.choice([b"", b"x", s + b"\nextra=1\n", s[: len(s) // 2], s.replace(b"\n", b"\n\n"),
                                      b"\xff\xfe", b"a\x00b", b"x" * 1000000, s.replace(b"=", b"", 1), b"\n" * 1000,
                                      b"snapshots/particles_000000.h5\n" * 3, b"../../etc/passwd\n"])
                    f.attrs[name] = np.bytes_(new) if b"\x00" not in new else np.void(new)
                    desc = "attr_value %s=%s" % (name, shown(new, 30))
                else:
                    v = hostile_numbers(np.asarray(old).dtype, rng)
                    with np.errstate(all="ignore"):
                        f.attrs[name] = np.asarray(v).astype(np.asarray(old).dtype) if np.isfinite(v) or np.asarray(old).dtype.kind == "f" else np.asarray(old)
                    desc = "attr_value %s=%r" % (name, v)
            else:
                how = rng.choice(["string", "float", "int", "array", "empty_array"])
                new = {"string": np.bytes_(b"12"), "float": np.float64(2.5), "int": np.int64(7),
                       "array": np.arange(3, dtype="f8"), "empty_array": np.zeros(0)}[how]
                f.attrs[name] = new
                desc = "attr_type %s -> %s" % (name, how)
        elif op == "kind":
            k = f["kind"][()]
            how = rng.choice(["200", "one_to_buffer", "all_fluid", "fluid_to_wall", "wall_to_skeleton", "shuffle", "255"])
            if how in ("200", "255"):
                k[rng.randrange(k.size)] = int(how)
            elif how == "shuffle":
                np.random.default_rng(rng.randrange(2 ** 32)).shuffle(k)
            elif how == "all_fluid":
                k[:] = 0
            else:
                values = sorted(set(k.tolist()))
                src = rng.choice(values)
                dst = rng.choice(range(6))
                where = np.nonzero(k == src)[0]
                k[where[: max(1, where.size // rng.choice([1, 2, 100]))]] = dst
                how = "%d->%d" % (src, dst)
            f["kind"][...] = k
            desc = "kind %s" % how
        elif op == "ids":
            ids = f["id"][()]
            how = rng.choice(["duplicate", "max", "reverse", "all_zero"])
            if how == "duplicate":
                ids[rng.randrange(ids.size)] = ids[rng.randrange(ids.size)]
            elif how == "max":
                ids[rng.randrange(ids.size)] = np.iinfo(ids.dtype).max
            elif how == "reverse":
                ids = ids[::-1].copy()
            else:
                ids[:] = 0
            f["id"][...] = ids
            desc = "ids %s" % how
        elif op == "csr":
            which = rng.choice(["solver_columns", "solver_row_offsets", "solver_values"])
            a = f[which][()]
            how = rng.choice(["permute", "swap_two", "reverse", "offset_plus_one", "last_minus_one", "all_zero", "max"])
            if a.size:
                if how == "permute":
                    np.random.default_rng(rng.randrange(2 ** 32)).shuffle(a)
                elif how == "swap_two":
                    i, j = rng.randrange(a.size), rng.randrange(a.size)
                    a[i], a[j] = a[j], a[i]
                elif how == "reverse":
                    a = a[::-1].copy()
                elif how == "offset_plus_one":
                    a[rng.randrange(a.size)] += 1
                elif how == "last_minus_one":
                    a[-1] -= 1
                elif how == "all_zero":
                    a[:] = 0
                else:
                    a[rng.randrange(a.size)] = np.iinfo(a.dtype).max if a.dtype.kind in "iu" else 1e308
                f[which][...] = a
            desc = "csr %s %s" % (which, how)
        elif op == "material":
            m = f["material"][()]
            how = rng.choice(["big", "all_big", "minus_two", "minus_one_skeleton", "one", "int_max"])
            sk = np.nonzero(f["kind"][()] == 3)[0]
            i = rng.choice(sk.tolist()) if sk.size and rng.random() < 0.7 else rng.randrange(m.size)
            if how == "big":
                m[i] = 7
            elif how == "all_big":
                m[:] = 1000
            elif how == "minus_two":
                m[i] = -2
            elif how == "minus_one_skeleton":
                m[sk] = -1
            elif how == "one":
                m[:] = 1
            else:
                m[i] = 2 ** 31 - 1
            f["material"][...] = m
            desc = "material %s" % how
        elif op == "group_link":
            name = rng.choice(datasets)
            how = rng.choice(["group", "soft_self", "soft_other", "external", "hard_other"])
            del f[name]
            if how == "group":
                f.create_group(name)
            elif how == "soft_self":
                f[name] = h5py.SoftLink("/" + name)
            elif how == "soft_other":
                f[name] = h5py.SoftLink("/" + rng.choice(datasets))
            elif how == "external":
                f[name] = h5py.ExternalLink("/nonexistent/file.h5", "/" + name)
            else:
                other = rng.choice([d for d in datasets if d != name and d in f])
                f[name] = f[other]
            desc = "group_link %s %s" % (name, how)
        elif op == "snapshots":
            which = rng.choice(["snapshot_times", "snapshot_counts", "snapshot_files"])
            if which == "snapshot_files":
                f.attrs[which] = np.bytes_(rng.choice([b"", b"a\nb\nc\n", b"snapshots/particles_000000.h5\n",
                                                       b"/etc/passwd\n" * 3, b"\n\n\n"]))
            else:
                a = f[which][()]
                if a.size:
                    a[rng.randrange(a.size)] = hostile_numbers(a.dtype, rng)
                    f[which][...] = a
            desc = "snapshots %s" % which
        elif op == "probes":
            a = f["probe_rows"][()]
            how = rng.choice(["nan", "columns_0", "columns_big", "columns_neg", "drop_one"])
            if how == "nan" and a.size:
                a[rng.randrange(a.size)] = np.nan
                f["probe_rows"][...] = a
            elif how == "drop_one":
                del f["probe_rows"]
                f.create_dataset("probe_rows", data=a[:-1])
            else:
                f.attrs["probe_columns"] = np.int64({"columns_0": 0, "columns_big": 2 ** 62, "columns_neg": -1}[how])
            desc = "probes %s" % how
        elif op == "swap":
            a, b = rng.sample(particle_sets, 2)
            tmp = "__swap__"
            f.move(a, tmp)
            f.move(b, a)
            f.move(tmp, b)
            desc = "swap datasets %s<->%s" % (a, b)
        if op not in ("delete", "group_link") and rng.random() < 0.7:
            if resign(f):
                desc += " +crc"
    return desc


def fuzz_checkpoints(opts, tmp, report):
    made = {}  # the bases a mutant uses, made on first use
    count = opts.checkpoint_count
    indices = [opts.only] if opts.only is not None else range(opts.checkpoint_start, count)
    for index in indices:
        rng = random.Random("%s/checkpoints/%d" % (opts.seed, index))
        base = rng.choice(CHECKPOINT_BASES)
        if base[0] not in made:
            made[base[0]] = make_base(opts, tmp, base)
        checkpoint = made[base[0]]
        mutant = tmp / ("mutant_%d.h5" % index)
        shutil.copyfile(checkpoint, mutant)
        descs = []
        for _ in range(rng.choice([1, 1, 1, 2, 3])):
            try:
                descs.append(mutate_checkpoint(mutant, rng))
            except Exception as e:  # h5py refuses to edit a file damaged by an earlier mutation
                descs.append("(mutation not applied: %s)" % type(e).__name__)
        desc = "%s: %s" % (base[0], "; ".join(descs))
        out = tmp / ("restart_%d" % index)
        args = restart_args(opts, base, mutant, out, base[2])
        r = run_isph(args, opts.timeout, opts.memory_limit)
        cls, exit_text = classify(r, "checkpoints", [mutant, ROOT / "cases" / base[0] / "case.yaml"])
        keep = None
        if not cls.startswith("OK") and opts.keep_failures:
            keep = Path(opts.keep_failures) / ("checkpoints-%d" % index)
            if keep.exists():
                shutil.rmtree(keep)
            keep.mkdir(parents=True)
            shutil.copyfile(mutant, keep / "checkpoint.h5")
            write_keep(keep, restart_args(opts, base, keep / "checkpoint.h5", keep / "out", base[2]), r, desc, cls,
                       exit_text)
        mutant.unlink()
        shutil.rmtree(out, ignore_errors=True)
        report.add("checkpoints", index, desc, exit_text, cls, r, keep)


# --------------------------------------------------------------------------------------------
# Bookkeeping.
# --------------------------------------------------------------------------------------------
def write_keep(keep, args, r, desc, cls, exit_text):
    (keep / "command.sh").write_text("#!/bin/sh\n# %s\n# %s, exit %s\n%s\n" % (
        desc.replace("\n", " "), cls, exit_text, " ".join(shlex.quote(os.fsdecode(a)) for a in args)),
        encoding="utf-8", errors="surrogateescape")
    (keep / "stderr.txt").write_bytes(r["err"])
    (keep / "info.json").write_text(json.dumps({"mutation": desc, "classification": cls, "exit": exit_text,
                                                "seconds": round(r["seconds"], 3),
                                                "cpu_seconds": round(r.get("cpu", 0.0), 3)}, ensure_ascii=True, indent=1))


class Report:
    def __init__(self, opts, total):
        self.opts = opts
        self.total = total
        self.rows = []
        self.counts = Counter()
        self.started = time.monotonic()
        self.tty = sys.stdout.isatty()
        self.every = max(1, total // 20)
        self.csv_file = None
        if opts.summary:  # written as it goes, so a batch that is stopped keeps its rows
            self.csv_file = open(opts.summary, "w", newline="", encoding="utf-8", errors="backslashreplace")
            self.csv = csv.writer(self.csv_file)
            self.csv.writerow(["mode", "index", "mutation", "exit", "classification", "stderr"])

    def add(self, mode, index, desc, exit_text, cls, r, keep):
        lines = [l for l in r["err"].split(b"\n") if l.strip()]
        first = lines[0].decode("utf-8", "backslashreplace")[:300] if lines else ""
        self.rows.append([mode, index, desc, exit_text, cls, first])
        if self.csv_file:
            self.csv.writerow(self.rows[-1])
            self.csv_file.flush()
        self.counts[cls] += 1
        if cls.startswith("FAIL") and not self.tty:
            print("  %s %s %d: %s -> exit %s: %s" % (cls, mode, index, desc[:160], exit_text, first[:160]), flush=True)
        n = len(self.rows)
        fails = sum(v for k, v in self.counts.items() if k.startswith("FAIL"))
        line = "fuzz %d/%d  ok %d  fail %d  %.0f s" % (n, self.total, self.counts["OK"], fails,
                                                         time.monotonic() - self.started)
        if self.tty:
            print("\r" + line, end="", flush=True)
        elif n % self.every == 0 or n == self.total:
            print(line, flush=True)

    def finish(self):
        if self.tty:
            print()
        if self.csv_file:
            self.csv_file.close()
            self.csv_file = None
        fails = {k: v for k, v in self.counts.items() if k.startswith("FAIL")}
        warns = {k: v for k, v in self.counts.items() if k.startswith("WARN")}
        print("fuzz summary: %d mutants, %d OK, %d failures%s%s, %.0f s" % (
            len(self.rows), self.counts["OK"], sum(fails.values()),
            " (" + ", ".join("%s %d" % (k[5:], v) for k, v in sorted(fails.items())) + ")" if fails else "",
            "; warnings " + ", ".join("%s %d" % (k[5:], v) for k, v in sorted(warns.items())) if warns else "",
            time.monotonic() - self.started), flush=True)
        return 1 if fails else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog=__doc__.split("\n\n", 1)[1])
    ap.add_argument("--mode", choices=["cases", "checkpoints", "all"], default="all")
    ap.add_argument("--count", type=int, default=100, help="case mutants (mode cases, all) or checkpoint mutants (mode checkpoints)")
    ap.add_argument("--checkpoint-count", type=int, default=None,
                    help="checkpoint mutants in mode all (default: count/10, at least 1)")
    ap.add_argument("--seed", default="1")
    ap.add_argument("--isph", default=str(ROOT / "build" / "bin" / "isph"))
    ap.add_argument("--timeout", type=float, default=20.0, help="CPU seconds per isph process (default 20; wall clock 10x as a backstop)")
    ap.add_argument("--memory-limit", type=float, default=4.0, help="address-space limit of isph in GiB (0: none)")
    ap.add_argument("--keep-failures", metavar="DIR", help="store each failing mutant with its command and stderr")
    ap.add_argument("--summary", metavar="FILE.csv", help="one row per mutant")
    ap.add_argument("--only", type=int, default=None, metavar="INDEX", help="run mutant INDEX only")
    ap.add_argument("--start", type=int, default=0, metavar="INDEX", help="skip the first INDEX mutants of the run (cases first, then checkpoints): resume a batch")
    ap.add_argument("--dry-run", action="store_true", help="print the case mutants' descriptions, run nothing")
    opts = ap.parse_args()
    opts.isph = os.path.abspath(opts.isph)
    if not os.access(opts.isph, os.X_OK):
        print("fuzz_inputs: no executable isph at %s" % opts.isph, file=sys.stderr)
        return 2
    opts.memory_limit = int(opts.memory_limit * 2 ** 30)
    if opts.dry_run:
        case_files, docs = sorted((ROOT / "cases").glob("*/case.yaml")), doc_keys()
        for index in [opts.only] if opts.only is not None else range(opts.count):
            desc, src, data, extra = case_mutant(opts.seed, index, case_files, docs)
            print("%d\t%s: %s\t%d bytes" % (index, src.parent.name, desc, len(data) if data is not None else -1))
        return 0
    if opts.mode == "checkpoints":
        opts.checkpoint_count = opts.count
    elif opts.checkpoint_count is None:
        opts.checkpoint_count = max(1, opts.count // 10)
    total_cases = opts.count if opts.mode in ("cases", "all") else 0
    total_checkpoints = opts.checkpoint_count if opts.mode in ("checkpoints", "all") else 0
    opts.case_start = min(opts.start, total_cases)
    opts.checkpoint_start = max(0, opts.start - total_cases)
    n_cases = total_cases - opts.case_start
    n_checkpoints = max(0, total_checkpoints - opts.checkpoint_start)
    if opts.only is not None:
        n_cases, n_checkpoints = min(n_cases, 1), min(n_checkpoints, 1)
    if opts.keep_failures:
        Path(opts.keep_failures).mkdir(parents=True, exist_ok=True)
    report = Report(opts, n_cases + n_checkpoints)
    tmp = Path(tempfile.mkdtemp(prefix="isph_fuzz_"))
    try:
        if n_cases:
            fuzz_cases(opts, tmp, report)
        if n_checkpoints:
            fuzz_checkpoints(opts, tmp, report)
    except SystemExit as e:
        if isinstance(e.code, str):
            print(e.code, file=sys.stderr)
            report.finish()
            return 2
        raise
    except KeyboardInterrupt:
        print("\nfuzz_inputs: interrupted", file=sys.stderr)
        report.finish()
        return 130
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return report.finish()


if __name__ == "__main__":
    sys.exit(main())
