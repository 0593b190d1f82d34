#!/usr/bin/python3
"""Rewrites the run files under each DIR in today's format version (docs/formats.md).

usage: scripts/analysis/upgrade-run-files.py DIR... [--in-place [--backup]]

Finds history.jsonl, best.json and checkpoint.json (also NAME.history.jsonl and NAME.best.json, as
the ablation folders keep them) in every DIR and the folders below it, and converts each record
with scripts/lib/gs_formats.py, the scripts' one converter (the programs' is common/formats.cpp).
Only records of an older version are rewritten, as gaitswarm-master writes them (keys sorted;
history and checkpoint one line each, best.json indented by 2); a line or a file already in
today's version keeps its bytes, so a second run changes nothing.

Without --in-place it writes nothing: it lists the files it would rewrite with their versions and
exits 1 when there is any (0 when everything is current), so it also checks a folder. With
--in-place each file is replaced atomically (written whole beside it, then renamed over it) and no
backup is kept (the committed results are in git); --backup keeps the old file as FILE.bak.
A file it cannot convert (a newer version, another kind of record, a line that is no JSON) is
named with the reason, left as it is, and makes the exit status 2.
"""
import argparse
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "lib"))
import gs_formats  # noqa: E402  (scripts/lib: the run files' versions)

# file names and the kind of record they hold
KINDS = (("history.jsonl", gs_formats.HISTORY), ("best.json", gs_formats.BEST),
         ("checkpoint.json", gs_formats.CHECKPOINT))


def kind_of(name):
    for suffix, kind in KINDS:
        if name == suffix or name.endswith("." + suffix):
            return kind
    return None


def line_text(record):
    """One record as gaitswarm-master's nlohmann::json::dump() writes it: compact, keys sorted."""
    return json.dumps(record, sort_keys=True, separators=(",", ":"), ensure_ascii=False)


def converted(path, kind):
    """(old text, new text, the versions found, as "1, 2") of one file; the new text is the old one
    when every record is current. Raises ValueError (FormatError too) naming what is wrong."""
    with open(path, encoding="utf-8") as f:
        old = f.read()
    current = gs_formats.CURRENT[kind]
    found = set()
    if kind == gs_formats.HISTORY:
        lines = []
        for number, line in enumerate(old.splitlines(), 1):
            if not line.strip():
                continue
            where = f"{path} line {number}"
            try:
                record = json.loads(line)
            except ValueError as e:
                raise ValueError(f"{where}: not JSON ({e})") from None
            version = gs_formats.version_of(record, kind, where)
            found.add(version)
            lines.append(line if version == current else line_text(gs_formats.upgrade(record, kind, where)))
        new = "".join(line + "\n" for line in lines)
    else:
        try:
            record = json.loads(old)
        except ValueError as e:
            raise ValueError(f"{path}: not JSON ({e})") from None
        version = gs_formats.version_of(record, kind, path)
        found.add(version)
        record = gs_formats.upgrade(record, kind, path)
        if version == current:
            new = old
        elif kind == gs_formats.BEST:
            new = json.dumps(record, sort_keys=True, indent=2, ensure_ascii=False) + "\n"
        else:
            new = line_text(record) + "\n"
    if found == {current}:
        new = old  # nothing older: not even the line ends are touched
    return old, new, ", ".join(str(v) for v in sorted(found))


def write_atomically(path, text):
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def run_files(dirs):
    for d in dirs:
        if not os.path.isdir(d):
            sys.exit(f"upgrade-run-files: {d} is not a folder")
        for root, subdirs, names in os.walk(d):
            subdirs.sort()
            for name in sorted(names):
                kind = kind_of(name)
                if kind:
                    yield os.path.join(root, name), kind


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dirs", nargs="+", metavar="DIR", help="run folders, or folders that hold them")
    ap.add_argument("--in-place", action="store_true", help="rewrite the files (without it: only list them)")
    ap.add_argument("--backup", action="store_true", help="with --in-place: keep the old file as FILE.bak")
    a = ap.parse_args()
    if a.backup and not a.in_place:
        sys.exit("upgrade-run-files: --backup goes with --in-place")

    current, pending, failed = 0, [], []
    for path, kind in run_files(a.dirs):
        try:
            old, new, found = converted(path, kind)
        except (ValueError, OSError) as e:  # gs_formats.FormatError is a ValueError
            failed.append(str(e))
            print(f"cannot convert: {e}", file=sys.stderr)
            continue
        if old == new:
            current += 1
            continue
        pending.append(path)
        to = gs_formats.CURRENT[kind]
        if not a.in_place:
            print(f"would rewrite {path}: {gs_formats.NAMES[kind]} version {found} -> {to}")
            continue
        if a.backup:
            write_atomically(path + ".bak", old)
        write_atomically(path, new)
        print(f"rewrote {path}: {gs_formats.NAMES[kind]} version {found} -> {to}")

    done = "rewrote" if a.in_place else "would rewrite"
    print(f"upgrade-run-files: {done} {len(pending)} files, {current} already current, {len(failed)} not convertible"
          + ("" if a.in_place or not pending else "; nothing written (--in-place rewrites them)"))
    if failed:
        sys.exit(2)
    if pending and not a.in_place:
        sys.exit(1)


if __name__ == "__main__":
    main()
