"""The versions of gaitswarm's run files and trial results, converted on read: the scripts' one
reader of history.jsonl, best.json, checkpoint.json and `gaitswarm-agent trial --json` lines
(docs/formats.md has every version; common/formats.cpp is the programs' converter, and the two
convert alike: tests/scripts/gs_formats_test.py).

Every record carries "format": {"name": "gaitswarm.history", "version": 3}; one written before
that key is recognised by what it holds. upgrade() returns a record in today's version, or
raises FormatError naming the file, its version and the versions read (a newer version, another
kind of record). The read_* helpers read whole files that way.
"""
import json
import os

HISTORY, BEST, CHECKPOINT, TRIAL = "history", "best", "checkpoint", "trial"
NAMES = {HISTORY: "gaitswarm.history", BEST: "gaitswarm.best", CHECKPOINT: "gaitswarm.checkpoint",
         TRIAL: "gaitswarm.trial"}
CURRENT = {HISTORY: 3, BEST: 3, CHECKPOINT: 3, TRIAL: 2}


class FormatError(ValueError):
    """A record this reader cannot convert: the message names where it is, its version and what is read."""


def format_of(kind):
    """The "format" object of `kind` at its current version."""
    return {"name": NAMES[kind], "version": CURRENT[kind]}


def _accepted(kind):
    return f"this program reads {NAMES[kind]} versions 1-{CURRENT[kind]}"


def version_of(record, kind, where):
    """The version of `record`: its "format" key's, or for a record from before that key, the one
    its keys give. Raises FormatError when it is not a record of `kind`."""
    name = NAMES[kind]
    if not isinstance(record, dict):
        raise FormatError(f"{where}: not a {name} record (not a JSON object)")
    if "format" in record:
        f = record["format"]
        if (not isinstance(f, dict) or not isinstance(f.get("name"), str) or not isinstance(f.get("version"), int)
                or isinstance(f.get("version"), bool) or f["version"] < 1):
            raise FormatError(f"{where}: its \"format\" is not {{\"name\": ..., \"version\": N}}: {json.dumps(f)}")
        if f["name"] != name:
            raise FormatError(f"{where}: a {f['name']} record, not {name} ({_accepted(kind)})")
        return f["version"]
    # before the format key: what the record holds
    if kind == HISTORY and isinstance(record.get("round"), int):
        return 2 if "sense" in record else 1
    if kind == BEST and isinstance(record.get("position"), list):
        return 2 if "sense" in record else 1
    if kind == CHECKPOINT and isinstance(record.get("version"), int) and record["version"] >= 1:
        return record["version"]
    if kind == TRIAL and "F" in record:
        return 1
    raise FormatError(f"{where}: not a {name} record (no \"format\" key, and not one written before it)")


def _negated(v):
    return -v if isinstance(v, (int, float)) and not isinstance(v, bool) else v


def _name_sense(r, walk):
    r["quantity"] = "F" if walk else "f"
    r["sense"] = "maximised" if walk else "minimised"


def _history_1_to_2(h):
    # version 1: the swarm core's minimised values (a walk's -F, with gbest_F = -gbest_fitness)
    walk = "gbest_F" in h
    _name_sense(h, walk)
    if walk:
        h["gbest_fitness"] = _negated(h.get("gbest_fitness"))
        h["gbest_F"] = h["gbest_fitness"]
        if isinstance(h.get("lbest_fitness"), list):
            h["lbest_fitness"] = [_negated(f) for f in h["lbest_fitness"]]
    h.setdefault("out_of_range", None)  # not counted then
    h.setdefault("positions", None)


def _history_2_to_3(h):
    h.setdefault("failed", 0)
    h.setdefault("failed_total", 0)
    h.setdefault("wall_time", None)


def _best_1_to_2(b):
    # version 1: a walk's F beside "minimised" (-F); no sense
    _name_sense(b, "gait" in b or "minimised" in b)
    b.pop("minimised", None)
    b.setdefault("out_of_range", None)


def _best_2_to_3(b):
    b.setdefault("failed", 0)
    b.setdefault("algorithm", None)


def _checkpoint_1_to_2(c):
    # version 1: gbest's and best's fitness minimised
    walk = bool(c.get("walk", False))
    _name_sense(c, walk)
    if walk:
        for key in ("gbest", "best"):
            if isinstance(c.get(key), dict) and "fitness" in c[key]:
                c[key]["fitness"] = _negated(c[key]["fitness"])
    c["version"] = 2


def _checkpoint_2_to_3(c, where):
    c.pop("version", None)
    if isinstance(c.get("history_line"), dict):
        c["history_line"] = upgrade(c["history_line"], HISTORY, f"{where} (its history_line)")


def upgrade(record, kind, where):
    """`record` (a dict, not changed) converted to today's version of `kind`, with today's format
    key; a current record comes back as it is. Raises FormatError naming `where`, the version and
    the versions read, for a newer version or a record not of `kind`."""
    version = version_of(record, kind, where)
    if version > CURRENT[kind]:
        raise FormatError(f"{where}: {NAMES[kind]} version {version} is newer than {_accepted(kind)} "
                          "(written by a newer gaitswarm?)")
    if version == CURRENT[kind]:
        return record
    r = json.loads(json.dumps(record))
    if kind == HISTORY:
        if version <= 1:
            _history_1_to_2(r)
        _history_2_to_3(r)
    elif kind == BEST:
        if version <= 1:
            _best_1_to_2(r)
        _best_2_to_3(r)
    elif kind == CHECKPOINT:
        if version <= 1:
            _checkpoint_1_to_2(r)
        _checkpoint_2_to_3(r, where)
    r["format"] = format_of(kind)
    return r


# ---- whole files ----------------------------------------------------------------------------------

def _where(path_or_dir, name):
    return os.path.join(path_or_dir, name) if os.path.isdir(path_or_dir) else path_or_dir


def read_history(path):
    """The lines of a history.jsonl (a run folder or the file's path) in today's version. Raises
    FormatError for a line of another kind or a newer version, ValueError for a line that is no JSON."""
    path = _where(path, "history.jsonl")
    rows = []
    with open(path) as f:
        for number, line in enumerate(f, 1):
            line = line.strip()
            if not line:
                continue
            try:
                record = json.loads(line)
            except ValueError as e:
                raise ValueError(f"{path} line {number}: not JSON ({e})") from None
            rows.append(upgrade(record, HISTORY, f"{path} line {number}"))
    return rows


def read_record(path, kind):
    """One JSON file of `kind` (best.json, checkpoint.json) in today's version."""
    with open(path) as f:
        return upgrade(json.load(f), kind, path)


def read_best(path):
    """best.json (a run folder or the file's path) in today's version."""
    return read_record(_where(path, "best.json"), BEST)


def trial(record, where="gaitswarm-agent trial --json"):
    """One trial result (a parsed line of `gaitswarm-agent trial --json`) in today's version."""
    return upgrade(record, TRIAL, where)
