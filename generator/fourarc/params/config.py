"""Reading inputs: TOML config files, ``name=value`` overrides, CLI flags.

All keys are the schema's names (:mod:`fourarc.params.schema`); nothing read
here is evaluated as code.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Collection, Iterable, Mapping
from pathlib import Path
from typing import Any

from .schema import BY_NAME, Inputs, ParamError, check_value, parse_text, unknown_key_error, validate

MAX_CONFIG_BYTES = 64 * 1024

#: The default design's name: ``examples/robot_joint_40.toml`` holds exactly the
#: schema's defaults (a test keeps them equal), so no file is needed to use it.
DEFAULT_DESIGN = "robot_joint_40"


def read_config(path: str | Path, accepts: Collection[str] = BY_NAME, kind: str = "design file") -> dict[str, Any]:
    """Parse a flat TOML file of parameters (a design file; ``accepts``: the names allowed in it) into
    ``{name: value}``, each value type- and range-checked alone, an error naming the file and the key
    (the rules between values are checked later, by :func:`fourarc.params.schema.validate`)."""
    path = Path(path)
    if path.is_dir():
        raise ParamError("config", f"{str(path)[:120]} is a directory; give a {kind} (.toml) in it")
    if not path.is_file():
        raise ParamError("config", f"no such file: {str(path)[:120]}")
    size = path.stat().st_size
    if size > MAX_CONFIG_BYTES:
        raise ParamError("config", f"{path.name} is {size} bytes; a {kind} is at most {MAX_CONFIG_BYTES}")
    import tomllib  # only a design file needs the parser (the default design reads none)

    try:
        data = tomllib.loads(path.read_text(encoding="utf-8-sig"))  # editors may start UTF-8 with a BOM
    except UnicodeDecodeError:
        raise ParamError("config", f"{path.name} is not UTF-8 text") from None
    except OSError as err:
        raise ParamError("config", f"cannot read {path.name}: {err.strerror or err}") from None
    except tomllib.TOMLDecodeError as err:
        raise ParamError("config", f"{path.name} is not valid TOML ({str(err).splitlines()[0]})") from None
    for key, value in data.items():
        if isinstance(value, dict) and key not in BY_NAME:
            raise ParamError(key, f"[{key}] is a table; a {kind} is flat: no [sections], "
                             f"one name = value per line ({path.name})")
        if key in BY_NAME and key not in accepts:
            raise ParamError(key, f"not a print-calibration parameter, so not allowed in the {kind} "
                             f"{path.name} (put it in the design file)")
        if key not in BY_NAME:
            raise unknown_key_error(key, f"the {kind} {path.name}" if kind != "design file" else path.name, accepts)
        if isinstance(value, (dict, list)):
            raise ParamError(key, f"expected a single value in {path.name}, got a {type(value).__name__}")
        try:
            check_value(BY_NAME[key], value)
        except ParamError as err:
            raise ParamError(key, f"{err.reason} (in {path.name})") from None
    return data


def parse_sets(items: Iterable[str]) -> dict[str, Any]:
    """Turn ``["zc=74", "tooth=cycloid"]`` into typed values."""
    out: dict[str, Any] = {}
    for item in items:
        name, sep, text = item.partition("=")
        name = name.strip()
        if not sep:
            raise ParamError(name or "--set", "expected name=value")
        if name not in BY_NAME:
            raise unknown_key_error(name, "--set")
        out[name] = parse_text(BY_NAME[name], text)
    return out


#: What a printer profile (``--printer FILE.toml``) may hold: the values a maker calibrates for one
#: printer (tooth clearances, the sliding, shaft, hole and bearing fits, tip rounding, layers, bed),
#: under the schema's names. Anything about the drive itself belongs in the design file.
PRINTER_PARAMS: frozenset[str] = frozenset({
    "clearance", "flank_clearance", "tip_clearance", "cam_fit", "tip_radius", "root_fillet",
    "shaft_fit", "bearing_fit", "race_clearance", "ball_fit", "tap_hole", "output_bolt_hole", "housing_bolt_hole",
    "mount_bolt_hole", "nema_hole", "pilot_diameter", "layer_height", "bed_size",
})

#: Where a value came from, in the order later ones override earlier ones.
SOURCES = ("default", "design file", "printer", "command line")


def read_printer(path: str | Path) -> dict[str, Any]:
    """Parse a printer profile: a flat TOML file of :data:`PRINTER_PARAMS` only, each value checked."""
    try:
        return read_config(path, PRINTER_PARAMS, "printer profile")
    except ParamError as err:
        if err.param != "config":
            raise
        raise ParamError("printer", err.reason) from None


def layered(config: str | Path | None = None, overrides: Mapping[str, Any] | None = None,
            printer: str | Path | None = None) -> tuple[dict[str, Any], dict[str, str]]:
    """The given values (defaults left out) and each parameter's source (:data:`SOURCES`), later winning:
    the design file, then the printer profile, then overrides (``--set`` and flags)."""
    values: dict[str, Any] = {}
    sources = {name: SOURCES[0] for name in BY_NAME}
    layers = ((SOURCES[1], read_config(config) if config is not None else {}),
              (SOURCES[2], read_printer(printer) if printer is not None else {}),
              (SOURCES[3], dict(overrides or {})))
    for source, layer in layers:
        values.update(layer)
        sources.update(dict.fromkeys(layer, source))
    for split in ("flank_clearance", "tip_clearance"):  # unset, they take clearance's value (split_clearances)
        if values.get(split) is None and sources["clearance"] != SOURCES[0]:
            sources[split] = f"{sources['clearance']} (via clearance)"
    return values, sources


def resolve(config: str | Path | None = None, overrides: Mapping[str, Any] | None = None,
            printer: str | Path | None = None) -> Inputs:
    """Schema defaults, then the config file, then the printer profile, then overrides; validated."""
    return validate(layered(config, overrides, printer)[0])


#: Hex digits of the hash in a changed design's name: only to keep two changed designs apart.
NAME_HASH = 4


def design_name(config: str | Path | None, overrides: Mapping[str, Any] | None = None,
                printer: str | Path | None = None) -> str:
    """The design's name, a folder name a person can read: the config file's stem (or the default
    design's), then the printer profile's stem, then, when the profile or ``overrides`` change any
    value, a short hash of those values, so a changed design never takes the unchanged one's folder
    (``robot_joint_40-prusa_mk4-3f2a``, ``robot_joint_40-9c01``)."""
    stem = Path(config).stem if config is not None else DEFAULT_DESIGN
    changed = {**(read_printer(printer) if printer is not None else {}), **(overrides or {})}
    if not changed:
        return stem
    canonical = json.dumps(sorted(changed.items()), default=str)
    words = [stem, *([Path(printer).stem] if printer is not None else []),
             hashlib.sha256(canonical.encode()).hexdigest()[:NAME_HASH]]
    return "-".join(words)


def changed_values(overrides: Mapping[str, Any] | None = None, printer: str | Path | None = None) -> list[dict[str, Any]]:
    """What the printer profile and the command line changed, for ``design.json``'s ``overrides``:
    one ``{name, value, from}`` per parameter, the winning source (the command line over the profile)."""
    profile = read_printer(printer) if printer is not None else {}
    where = {**dict.fromkeys(profile, f"printer profile {Path(printer).name}" if printer is not None else ""),
             **dict.fromkeys(overrides or {}, "command line")}
    values = {**profile, **(overrides or {})}
    return [{"name": n, "value": values[n], "from": where[n]} for n in sorted(values)]
