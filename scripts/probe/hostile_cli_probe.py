#!/usr/bin/env python3
"""A wide hostile probe of ambstudio-cli (issue 10), outside CI.

Runs several hundred command lines against the real binary, each in a fresh scratch directory, and classifies
each case as: clean, crash (killed by a signal), hang (timeout), file left behind (a new file, hidden ones
included, or an odd destination replaced), wrong exit code, JSON-contract break (--json but not exactly one
JSON object on stdout, "ok"/"exit_code" wrong, invalid UTF-8), or bad message. It prints the counts per class
and the failing cases. Sources of cases:
  - the CI table tests/contract/cases.txt (same format, same expectations),
  - the --set sweep: every system key (engine/amb/system_parameters.cpp) x {0, -1, nan, inf, -inf, 1e308,
    1e-300}, with and without --out r.csv,
  - odd file kinds as inputs (FIFO, directory, character device, dangling symlink, symlink loop, huge sparse
    file) for every input option, and as outputs,
  - requests too large for memory or time, under ulimit -v 4 GB (RLIMIT_AS),
  - SIGINT/SIGTERM at seeded random times into long `simulate --out` runs (.csv and .mat),
  - a full disk (the LD_PRELOAD shim tests/contract/enospc_shim.c, when built) at several byte limits.

Usage: scripts/probe/hostile_cli_probe.py [--cli PATH] [--work DIR] [--jobs 2] [--timeout 10] [--seed N]
                                          [--shim PATH] [--only PREFIX] [--json-report FILE]
Defaults: the release build under build/release of this checkout; scratch under build/probe-scratch.
"""
import argparse
import concurrent.futures as cf
import json
import os
import random
import re
import resource
import shutil
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
CLASSES = ["clean", "crash", "hang", "file left behind", "wrong exit code", "JSON-contract break", "bad message"]
SWEEP_VALUES = ["0", "-1", "nan", "inf", "-inf", "1e308", "1e-300"]


# ------------------------------------------------------------------------------------------ the case table
def words(line):
    """Shell-like words with C escapes inside "..." (same rules as tests/contract/case_table.cpp); bytes."""
    out, cur, have, i = [], bytearray(), False, 0
    b = line
    while i < len(b):
        c = b[i]
        if c in b" \t":
            if have:
                out.append(bytes(cur)); cur = bytearray(); have = False
            i += 1
            continue
        have = True
        if c != ord('"'):
            cur.append(c); i += 1
            continue
        i += 1
        while True:
            if i >= len(b):
                raise ValueError("unterminated string")
            c = b[i]
            if c == ord('"'):
                i += 1
                break
            if c != ord("\\"):
                cur.append(c); i += 1
                continue
            e = b[i + 1]
            if e == ord("n"): cur += b"\n"; i += 2
            elif e == ord("t"): cur += b"\t"; i += 2
            elif e == ord("r"): cur += b"\r"; i += 2
            elif e == ord("0"): cur += b"\0"; i += 2
            elif e == ord("x"): cur.append(int(b[i + 2:i + 4], 16)); i += 4
            elif e in (ord("\\"), ord('"')): cur.append(e); i += 2
            else: cur += bytes([ord("\\"), e]); i += 2
    if have:
        out.append(bytes(cur))
    return out


def parse_table(path):
    files, cases = {}, []
    for number, raw in enumerate(path.read_bytes().split(b"\n"), 1):
        s = raw.lstrip()
        if not s or s.startswith(b"#"):
            continue
        w = words(raw)
        if w[0] == b"file":
            content, k = bytearray(), 2
            while k < len(w):
                if w[k] == b"repeat":
                    content += w[k + 2] * int(w[k + 1]); k += 3
                elif w[k] == b"source":
                    content += (ROOT / w[k + 1].decode()).read_bytes(); k += 2
                elif w[k] == b"random":
                    g = random.Random(int(w[k + 2])); content += bytes(g.getrandbits(8) for _ in range(int(w[k + 1]))); k += 3
                elif w[k] == b"file":
                    content += files[w[k + 1]]; k += 2
                else:
                    content += w[k]; k += 1
            files[w[1]] = bytes(content)
            continue
        c = {"line": number, "exits": [int(x) for x in w[1].split(b"|")], "regex": w[2], "not": None, "with": [],
             "expect": [], "special": {}, "timeout": None, "memlimit": 0, "plain": False, "source": "table"}
        k = 3
        while w[k] != b"--":
            key, _, value = w[k].partition(b"=")
            if key == b"with": c["with"] = [f for f in value.split(b",") if f]
            elif key == b"expect": c["expect"] = [f for f in value.split(b",") if f]
            elif key == b"not": c["not"] = value
            elif key in (b"chardev", b"fifo", b"dir"): c["special"][value] = key.decode()
            elif key == b"timeout": c["timeout"] = float(value)
            elif key == b"memlimit": c["memlimit"] = int(value)
            elif key == b"plain": c["plain"] = True
            k += 1
        c["args"] = w[k + 1:]
        c["name"] = f"cases.txt:{number}"
        cases.append(c)
    return files, cases


def base_case(name, args, exits, **kw):
    c = {"name": name, "exits": exits, "regex": b"", "not": None, "with": [], "expect": [], "special": {},
         "timeout": None, "memlimit": 0, "plain": False, "args": [a if isinstance(a, bytes) else a.encode() for a in args],
         "source": "generated", "files": {}}
    c.update(kw)
    return c


# -------------------------------------------------------------------------------------------- generators
def system_keys():
    text = (ROOT / "engine/amb/system_parameters.cpp").read_text()
    return re.findall(r'\{"(\w+)", &P::\w+', text)


def sweep_cases():
    out = []
    for key in system_keys():
        for v in SWEEP_VALUES:
            for with_out in (False, True):
                args = ["--json", "simulate", "--duration", "0.002", "--set", f"{key}={v}"]
                if with_out:
                    args += ["--out", "r.csv"]
                out.append(base_case(f"sweep {key}={v}{' --out r.csv' if with_out else ''}", args, [0, 3, 4],
                                     expect=[b"r.csv"] if with_out else [], sweep_key=key))
    return out


ODD_KINDS = ["fifo", "dir", "chardev", "dangling", "loop", "sparse"]


def odd_file_cases():
    plant = (ROOT / "resources/examples/appendix_c_plant.json").read_bytes()
    inputs = [
        (["lti", "--model"], []),
        (["figure", "bode", "--out", "o.svg", "--from"], []),
        (["figure", "timeseries", "--out", "o.svg", "--from"], []),
        (["simulate", "--duration", "0.002", "--system"], []),
        (["simulate", "--duration", "0.002", "--request"], []),
        (["simulate", "--duration", "0.002", "--excitation"], []),
        (["simulate", "--duration", "0.002", "--controller"], []),
    ]
    out = []
    for kind in ODD_KINDS:
        for prefix, _ in inputs:
            out.append(base_case(f"odd input {kind}: {' '.join(prefix)}", ["--json"] + prefix + ["in.json"], [3],
                                 odd={b"in.json": kind}, timeout=8, memlimit=4096 if kind == "sparse" else 0))
    outputs = [
        (["figure", "bode", "--from", "plant.json", "--out"], [".svg", ".pdf", ".png"]),
        (["figure", "orbit", "--from", "plant.json", "--out"], [".svg"]),
        (["simulate", "--duration", "0.002", "--out"], [".csv", ".mat"]),
        (["mu", "--benchmark", "appendix-c", "--out"], [".json"]),
    ]
    for kind in ["fifo", "dir", "chardev", "dangling", "loop"]:
        for prefix, exts in outputs:
            for ext in exts:
                name = ("dest" + ext).encode()
                # A symlink (dangling, or a loop) may be replaced by a complete file, or refused.
                link = kind in ("dangling", "loop")
                c = base_case(f"odd output {kind}: {' '.join(prefix)} dest{ext}", ["--json"] + prefix + [name],
                              [0, 3] if link else [3], odd={name: kind}, timeout=8, expect=[name] if link else [])
                c["extra_files"] = {b"plant.json": plant}
                out.append(c)
    return out


def memory_cases():
    big = [
        ["simulate", "--duration", "0.02", "--rate", "1"],
        ["simulate", "--duration", "0.02", "--rate", "0.1"],
        ["simulate", "--duration", "100000", "--rate", "1000000", "--out", "r.csv"],
        ["simulate", "--duration", "0.002", "--excitation", "white:amplitude=1e-6,f1=100,rate=1e10"],
        ["simulate", "--duration", "0.002", "--excitation", "sweep:amplitude=1e-6,duration=1e5"],
        ["simulate", "--duration", "0.002", "--excitation", "multisine:amplitude=1e-6,spacing=1e-300"],
        ["simulate", "--duration", "0.002", "--excitation", "prbs:amplitude=1e-6,duration=1e9"],
        ["simulate", "--duration", "0.002", "--excitation", "pink:amplitude=1e-6,duration=1e9"],
        ["simulate", "--duration", "0.002", "--excitation", "chirp:amplitude=1e-6,duration=1e12"],
        ["simulate", "--duration", "0.002", "--excitation", "multisine:amplitude=1e-6,f0=1e-9,f1=1e6,duration=1"],
    ]
    return [base_case("memory (ulimit -v 4 GB): " + " ".join(a), ["--json"] + a, [0, 2, 3], memlimit=4096, timeout=20,
                      regex=b"[0-9.]+ ?(GB|GiB|MB|MiB|bytes)|memory|estimat|rate|spacing|duration|no frequency bin|\"ok\":true")
            for a in big]


# ------------------------------------------------------------------------------------------------ running
def snapshot(d):
    snap = {}
    for dirpath, dirnames, filenames in os.walk(d, followlinks=False):
        for n in dirnames + filenames:
            p = os.path.join(dirpath, n)
            try:
                st = os.lstat(p)
            except OSError:
                continue
            key = os.path.relpath(os.fsencode(p), os.fsencode(d))
            h = None
            if stat.S_ISREG(st.st_mode) and st.st_size < (64 << 20):
                try:
                    with open(p, "rb") as f:
                        h = hash(f.read())
                except OSError:
                    pass
            snap[key] = (stat.S_IFMT(st.st_mode), st.st_size if stat.S_ISREG(st.st_mode) else 0, st.st_rdev, h)
    return snap


def make_odd(path, kind):
    p = os.fsencode(path)
    if kind == "fifo": os.mkfifo(p)
    elif kind == "dir": os.mkdir(p)
    elif kind == "chardev": os.mknod(p, 0o666 | stat.S_IFCHR, os.makedev(1, 3))
    elif kind == "dangling": os.symlink(b"nowhere-at-all", p)
    elif kind == "loop": os.symlink(os.path.basename(p), p)
    elif kind == "sparse":
        with open(p, "wb") as f:
            f.truncate(8 << 30)  # 8 GB of zeros, no blocks


def run(cli, case, work, default_timeout, extra_env=None, send=None):
    d = Path(work) / re.sub(r"[^A-Za-z0-9_.-]+", "_", case["name"])[:120]
    if d.exists():
        shutil.rmtree(d, ignore_errors=True)
    d.mkdir(parents=True)
    files = case.get("files") or {}
    for name in case["with"]:
        (Path(os.fsdecode(os.fsencode(str(d)) + b"/" + name))).write_bytes(files[name])
    for name, content in (case.get("extra_files") or {}).items():
        with open(os.fsencode(str(d)) + b"/" + name, "wb") as f:
            f.write(content)
    for name, kind in case["special"].items():
        make_odd(os.fsencode(str(d)) + b"/" + name, kind)
    for name, kind in (case.get("odd") or {}).items():
        make_odd(os.fsencode(str(d)) + b"/" + name, kind)
    before = snapshot(d)
    memlimit = case["memlimit"]

    def pre():
        os.setpgid(0, 0)
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
        if memlimit:
            resource.setrlimit(resource.RLIMIT_AS, (memlimit << 20, memlimit << 20))

    env = dict(os.environ, QT_QPA_PLATFORM="offscreen")
    env.pop("LD_PRELOAD", None)
    env.update(extra_env or {})
    timeout = case["timeout"] or default_timeout
    t0 = time.monotonic()
    p = subprocess.Popen([cli.encode()] + case["args"], cwd=d, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, preexec_fn=pre, env=env)
    hang = False
    try:
        if send:
            try:
                out, err = p.communicate(timeout=send[1])
            except subprocess.TimeoutExpired:
                p.send_signal(send[0])
                out, err = p.communicate(timeout=timeout)
        else:
            out, err = p.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        out, err = p.communicate()
        hang = True
    wall = time.monotonic() - t0
    after = snapshot(d)
    return d, p.returncode, out, err, hang, before, after, wall


def judge(case, rc, out, err, hang, before, after):
    """Problems as (class, text)."""
    probs = []
    if hang:
        return [("hang", "no exit within the timeout")]
    if rc < 0:
        probs.append(("crash", f"killed by signal {-rc} ({signal.Signals(-rc).name})"))
    elif rc not in case["exits"]:
        probs.append(("wrong exit code", f"expected {'|'.join(map(str, case['exits']))}, got {rc}"))
    want_json = b"--json" in case["args"] and not case["plain"]
    j = None
    if rc >= 0 and want_json:
        text = out[:-1] if out.endswith(b"\n") else out
        try:
            if b"\n" in text:
                raise ValueError("more than one line")
            j = json.loads(text.decode("utf-8", errors="strict"))
            if not isinstance(j, dict):
                raise ValueError("not an object")
            if j.get("ok") is not (rc == 0):
                raise ValueError(f'"ok" is {j.get("ok")!r} with exit {rc}')
            if rc != 0 and (j.get("exit_code") != rc or not isinstance(j.get("message"), str)):
                raise ValueError(f'"exit_code" {j.get("exit_code")!r} / message wrong with exit {rc}')
        except (ValueError, UnicodeDecodeError) as e:
            probs.append(("JSON-contract break", f"{e}: {out[:160]!r}"))
            j = None
    if rc >= 0 and not probs:
        msg = (j.get("message", "").encode("utf-8", "surrogateescape") if j and rc != 0 else
               (err if rc != 0 else out))
        if case["regex"] and not re.search(case["regex"], msg):
            probs.append(("bad message", f"{msg[:160]!r} does not match /{case['regex'].decode(errors='replace')}/"))
        if case["not"] and re.search(case["not"], msg):
            probs.append(("bad message", f"{msg[:160]!r} matches /{case['not'].decode(errors='replace')}/"))
        key = case.get("sweep_key")
        if key and rc == 3 and j and not any(k in j.get("message", "") for k in
                                             (key, key.replace("_", " "), key.removesuffix("_radius"))):
            probs.append(("bad message", f"exit 3 without naming {key}: {j.get('message', '')[:120]!r}"))
        if key and rc == 0 and j and (j.get("max_radial_m") is None or j.get("samples") in (None, 0)):
            probs.append(("wrong exit code", f"exit 0 with a non-finite or empty summary: {str(j)[:160]}"))
    ok = rc == 0 and not hang
    for path, e in after.items():
        if path in before:
            continue
        if ok and path in case["expect"] and b"/" not in path:
            continue
        probs.append(("file left behind", f"new {path!r}"))
    for path, e in before.items():
        if after.get(path) != e and not (ok and path in case["expect"]):
            probs.append(("file left behind", f"{path!r} changed or removed (was type {oct(e[0])})"))
    return probs


ORDER = ["crash", "hang", "file left behind", "wrong exit code", "JSON-contract break", "bad message"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cli", default=str(ROOT / "build/release/app/ambstudio-cli"))
    ap.add_argument("--work", default=str(ROOT / "build/probe-scratch"))
    ap.add_argument("--shim", default=str(ROOT / "build/release/tests/contract/libcontract_enospc_shim.so"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=10)
    ap.add_argument("--seed", type=int, default=10)
    ap.add_argument("--only", default="", help="run only the cases whose name starts with this")
    ap.add_argument("--json-report", default="", help="also write every case and its class to this file")
    a = ap.parse_args()
    cli = os.path.abspath(a.cli)
    if not os.access(cli, os.X_OK):
        sys.exit(f"no executable {cli}; build first (see tests/contract/README.md)")
    work = Path(a.work)
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)

    files, table = parse_table(ROOT / "tests/contract/cases.txt")
    for c in table:
        c["files"] = files
    cases = table + sweep_cases() + odd_file_cases() + memory_cases()
    if a.only:
        cases = [c for c in cases if c["name"].startswith(a.only)]
    print(f"{len(cases)} command-line cases, then signals and a full disk; {a.jobs} at a time", file=sys.stderr)

    results = []

    def one(c, **kw):
        d, rc, out, err, hang, before, after, wall = run(cli, c, work, a.timeout, **kw)
        probs = judge(c, rc, out, err, hang, before, after)
        cls = min((p[0] for p in probs), key=ORDER.index) if probs else "clean"
        return {"name": c["name"], "args": [x.decode("utf-8", "backslashreplace") for x in c["args"]], "class": cls,
                "problems": [f"{k}: {t}" for k, t in probs], "exit": rc, "wall_s": round(wall, 3),
                "message": (err.decode("utf-8", "backslashreplace").strip().splitlines() or [""])[-1][:200]}

    t0 = time.monotonic()
    with cf.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        for r in pool.map(one, cases):
            results.append(r)

    # Signals: seeded random times into long writes (sequential: timing matters).
    if not a.only or a.only.startswith("signal"):
        rng = random.Random(a.seed)
        for ext in ("csv", "mat"):
            for trial in range(6):
                sig = signal.SIGINT if trial % 2 == 0 else signal.SIGTERM
                # After main() installed the handlers (the shared libraries take about 0.1 s to load); a run
                # that finished first (exit 0) must have left its complete record.
                t = rng.uniform(0.3, 1.5)
                c = base_case(f"signal {sig.name} at {t:.3f} s into simulate --duration 5 --out r.{ext}",
                              ["--json", "simulate", "--duration", "5", "--out", f"r.{ext}"], [5, 0], timeout=30,
                              regex=b"cancel|\"ok\":true", expect=[f"r.{ext}".encode()])
                r = one(c, send=(sig, t))
                results.append(r)

    # A full disk, with the shim.
    if os.path.exists(a.shim) and (not a.only or a.only.startswith("full disk")):
        plant = (ROOT / "resources/examples/appendix_c_plant.json").read_bytes()
        writers = [(["figure", "bode", "--from", "plant.json", "--points", "20000", "--out", "o.svg"], "o.svg"),
                   (["figure", "bode", "--from", "plant.json", "--points", "20000", "--out", "o.pdf"], "o.pdf"),
                   (["figure", "bode", "--from", "plant.json", "--out", "o.png"], "o.png"),
                   (["simulate", "--duration", "0.05", "--out", "r.csv"], "r.csv"),
                   (["simulate", "--duration", "0.05", "--rate", "100000", "--out", "r.mat"], "r.mat"),
                   (["mu", "--benchmark", "appendix-c", "--out", "b.json"], "b.json")]
        for args, outname in writers:
            ref = base_case(f"full disk reference: {' '.join(args)}", ["--json"] + args, [0], timeout=30,
                            expect=[outname.encode()])
            ref["extra_files"] = {b"plant.json": plant}
            d, rc, *_ = run(cli, ref, work, a.timeout)
            size = (d / outname).stat().st_size if rc == 0 and (d / outname).exists() else 1 << 40
            for limit in (0, 1, 100, 4096, 65536, 300000):
                # A limit below the complete output's size must fail (3); at or above it, succeed.
                c = base_case(f"full disk {limit} B: {' '.join(args)}", ["--json"] + args, [3] if limit < size else [0],
                              timeout=30, expect=[] if limit < size else [outname.encode()])
                c["extra_files"] = {b"plant.json": plant}
                results.append(one(c, extra_env={"LD_PRELOAD": a.shim, "AMB_ENOSPC_AFTER": str(limit)}))
    elapsed = time.monotonic() - t0

    counts = {k: 0 for k in CLASSES}
    for r in results:
        counts[r["class"]] += 1
    print(f"\n{len(results)} cases in {elapsed:.0f} s")
    for k in CLASSES:
        print(f"  {k:22s} {counts[k]}")
    for k in ORDER:
        bad = [r for r in results if r["class"] == k]
        if not bad:
            continue
        print(f"\n== {k} ({len(bad)})")
        for r in bad:
            print(f"  {r['name']}: ambstudio-cli {' '.join(r['args'])}")
            for p in r["problems"]:
                print(f"      {p[:220]}")
    if a.json_report:
        Path(a.json_report).write_text(json.dumps({"counts": counts, "cases": results}, indent=1))
    return 0 if counts["clean"] == len(results) else 1


if __name__ == "__main__":
    sys.exit(main())
