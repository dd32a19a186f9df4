"""Case files: TOML -> validated, SI-valued objects (DESIGN.md section 2 and 5).

A case file describes a vehicle, a flight condition and a study. Every value is checked before any
computation starts; a bad file raises :class:`CaseError`, whose one-line message names the file,
the key path (``vehicle.inlet.ramp_angles[1]``), the bad value and what is allowed. Unknown keys
are errors with a did-you-mean suggestion.

Numbers are SI (angles in rad). A string ``"<number> <unit>"`` such as ``"27 km"`` or ``"5 deg"``
is converted with OpenMDAO's unit system (``openmdao.utils.units``). The format, with every key,
default and unit, is documented in ``docs/case-files.md``; :func:`schema_markdown` generates the
key tables there from the schema, so the two cannot drift apart.

This module is the generic part: the loader, the :class:`Case`, the optimisation-problem and
driver tables, and the registry lookup. The common sections and the :class:`Field` type are in
:mod:`astpe_mdao.schema`; each study's sections, inputs, outputs and checks are in its module of
:mod:`astpe_mdao.studies`.
"""

import datetime as _dt
import difflib
import math
import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from types import SimpleNamespace

from openmdao.utils.units import convert_units, is_compatible, valid_units

from astpe_mdao import studies
from astpe_mdao.schema import (
    ATMOSPHERE_SECTION,
    CASE_SECTION,
    DRIVER_SECTION,
    DRIVER_TABLES,
    DRIVERS,
    FLIGHT_SECTION,
    OPTIMIZERS,
    OUTPUT_SECTION,
    REQUIRED,
    CaseError,
    Field,
    fmt_value,
)

__all__ = ["CaseError", "Field", "Case", "load_case", "loads_case", "STUDIES", "SCHEMA",
           "DRIVERS", "OPTIMIZERS", "schema_markdown", "studies_markdown"]

#: The registered study names, in their documented order.
STUDIES = tuple(s.name for s in studies.all_studies())


def _assemble_schema():
    """The whole schema: the common sections, every study's [vehicle.*] sections and its own
    top-level sections. A section shared by several studies is one dict."""
    vehicle, own = {}, {}
    for s in studies.all_studies():
        for target, secs in ((vehicle, s.vehicle_sections), (own, s.sections)):
            for name, sec in secs.items():
                if target.setdefault(name, sec) is not sec:
                    raise TypeError(f"study {s.name!r}: section {name!r} differs from another "
                                    "study's section of that name")
    case_sec = dict(CASE_SECTION)
    case_sec["study"] = Field("str", CASE_SECTION["study"].doc, REQUIRED, choices=STUDIES)
    return {"case": case_sec, "flight": FLIGHT_SECTION, "atmosphere": ATMOSPHERE_SECTION,
            "vehicle": vehicle, **own, "driver": DRIVER_SECTION, "output": OUTPUT_SECTION}


#: The schema: section -> key -> Field (or nested section). Defaults are documented values.
SCHEMA = _assemble_schema()


def _study_sections(definition):
    """Top-level sections a study reads: the common ones, [flight] and [atmosphere] if it has a
    freestream, [vehicle] and its own."""
    common = ("case", "vehicle", "driver", "output")
    free = ("flight", "atmosphere") if definition.freestream else ()
    return set(common) | set(free) | set(definition.sections)


_UNIT_RE = re.compile(
    r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([A-Za-z_][\w*/^().\- ]*)?$"
)


class _Loader:
    def __init__(self, path):
        self.path = path

    def err(self, key, value, allowed):
        return CaseError(self.path, key, value, allowed)

    def number(self, key, raw, f):
        if isinstance(raw, bool) or not isinstance(raw, int | float | str):
            raise self.err(key, raw, f.describe_bounds())
        if isinstance(raw, str):
            if f.kind != "quantity":
                raise self.err(key, raw, f.describe_bounds())
            value = self.quantity(key, raw, f)
        else:
            try:
                value = float(raw)
            except OverflowError:
                raise self.err(key, raw, f.describe_bounds()) from None
        if not math.isfinite(value):
            raise self.err(key, raw, "must be finite: " + f.describe_bounds())
        if f.kind == "int":
            if isinstance(raw, float) and not raw.is_integer():
                raise self.err(key, raw, f.describe_bounds())
            value = int(value)
        lo_bad = f.lo is not None and (value <= f.lo if f.lo_open else value < f.lo)
        hi_bad = f.hi is not None and (value >= f.hi if f.hi_open else value > f.hi)
        if lo_bad or hi_bad:
            raise self.err(key, raw, "must be " + f.describe_bounds())
        return value

    def quantity(self, key, raw, f):
        m = _UNIT_RE.match(raw)
        if not m or len(raw) > 80 or re.search(r"\*\*\s*[-+]?\d{3,}", raw):
            raise self.err(key, raw, f.describe_bounds())
        value = float(m.group(1))
        unit = (m.group(2) or "").strip()
        if not unit:
            return value
        si = f.units or ""
        try:
            ok = valid_units(unit) and (is_compatible(unit, si) if si else False)
            if ok:
                value = convert_units(value, unit, si)
        except Exception:  # openmdao's unit parser raises several types for malformed units
            ok = False
        if not ok:
            what = f"a unit compatible with {si}" if si else "no unit (dimensionless)"
            raise self.err(key, raw, f"unit '{unit}' is not {what}: {f.describe_bounds()}")
        return float(value)

    def scalar(self, key, raw, f):
        if f.kind in ("quantity", "float", "int"):
            return self.number(key, raw, f)
        if f.kind == "str":
            if not isinstance(raw, str) or len(raw) > 2000:
                raise self.err(key, raw, f.describe_bounds())
            if f.choices and raw not in f.choices:
                hint = difflib.get_close_matches(raw, f.choices, n=1)
                extra = f" (did you mean '{hint[0]}'?)" if hint else ""
                raise self.err(key, raw, f.describe_bounds() + extra)
            return raw
        if f.kind == "bool":
            if not isinstance(raw, bool):
                raise self.err(key, raw, f.describe_bounds())
            return raw
        if f.kind == "datetime":
            if isinstance(raw, _dt.datetime):
                return raw.replace(tzinfo=None)
            if isinstance(raw, str):
                try:
                    return _dt.datetime.fromisoformat(raw).replace(tzinfo=None)
                except ValueError:
                    pass
            raise self.err(key, raw, f.describe_bounds())
        raise AssertionError(f.kind)  # schema error, not user input

    def value(self, key, raw, f):
        if not f.array:
            return self.scalar(key, raw, f)
        if not isinstance(raw, list) or not (f.min_len <= len(raw) <= f.max_len):
            raise self.err(key, raw, f.describe_bounds())
        return [self.scalar(f"{key}[{i}]", r, f) for i, r in enumerate(raw)]

    def section(self, prefix, raw, schema, extra=()):
        if not isinstance(raw, dict):
            raise self.err(prefix, raw, "must be a table")
        out = {}
        for k in raw:
            if k not in schema and k not in extra:
                names = list(schema) + list(extra)
                hint = difflib.get_close_matches(k, names, n=1)
                extra_txt = f"; did you mean '{hint[0]}'?" if hint else ""
                full = f"{prefix}.{k}" if prefix else k
                raise self.err(full, None, f"unknown key (allowed: {', '.join(names)}){extra_txt}")
        for k, spec in schema.items():
            full = f"{prefix}.{k}" if prefix else k
            if isinstance(spec, dict):
                extra_keys = tuple(DRIVER_TABLES) if full == "driver" else ()
                out[k] = self.section(full, raw.get(k, {}), spec, extra=extra_keys)
            elif k in raw:
                out[k] = self.value(full, raw[k], spec)
            elif spec.default is REQUIRED:
                raise self.err(full, None, f"is required: {spec.describe_bounds()}")
            elif spec.default is None:
                out[k] = None
            else:
                out[k] = (
                    self.value(full, spec.default, spec) if spec.kind != "str" else spec.default
                )
        return out


def _namespace(d):
    """Sections become attribute namespaces; ``driver.factors`` stays a dict of variable names."""
    return SimpleNamespace(
        **{k: _namespace(v) if isinstance(v, dict) and k != "factors" else v for k, v in d.items()}
    )


@dataclass
class Case:
    """A validated case: every value in SI units (angles in rad).

    Attributes
    ----------
    path : Path
        The case file.
    name, study, description : str
        From ``[case]``; ``name`` defaults to the file stem.
    definition : astpe_mdao.studies.Study
        The registered study of ``study``: its inputs, outputs, model, analyses and plots.
    data : dict
        Every section as plain nested dicts (for the summary and the recorder metadata).
    sections : dict
        Every section but ``[case]`` as an attribute namespace; ``case.flight.mach``,
        ``case.vehicle.inlet.ramp_angles``, ``case.analysis.trim`` read them (a section the
        study does not read is empty).
    """

    path: Path
    name: str
    study: str
    description: str
    definition: object = field(repr=False)
    data: dict = field(repr=False)
    sections: dict = field(repr=False)

    def __getattr__(self, name):
        sections = self.__dict__.get("sections")
        if sections is not None and name in sections:
            return sections[name]
        raise AttributeError(f"{type(self).__name__} has no attribute or section {name!r}")

    def atmosphere_options(self):
        """Keyword arguments of :func:`astpe_mdao.atmosphere.atmosphere` and the ``Atmosphere``
        component (space weather, date, latitude and longitude in deg)."""
        atm = self.atmosphere
        return {
            "f107": atm.f107,
            "f107a": atm.f107a,
            "ap": atm.ap,
            "date": atm.date.isoformat(),
            "lat": math.degrees(atm.latitude),
            "lon": math.degrees(atm.longitude),
        }


def load_case(path):
    """Read and validate a case file.

    Parameters
    ----------
    path : str or Path
        The TOML file.

    Returns
    -------
    Case

    Raises
    ------
    CaseError
        Anything wrong with the file: unreadable, bad TOML, unknown or missing keys, bad values,
        or a design that is infeasible before any computation (e.g. ramps that cannot put their
        shocks on the lip).
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise CaseError(
            path, "", None, f"cannot read the case file ({exc.__class__.__name__}: {exc})"
        ) from None
    return loads_case(text, path)


def loads_case(text, path="<string>"):
    """Validate a case given as TOML text; ``path`` is used in error messages only."""
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise CaseError(path, "", None, f"invalid TOML: {exc}") from None
    except (ValueError, RecursionError) as exc:  # e.g. deeply nested arrays
        raise CaseError(path, "", None, f"invalid TOML: {exc}") from None
    ld = _Loader(path)
    case_sec = ld.section("case", raw.get("case", {}), SCHEMA["case"])
    definition = studies.get(case_sec["study"])
    used = tuple(definition.vehicle_sections)
    veh = raw.get("vehicle", {})
    if isinstance(veh, dict):
        for k in veh:
            if k in SCHEMA["vehicle"] and k not in used:
                raise ld.err(
                    f"vehicle.{k}",
                    None,
                    f"section not used by study '{case_sec['study']}' "
                    f"(it reads: {', '.join('vehicle.' + u for u in used)})",
                )
    schema = dict(SCHEMA)
    schema["vehicle"] = {k: v for k, v in SCHEMA["vehicle"].items() if k in used}
    unused = [sec for sec in SCHEMA if sec not in _study_sections(definition)]
    for sec in unused:
        if sec in raw:
            raise ld.err(sec, None, f"section not used by study '{case_sec['study']}'")
        del schema[sec]
    raw, where = _problem_sections(ld, raw)
    data = ld.section("", raw, schema, extra=tuple(PROBLEM_SECTIONS))
    data["driver"].update(_driver_tables(ld, raw.get("driver", {}), data, where))
    if not data["case"]["name"]:
        data["case"]["name"] = Path(str(path)).stem if path != "<string>" else "case"
    if not re.fullmatch(r"[A-Za-z0-9_.\-]{1,80}", data["case"]["name"]):
        raise ld.err(
            "case.name",
            data["case"]["name"],
            "1 to 80 letters, digits, '_', '-' or '.' (it names the output folder)",
        )
    definition.check(ld, data)
    for sec in unused:
        data[sec] = {}
    return Case(
        path=Path(str(path)),
        name=data["case"]["name"],
        study=data["case"]["study"],
        description=data["case"]["description"],
        definition=definition,
        data=data,
        sections={k: _namespace(v) for k, v in data.items() if k != "case"},
    )


#: Top-level optimisation-problem sections: section -> the [driver] key it stands for.
PROBLEM_SECTIONS = {"design_variables": "design_vars", "constraints": "constraints",
                    "objective": "objective"}


def _problem_sections(ld, raw):
    """Map the top-level ``[[design_variables]]``, ``[[constraints]]`` and ``[objective]``
    sections onto ``[driver]`` (the equivalent ``[[driver.design_vars]]``,
    ``[[driver.constraints]]``, ``driver.objective`` and ``driver.maximize``).

    Returns the raw document to validate and ``where``: driver key -> the key to name in error
    messages.
    """
    where = {"design_vars": "driver.design_vars", "constraints": "driver.constraints",
             "objective": "driver.objective"}
    present = [k for k in PROBLEM_SECTIONS if k in raw]
    if not present:
        return raw, where
    raw = dict(raw)
    drv = raw.get("driver", {})
    if not isinstance(drv, dict):
        raise ld.err("driver", drv, "must be a table")
    drv = dict(drv)
    for sec in present:
        key = PROBLEM_SECTIONS[sec]
        clash = [k for k in ((key, "maximize") if sec == "objective" else (key,)) if k in drv]
        if clash:
            raise ld.err(
                sec, None,
                f"given twice: as [{sec}] and as driver.{clash[0]}; keep one of the two forms",
            )
        value = raw.pop(sec)
        if sec == "objective":
            if not isinstance(value, dict):
                raise ld.err("objective", value, "must be a table: name = '<output>', maximize")
            for k in value:
                if k not in ("name", "maximize"):
                    raise ld.err(f"objective.{k}", None, "unknown key (allowed: name, maximize)")
            if "name" not in value:
                raise ld.err("objective.name", None, "is required: a study output")
            drv["objective"] = value["name"]
            if "maximize" in value:
                if not isinstance(value["maximize"], bool):
                    raise ld.err("objective.maximize", value["maximize"], "true or false")
                drv["maximize"] = value["maximize"]
            where["objective"] = "objective.name"
        else:
            drv[key] = value
            where[key] = sec
    raw["driver"] = drv
    return raw, where


class _Names:
    """Checks that a driver table names a study input or output of this case's model."""

    def __init__(self, ld, definition, data):
        self.ld, self.inputs, self.outputs = ld, definition.inputs, definition.outputs
        self.missing = definition.unavailable_inputs(data)

    def __call__(self, key, name, table, what):
        if not isinstance(name, str) or name not in table:
            hint = difflib.get_close_matches(name, table, n=1) if isinstance(name, str) else []
            extra = f"; did you mean '{hint[0]}'?" if hint else ""
            raise self.ld.err(key, name, f"must be {what}: {', '.join(table)}{extra}")
        if table is self.inputs and name in self.missing:
            raise self.ld.err(key, name,
                              f"is not an input of this case's model: {self.missing[name]}")
        return name


def _factors(ld, raw, names):
    """[driver.factors]: study input = list of levels (scalars only)."""
    out = {}
    factors = raw.get("factors", {})
    if not isinstance(factors, dict):
        raise ld.err("driver.factors", factors, "must be a table: variable = [values]")
    for name, levels in factors.items():
        key = f"driver.factors.{name}"
        names(key, name, names.inputs, "a study input")
        f = names.inputs[name][1]
        if f.array:
            raise ld.err(
                key,
                None,
                "array inputs cannot be DOE factors; use driver.type = "
                "'optimize' or several case files",
            )
        if not isinstance(levels, list) or not 1 <= len(levels) <= 1000:
            raise ld.err(
                key, levels, f"must be a list of 1 to 1000 values, each {f.describe_bounds()}"
            )
        out[name] = [ld.scalar(f"{key}[{i}]", v, f) for i, v in enumerate(levels)]
    return out


def _problem_entry(ld, key, item, tname, names):
    """One table of [[driver.design_vars]] or [[driver.constraints]], validated."""
    if not isinstance(item, dict):
        raise ld.err(key, item, "must be a table")
    allowed = ("name", "lower", "upper") + (("equals",) if tname == "constraints" else ())
    for k in item:
        if k not in allowed:
            hint = difflib.get_close_matches(k, allowed, n=1)
            extra = f"; did you mean '{hint[0]}'?" if hint else ""
            raise ld.err(
                f"{key}.{k}", None, f"unknown key (allowed: {', '.join(allowed)}){extra}"
            )
    if "name" not in item:
        raise ld.err(f"{key}.name", None, "is required")
    if tname == "design_vars":
        name = names(f"{key}.name", item["name"], names.inputs, "a study input")
        f = names.inputs[name][1]
    else:
        name = names(f"{key}.name", item["name"], names.outputs, "a study output")
        f = Field("quantity", "", units=names.outputs[name][0])
    entry = {"name": name}
    for bound in ("lower", "upper", "equals"):
        if bound in item:
            entry[bound] = ld.scalar(f"{key}.{bound}", item[bound], f)
    if tname == "design_vars" and not ("lower" in entry and "upper" in entry):
        raise ld.err(key, None, "a design variable needs both lower and upper")
    if tname == "constraints" and not (set(entry) & {"lower", "upper", "equals"}):
        raise ld.err(key, None, "a constraint needs lower, upper or equals")
    if "equals" in entry and ({"lower", "upper"} & set(entry)):
        raise ld.err(
            f"{key}.equals", item["equals"], "cannot be combined with lower or upper"
        )
    if "lower" in entry and "upper" in entry and entry["lower"] >= entry["upper"]:
        raise ld.err(f"{key}.upper", item["upper"], "must be greater than lower")
    return entry


def _driver_tables(ld, raw, data, where=None):
    """Validate [driver.factors], [[driver.design_vars]] and [[driver.constraints]] (or the
    top-level [[design_variables]] and [[constraints]]; ``where`` names their keys)."""
    where = where or {"design_vars": "driver.design_vars", "constraints": "driver.constraints",
                      "objective": "driver.objective"}
    names = _Names(ld, studies.get(data["case"]["study"]), data)
    out = {"factors": _factors(ld, raw, names), "design_vars": [], "constraints": []}
    dtype = data["driver"]["type"]
    for tname in ("design_vars", "constraints"):
        items = raw.get(tname, [])
        if not isinstance(items, list):
            raise ld.err(
                where[tname], items, f"must be an array of tables ([[{where[tname]}]])"
            )
        out[tname] = [_problem_entry(ld, f"{where[tname]}[{i}]", item, tname, names)
                      for i, item in enumerate(items)]

    if dtype == "doe" and not out["factors"]:
        raise ld.err("driver.factors", None, "driver.type = 'doe' needs at least one factor")
    if dtype in ("optimize", "dessqp"):
        if not out["design_vars"]:
            raise ld.err(
                where["design_vars"],
                None,
                f"driver.type = '{dtype}' needs at least one [[{where['design_vars']}]]",
            )
        obj = data["driver"]["objective"]
        names(where["objective"], obj, names.outputs, "a study output")
    return out


def schema_markdown():
    """Markdown tables of every key: name, type and allowed values, default, meaning."""
    lines = []

    def walk(prefix, sec):
        rows = []
        for k, spec in sec.items():
            if isinstance(spec, dict):
                continue
            d = spec.default_doc or (
                "required"
                if spec.default is REQUIRED
                else "see meaning"
                if spec.default is None
                else (
                    f"`{spec.default!r}`"
                    if not isinstance(spec.default, float) or not spec.units
                    else f"`{fmt_value(spec.default, spec.units, spec.shown_units or spec.units)}`"
                )
            )
            rows.append(f"| `{k}` | {spec.describe_bounds()} | {d} | {spec.doc} |")
        if rows:
            lines.extend(
                [
                    f"\n### `[{prefix}]`\n",
                    "| key | allowed | default | meaning |",
                    "|---|---|---|---|",
                    *rows,
                ]
            )
        for k, spec in sec.items():
            if isinstance(spec, dict):
                walk(f"{prefix}.{k}" if prefix else k, spec)

    walk("", SCHEMA)
    return "\n".join(lines)


def studies_markdown():
    """Markdown tables of each study's inputs (DOE factors, design variables) and outputs
    (objectives, constraints)."""
    lines = []
    for s in studies.all_studies():
        study = s.name
        lines += [
            f"\n### Study inputs (DOE factors and design variables) of the `{study}` study\n",
            "| name | case key |",
            "|---|---|",
        ]
        lines += [f"| `{n}` | `{key}` |" for n, (key, _) in s.inputs.items()]
        arrays = [n for n, (_, f) in s.inputs.items() if f.array]
        if arrays:
            names = ", ".join(f"`{a}`" for a in arrays)
            lines.append(f"\nArray inputs ({names}) can be design variables but not DOE factors.")
        lines += [
            f"\n### Study outputs (objectives and constraints) of the `{study}` study\n",
            "| name | SI units | meaning |",
            "|---|---|---|",
        ]
        lines += [f"| `{n}` | {u or '-'} | {d} |" for n, (u, d) in s.outputs.items()]
    return "\n".join(lines)


if __name__ == "__main__":  # python -m astpe_mdao.case  -> the generated tables of case-files.md
    print(schema_markdown())
    print("\n<!-- studies -->")
    print(studies_markdown())
