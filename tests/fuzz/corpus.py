"""Generator of the broken-file corpus in ``tests/data/bad/<family>/`` (run once:
``python tests/fuzz/corpus.py``; the files are committed, the manifest ``EXPECTED.json`` beside
them maps each file to a regular expression its one error line must match: the field, key,
column or the encoding problem).

Families: ``vehicle-toml`` (singletrack TOML), ``benchmark-txt`` (BicycleParameters
``*Benchmark.txt``), ``cornering-toml`` (``kind = "cornering"``), ``trial`` (one folder per
broken trial: CSV, Parquet or metadata). Every mutation makes the file invalid for a reason the
readers must name.
"""

from __future__ import annotations

import io
import json
import re
import shutil
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
BAD = HERE.parent / "data" / "bad"
ENCODING = r"(?i)UTF-?8|byte-order mark|NUL byte"

BAD_VALUES = {  # TOML text of a value, and what kind of badness it is
    "string": '"abc"', "boolean": "true", "nan": "nan", "inf": "inf", "huge": "1e308",
    "array": "[1.0]",
}  # fmt: skip


def _field(key: str) -> str:
    return rf"'(?:[A-Za-z_]+\.)*{re.escape(key)}'|{re.escape(key)} "


def _encodings(text: str) -> dict[str, bytes]:
    raw = text.encode("utf-8")
    return {
        "latin1": (text + "# caf\u00e9\n").encode("latin-1"),
        "utf16": text.encode("utf-16"),
        "utf32": text.encode("utf-32"),
        "nul": raw[:40] + b"\x00\x00" + raw[40:],
        "binary": bytes(range(256)) * 4,
    }


def vehicle_toml() -> dict[str, tuple[bytes, str]]:
    from singletrack.vehicles import BENCHMARK_PARAMETER_NAMES, load_vehicle
    from singletrack.vehicles.io import write_toml

    tmp = BAD / "_base.toml"
    write_toml(load_vehicle("benchmark"), tmp)
    base = tmp.read_text(encoding="utf-8")
    tmp.unlink()
    out: dict[str, tuple[bytes, str]] = {}
    lines = base.splitlines()
    for key in BENCHMARK_PARAMETER_NAMES:
        idx = next(i for i, ln in enumerate(lines) if ln.startswith(f"{key} = "))
        for kind, value in BAD_VALUES.items():
            mutated = [*lines[:idx], f"{key} = {value}", *lines[idx + 1:]]
            out[f"{key}-{kind}.toml"] = ("\n".join(mutated).encode(), _field(key))
        missing = [*lines[:idx], *lines[idx + 1:]]
        out[f"{key}-missing.toml"] = ("\n".join(missing).encode(), _field(key))
    for kind, raw in _encodings(base).items():
        out[f"encoding-{kind}.toml"] = (raw, ENCODING)
    out["truncated.toml"] = (base[: len(base) // 2].rsplit("=", 1)[0].encode() + b"= ",
                             r"not valid TOML")  # fmt: skip
    out["unknown-top-key.toml"] = ((base + '\ncolour = "red"\n').encode(), r"colour")
    out["duplicate-key.toml"] = ((base.replace("[benchmark]", "[benchmark]\nw = 1.0\n", 1)
                                  ).encode(), r"not valid TOML")  # fmt: skip
    out["convention-z-up.toml"] = (base.replace('"meijaard2007"', '"iso8855"').encode(),
                                   _field("convention"))  # fmt: skip
    return out


def benchmark_txt() -> dict[str, tuple[bytes, str]]:
    from singletrack.vehicles import BENCHMARK_PARAMETER_NAMES, load_vehicle

    bike = load_vehicle("benchmark")
    lines = [f"{k} = {bike[k]!r}+/-0.0" for k in BENCHMARK_PARAMETER_NAMES]
    base = "\n".join(lines) + "\n"
    out: dict[str, tuple[bytes, str]] = {}
    bad = {"string": "abc", "nan": "nan", "inf": "inf", "huge": "1e308",
           "nan-uncertainty": "1.0+/-nan", "text-uncertainty": "1.0+/-abc",
           "negative-uncertainty": "1.0+/--0.5"}  # fmt: skip
    for n, key in enumerate(BENCHMARK_PARAMETER_NAMES):
        for kind, value in bad.items():
            mutated = [*lines[:n], f"{key} = {value}", *lines[n + 1:]]
            name = f"{key.capitalize()}{kind.title().replace('-', '')}Benchmark.txt"
            out[name] = (("\n".join(mutated) + "\n").encode(), _field(key))
    for kind, raw in _encodings(base.replace("w = ", 'w = ', 1)).items():
        if kind == "latin1":
            raw = (base + "# caf\u00e9\n").encode("latin-1")
        out[f"Encoding{kind.title()}Benchmark.txt"] = (raw, ENCODING)
    out["GarbageLineBenchmark.txt"] = ((base + "this is not a parameter\n").encode(),
                                       r"cannot parse")  # fmt: skip
    return out


def cornering_toml() -> dict[str, tuple[bytes, str]]:
    import tomli_w
    import tomllib

    from singletrack.vehicles.library import cornering_catalogue

    base_path = cornering_catalogue()["sharp-limebeer-tourer"]
    text = base_path.read_text(encoding="utf-8")
    data = tomllib.loads(text)
    out: dict[str, tuple[bytes, str]] = {}

    def put(name: str, doc: dict, expect: str) -> None:
        out[name] = (tomli_w.dumps(doc).encode(), expect)

    def mutated(path: tuple[str, ...], value: object) -> dict:
        doc = json.loads(json.dumps(data))
        t = doc
        for p in path[:-1]:
            t = t.setdefault(p, {})
        if value is _DELETE:
            del t[path[-1]]
        else:
            t[path[-1]] = value
        return doc

    put("tyres-string.toml", mutated(("tyres",), "abc"), _field("tyres"))
    put("upper-body-number.toml", mutated(("upper_body",), 5), _field("upper_body"))
    put("aero-string.toml", mutated(("aero",), "fast"), _field("aero"))
    for key in ("rear_crown_radius", "front_crown_radius"):
        for kind, value in (("string", "x"), ("negative", -0.1), ("huge", 1e308),
                            ("boolean", True)):  # fmt: skip
            put(f"{key}-{kind}.toml", mutated(("tyres", key), value), _field(key))
    for wheel in ("rear", "front"):
        put(f"tyre-{wheel}-unknown-law.toml", mutated(("tyres", wheel), "slick-9000"),
            r"slick-9000")  # fmt: skip
        put(f"tyre-{wheel}-number.toml", mutated(("tyres", wheel), 5), rf"tyres\.{wheel}")
        table = {"model": "linear", "c_alpha": 14.0, "c_gamma": 1.0}
        put(f"tyre-{wheel}-unknown-key.toml", mutated(("tyres", wheel), {**table, "grip": 1.0}),
            r"grip")  # fmt: skip
        put(f"tyre-{wheel}-stiffness-string.toml",
            mutated(("tyres", wheel), {**table, "longitudinal_stiffness": "abc"}),
            r"longitudinal_stiffness")  # fmt: skip
        put(f"tyre-{wheel}-model-number.toml", mutated(("tyres", wheel), {**table, "model": 3}),
            r"model")  # fmt: skip
    for section in ("upper_body", "aero"):
        for key in data.get(section, {}):
            for kind, value in (("string", "abc"), ("huge", 1e308), ("boolean", False)):
                put(f"{section}-{key}-{kind}.toml", mutated((section, key), value), _field(key))
        put(f"{section}-unknown-key.toml", mutated((section, "colour"), 1.0), r"colour")
    for key in list(data["benchmark"])[:25]:
        for kind, value in (("string", "abc"), ("huge", 1e308), ("boolean", True)):
            put(f"benchmark-{key}-{kind}.toml", mutated(("benchmark", key), value), _field(key))
    put("name-number.toml", mutated(("name",), 5), _field("name"))
    put("unknown-top-key.toml", mutated(("colour",), "red"), r"colour")
    put("no-benchmark.toml", mutated(("benchmark",), _DELETE), r"\[benchmark\]")
    for kind, raw in _encodings(text).items():
        out[f"encoding-{kind}.toml"] = (raw, ENCODING)
    return out


_DELETE = object()

_TRIAL_ROWS = 40


def _trial_base() -> tuple[str, str, bytes]:
    """A short valid trial: (CSV text, TOML text, Parquet bytes)."""
    import tomli_w  # noqa: F401

    from singletrack.trials.format import write_trial
    from singletrack.trials.synthetic import cain2012_protocol, synthetic_trial

    meta, u, lean = cain2012_protocol("1", (267.0, 508.0))[0]
    signals, _ = synthetic_trial(meta, u, lean, noise=0.0, tyres="roland", seed=0)
    short = {k: v[:_TRIAL_ROWS] for k, v in signals.items()}
    tmp = BAD / "_trial"
    sig, toml = write_trial(tmp / "t", meta, short, "csv")
    psig, _ = write_trial(tmp / "p", meta, short, "parquet")
    result = sig.read_text(encoding="utf-8"), toml.read_text(encoding="utf-8"), psig.read_bytes()
    shutil.rmtree(tmp)
    return result


def trials() -> dict[str, dict[str, tuple[bytes, str]]]:
    """folder name -> {file name -> bytes} and the expected regex under the key ``""``."""
    import pandas as pd

    from singletrack.trials.format import SIGNAL_COLUMNS

    csv, toml, parquet = _trial_base()
    out: dict[str, dict[str, tuple[bytes, str]]] = {}
    rows = csv.splitlines()
    header = rows[0].split(",")

    def case(name: str, files: dict[str, bytes], expect: str) -> None:
        out[name] = {k: (v, expect) for k, v in files.items()}

    def with_cell(col: str, value: str, row: int = 5) -> str:
        k = header.index(col)
        cells = rows[row].split(",")
        cells[k] = value
        return "\n".join([*rows[:row], ",".join(cells), *rows[row + 1:]]) + "\n"

    for col in SIGNAL_COLUMNS:
        k = header.index(col)
        dropped = "\n".join(",".join(c for j, c in enumerate(r.split(",")) if j != k)
                            for r in rows) + "\n"  # fmt: skip
        case(f"csv-missing-{col}", {"t.csv": dropped.encode(), "t.toml": toml.encode()}, col)
        for kind, value in (("nan", "nan"), ("text", "abc"), ("huge", "1e200"), ("empty", "")):
            case(f"csv-{kind}-{col}", {"t.csv": with_cell(col, value).encode(),
                                        "t.toml": toml.encode()}, col)  # fmt: skip
    case("csv-time-backwards", {"t.csv": with_cell("time", "0").encode(),
                                "t.toml": toml.encode()}, "time")  # fmt: skip
    case("csv-pulse-two", {"t.csv": with_cell("wheel_pulse", "2").encode(),
                           "t.toml": toml.encode()}, "wheel_pulse")  # fmt: skip
    case("csv-header-only", {"t.csv": (rows[0] + "\n").encode(), "t.toml": toml.encode()}, "time")
    case("csv-empty", {"t.csv": b"", "t.toml": toml.encode()}, r"t\.csv")
    for kind, raw in _encodings(csv).items():
        if kind == "latin1":
            raw = (csv + "0,caf\u00e9\n").encode("latin-1")
        case(f"csv-encoding-{kind}", {"t.csv": raw, "t.toml": toml.encode()}, r"t\.csv")
    case("parquet-truncated", {"t.parquet": parquet[: len(parquet) // 2],
                               "t.toml": toml.encode()}, r"t\.parquet")  # fmt: skip
    case("parquet-garbage", {"t.parquet": b"PAR1" + bytes(200), "t.toml": toml.encode()},
         r"t\.parquet")  # fmt: skip
    frame = pd.read_parquet(io.BytesIO(parquet))
    for col in ("steer_torque", "time"):
        buf = io.BytesIO()
        frame.assign(**{col: frame[col].astype(str)}).to_parquet(buf, index=False)
        case(f"parquet-text-{col}", {"t.parquet": buf.getvalue(), "t.toml": toml.encode()}, col)
    tlines = toml.splitlines()
    numeric = [ln.split(" = ")[0] for ln in tlines if re.match(r"^\w+ = [-0-9.]", ln)]
    for key in numeric:
        idx = next(i for i, ln in enumerate(tlines) if ln.startswith(f"{key} = "))
        for kind, value in (("text", '"abc"'), ("nan", "nan"), ("bool", "true")):
            doc = "\n".join([*tlines[:idx], f"{key} = {value}", *tlines[idx + 1:]]) + "\n"
            case(f"meta-{key}-{kind}", {"t.csv": csv.encode(), "t.toml": doc.encode()}, key)
        doc = "\n".join([*tlines[:idx], *tlines[idx + 1:]]) + "\n"
        case(f"meta-{key}-missing", {"t.csv": csv.encode(), "t.toml": doc.encode()}, key)
    for key, value in (("direction", '"up"'), ("lean_condition", '"sideways"'),
                       ("format", '"other/9"'), ("id", '""')):  # fmt: skip
        doc = re.sub(rf"^{key} = .*$", f"{key} = {value}", toml, count=1, flags=re.M)
        case(f"meta-{key}-bad", {"t.csv": csv.encode(), "t.toml": doc.encode()}, key)
    for kind, raw in _encodings(toml).items():
        if kind == "latin1":
            raw = (toml + "# caf\u00e9\n").encode("latin-1")
        case(f"meta-encoding-{kind}", {"t.csv": csv.encode(), "t.toml": raw}, r"t\.toml")
    case("meta-missing", {"t.csv": csv.encode()}, r"no t\.toml")
    case("signals-missing", {"t.toml": toml.encode()}, r"no t\.csv")
    case("both-signals", {"t.csv": csv.encode(), "t.parquet": parquet, "t.toml": toml.encode()},
         "both")  # fmt: skip
    case("empty-folder", {}, "no usable trial")
    return out


def write_all() -> None:
    for family, make in (("vehicle-toml", vehicle_toml), ("benchmark-txt", benchmark_txt),
                         ("cornering-toml", cornering_toml)):  # fmt: skip
        folder = BAD / family
        shutil.rmtree(folder, ignore_errors=True)
        folder.mkdir(parents=True)
        cases = make()
        for name, (raw, _) in cases.items():
            (folder / name).write_bytes(raw)
        (folder / "EXPECTED.json").write_text(
            json.dumps({k: v for k, (_, v) in sorted(cases.items())}, indent=1) + "\n",
            encoding="utf-8")
    folder = BAD / "trial"
    shutil.rmtree(folder, ignore_errors=True)
    folder.mkdir(parents=True)
    expected = {}
    for name, files in trials().items():
        (folder / name).mkdir()
        for fname, (raw, _) in files.items():
            (folder / name / fname).write_bytes(raw)
        expected[name] = next(iter(files.values()))[1] if files else "no usable trial"
    (folder / "EXPECTED.json").write_text(json.dumps(expected, indent=1, sort_keys=True) + "\n",
                                          encoding="utf-8")  # fmt: skip


if __name__ == "__main__":
    sys.path.insert(0, str(HERE.parents[1] / "src"))
    write_all()
