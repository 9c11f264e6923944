"""The campaign: a vehicle, a runway, an initial state and settings, and how to load them.

A campaign file composes sections.  Each section is given inline (a mapping) or as the path of
another YAML file, relative to the campaign file::

    name: nominal
    description: Table 1 of the paper, CPCS against Shuttle TAEM
    vehicle: ../vehicles/x37b_class/vehicle.yaml
    runway: ../runways/jeju_rwy06.yaml
    initial_state: common/initial_state_table1.yaml
    constraints: common/constraints.yaml
    success: {dx_max_m: 500.0}
    simulation: common/simulation.yaml
    guidance: common/guidance.yaml

``vehicle``, ``runway`` and ``initial_state`` are required; ``constraints``, ``success``,
``simulation`` and ``guidance`` default to the paper's values field by field.  ``dispersions``
(optional, inline or a file) holds the Monte Carlo dispersion table of
:mod:`taemcli.model.dispersions`; ``taem montecarlo`` needs it, the other commands ignore it.

What a file is, for :func:`load_any`: a top-level ``kind:`` key (one of :data:`KINDS`) says it
explicitly; without one the kind is the one whose field names the file's keys match best.
"""

from __future__ import annotations

import hashlib
import json
import os
from dataclasses import replace
from pathlib import Path
from typing import Any

from pydantic import Field, PrivateAttr, ValidationError

from taemcli.model.aero_tables import TABLE_ROLES, file_digest, load_aero_tables
from taemcli.model.base import ConfigModel, validate_document, validation_issues
from taemcli.model.dispersions import DispersionConfig
from taemcli.model.errors import ConfigError, ConfigIssue
from taemcli.model.guidance import GuidanceSettings
from taemcli.model.optimize_settings import OptimizeSettings
from taemcli.model.runway import RunwayConfig
from taemcli.model.settings import Constraints, SimulationSettings, SuccessCriteria
from taemcli.model.state import StateConfig
from taemcli.model.vehicle import VehicleConfig
from taemcli.model.yaml_io import YamlDocument, describe_kind, load_yaml


class Campaign(ConfigModel):
    """A fully resolved campaign (every section validated, every file path absolute).

    The files it was loaded from are kept in :attr:`source_path` and :attr:`section_files`;
    :attr:`config_hash` identifies its content.
    """

    name: str = Field(min_length=1, description="Campaign name.")
    description: str | None = Field(None, description="Free text.")
    vehicle: VehicleConfig
    runway: RunwayConfig
    initial_state: StateConfig
    constraints: Constraints = Field(default_factory=Constraints)
    success: SuccessCriteria = Field(default_factory=SuccessCriteria)
    simulation: SimulationSettings = Field(default_factory=SimulationSettings)
    guidance: GuidanceSettings = Field(default_factory=GuidanceSettings)
    dispersions: DispersionConfig | None = Field(None, description="Monte Carlo dispersion table (paper Table 2).")

    _source_path: Path | None = PrivateAttr(None)
    _section_files: tuple[tuple[str, Path], ...] = PrivateAttr(())

    @property
    def source_path(self) -> Path | None:
        """Absolute path of the campaign file (None for a campaign built in code)."""
        return self._source_path

    @property
    def section_files(self) -> dict[str, Path]:
        """Section name -> absolute path, for the sections given as file paths."""
        return dict(self._section_files)

    @property
    def source_files(self) -> tuple[Path, ...]:
        """Every file the campaign was read from: campaign, section files and aero tables."""
        files: list[Path] = [self._source_path] if self._source_path is not None else []
        files.extend(p for _, p in self._section_files)
        files.extend(self.vehicle.aero.paths())
        return tuple(dict.fromkeys(files))

    def canonical_json(self) -> str:
        """The resolved campaign as canonical JSON, without file paths.

        Returns
        -------
        str
            Sorted keys, no whitespace; the aero table paths are left out (their content is hashed
            by :attr:`config_hash` instead), so the text does not depend on where the files live.
        """
        payload = self.model_dump(mode="json", exclude={"vehicle": {"aero"}})
        return json.dumps(payload, sort_keys=True, separators=(",", ":"), allow_nan=False)

    @property
    def config_hash(self) -> str:
        """SHA-256 (hex) of :meth:`canonical_json` followed by the SHA-256 of each aero table's bytes.

        Two campaigns with the same content and the same table bytes have the same hash, wherever
        their files are and however the sections are split over files.
        """
        h = hashlib.sha256(self.canonical_json().encode("utf-8"))
        for role, path in zip(TABLE_ROLES, self.vehicle.aero.paths(), strict=True):
            h.update(f"\n{role}:{file_digest(path)}".encode())
        return h.hexdigest()


SECTIONS: dict[str, type[ConfigModel]] = {
    "vehicle": VehicleConfig,
    "runway": RunwayConfig,
    "initial_state": StateConfig,
    "constraints": Constraints,
    "success": SuccessCriteria,
    "simulation": SimulationSettings,
    "guidance": GuidanceSettings,
    "dispersions": DispersionConfig,
}
"""Campaign sections that may be given inline or as a file path, and their models."""

KINDS: dict[str, type[ConfigModel]] = {
    "campaign": Campaign,
    "vehicle": VehicleConfig,
    "runway": RunwayConfig,
    "state": StateConfig,
    "constraints": Constraints,
    "success": SuccessCriteria,
    "simulation": SimulationSettings,
    "guidance": GuidanceSettings,
    "dispersions": DispersionConfig,
    "optimize": OptimizeSettings,
}
"""File kinds :func:`load_any` knows, and their models (``optimize``: ``taem optimize --settings``)."""

_SECTION_KIND = {section: ("state" if section == "initial_state" else section) for section in SECTIONS}
_KIND_ALIASES = {"initial_state": "state"}


def kind_name(config: ConfigModel) -> str:
    """The :data:`KINDS` name of a configuration object (``"vehicle"`` for a VehicleConfig)."""
    for name, cls in KINDS.items():
        if type(config) is cls:
            return name
    raise TypeError(f"not a configuration file object: {type(config).__name__}")


def _strip_kind(doc: YamlDocument, expected: str | None) -> tuple[YamlDocument, str | None]:
    """Remove a top-level ``kind:`` key, checking it against ``expected`` when given."""
    if not isinstance(doc.data, dict) or "kind" not in doc.data:
        return doc, None
    raw = doc.data["kind"]
    kind = _KIND_ALIASES.get(raw, raw) if isinstance(raw, str) else None
    line = doc.line_of(("kind",))
    if kind is None or kind not in KINDS:
        allowed = ", ".join(KINDS)
        raise ConfigError.at(doc.path, line, "kind", f"must be one of {allowed}, got {raw!r}")
    if expected is not None and kind != expected:
        raise ConfigError.at(doc.path, line, "kind", f"this is a {kind!r} file, but it is used as a {expected!r} file")
    data = {k: v for k, v in doc.data.items() if k != "kind"}
    lines = {loc: n for loc, n in doc.lines.items() if loc[:1] != ("kind",)}
    return YamlDocument(doc.path, data, lines), str(kind)


def _key_hint(cls: type[ConfigModel]) -> list[str]:
    """The first few distinctive field names of a model."""
    return [f for f in cls.model_fields if f not in ("name", "description")][:3]


def detect_kind(doc: YamlDocument) -> str:
    """What a YAML document describes: its ``kind:`` key, else the best match of its keys.

    Parameters
    ----------
    doc : YamlDocument
        A document whose top level is a mapping.

    Returns
    -------
    str
        A key of :data:`KINDS`.

    Raises
    ------
    ConfigError
        Unknown ``kind``, or keys that match no kind (or two kinds equally).
    """
    _, kind = _strip_kind(doc, None)
    if kind is not None:
        return kind
    keys = {str(k) for k in doc.data} - {"name", "description"}
    scores = {name: len(keys & set(cls.model_fields)) for name, cls in KINDS.items()}
    best = max(scores.values())
    winners = [name for name, s in scores.items() if s == best]
    if best == 0 or len(winners) > 1:
        hints = "; ".join(f"{name}: {', '.join(_key_hint(cls))}, ..." for name, cls in KINDS.items())
        raise ConfigError.at(
            doc.path,
            doc.line_of(()),
            None,
            f"cannot tell what this file describes; add a top-level 'kind:' ({', '.join(KINDS)}) or use the keys "
            f"of one ({hints})",
        )
    return winners[0]


AERO_FIELDS: tuple[str, ...] = ("cx0_csv", "cz0_csv", "dcx_dsb_per_deg_csv", "dcz_dsb_per_deg_csv")
"""Fields of ``vehicle.aero``, in :data:`~taemcli.model.aero_tables.TABLE_ROLES` order."""


def _with_reference(exc: ConfigError, note: str) -> ConfigError:
    """The same error with a note on where the offending file is named."""
    return ConfigError(replace(i, message=f"{i.message} ({note})") for i in exc.issues)


def _check_aero(vehicle: VehicleConfig, doc: YamlDocument, prefix: tuple[str, ...]) -> None:
    """Load the vehicle's aero tables now, so that a bad table is reported at validation time, and check
    that the alpha limits lie inside the tables' alpha grid."""
    try:
        tables = load_aero_tables(vehicle.aero.paths())
    except ConfigError as exc:
        bad = exc.issues[0].file
        for field in AERO_FIELDS:
            if getattr(vehicle.aero, field) == bad:
                line = doc.line_of(("aero", field))
                dotted = ".".join((*prefix, "aero", field))
                raise _with_reference(exc, f"table named by {dotted} in {doc.path.name}:{line}") from None
        raise
    # the lookup holds edge values outside the grid: the alpha limits must stay inside it
    lo, hi = float(tables.alpha_grid_deg[0]), float(tables.alpha_grid_deg[-1])
    issues = []
    for field in ("alpha_min_deg", "alpha_max_deg"):
        value = float(getattr(vehicle.limits, field))
        if not lo <= value <= hi:
            issues.append(
                ConfigIssue(
                    doc.path,
                    doc.line_of(("limits", field)),
                    ".".join((*prefix, "limits", field)),
                    f"must lie inside the aero tables' alpha grid [{lo:g}, {hi:g}] deg, got {value:g}",
                )
            )
    if issues:
        raise ConfigError(issues)


def _validate_section(kind: str, doc: YamlDocument, prefix: tuple[str, ...]) -> ConfigModel:
    """Validate one section document (and, for a vehicle, its aero tables)."""
    obj = validate_document(KINDS[kind], doc, prefix)
    if isinstance(obj, VehicleConfig):
        _check_aero(obj, doc, prefix)
    return obj


def _section_document(camp: YamlDocument, key: str) -> tuple[YamlDocument, Path | None]:
    """The document of one campaign section, inline or from its own file."""
    value = camp.data[key]
    if isinstance(value, dict):
        return camp.sub(key), None
    line = camp.line_of((key,))
    if isinstance(value, str):
        ref = Path(os.path.normpath(camp.path.parent / Path(value).expanduser()))
        if not ref.is_file():
            raise ConfigError.at(
                camp.path,
                line,
                key,
                f"section file not found: {ref} (paths are relative to the folder of {camp.path.name})",
            )
        sub, _ = _strip_kind(load_yaml(ref), _SECTION_KIND[key])
        return sub, ref
    raise ConfigError.at(
        camp.path,
        line,
        key,
        f"must be a mapping of keys to values or the path of a YAML file (a string), got {describe_kind(value)}",
    )


def _campaign_from_document(doc: YamlDocument) -> Campaign:
    """Validate a campaign document, resolving its section files; all problems in one ConfigError."""
    issues: list[ConfigIssue] = []
    resolved: dict[str, Any] = {}
    files: list[tuple[str, Path]] = []
    failed: set[str] = set()
    for key in SECTIONS:
        if key not in doc.data or doc.data[key] is None:
            continue
        try:
            sub, ref = _section_document(doc, key)
            if ref is not None:
                files.append((key, ref))
            resolved[key] = _validate_section(_SECTION_KIND[key], sub, (key,))
        except ConfigError as exc:
            issues.extend(exc.issues)
            failed.add(key)
    top = {k: v for k, v in doc.data.items() if k not in SECTIONS}
    top.update(resolved)
    try:
        campaign = Campaign.model_validate(top, context={"base_dir": doc.path.parent})
    except ValidationError as exc:
        issues.extend(i for i in validation_issues(exc, Campaign, doc) if (i.field or "").split(".")[0] not in failed)
    if issues:
        raise ConfigError(issues)
    campaign._source_path = doc.path
    campaign._section_files = tuple(files)
    return campaign


def load_campaign(path: Path | str) -> Campaign:
    """Load and validate a campaign file with every section it names.

    Parameters
    ----------
    path : Path or str
        The campaign YAML file.

    Returns
    -------
    Campaign
        Frozen; knows its source files and its :attr:`~Campaign.config_hash`.

    Raises
    ------
    ConfigError
        Every problem found (file, line, field path, allowed values), including bad aero tables.
    """
    campaign = _load_document(load_yaml(path), "campaign")
    assert isinstance(campaign, Campaign)
    return campaign


def load_file(path: Path | str, kind: str) -> ConfigModel:
    """Load one YAML file of a given kind.

    Parameters
    ----------
    path : Path or str
        The file.
    kind : str
        A key of :data:`KINDS` (``"initial_state"`` is accepted for ``"state"``).

    Returns
    -------
    ConfigModel
        The validated object (a :class:`Campaign`, :class:`VehicleConfig`, ...).

    Raises
    ------
    ConfigError
        Any problem in the file or in the files it names.
    """
    kind = _KIND_ALIASES.get(kind, kind)
    if kind not in KINDS:
        raise ValueError(f"unknown kind {kind!r}; expected one of {', '.join(KINDS)}")
    return _load_document(load_yaml(path), kind)


def _load_document(doc: YamlDocument, kind: str) -> ConfigModel:
    """Validate a whole file's document as ``kind``; field paths start with the section name."""
    doc, _ = _strip_kind(doc, kind)
    if kind == "campaign":
        return _campaign_from_document(doc)
    prefix = "initial_state" if kind == "state" else kind
    return _validate_section(kind, doc, (prefix,))


def load_vehicle(path: Path | str) -> VehicleConfig:
    """Load a vehicle file and check its aero tables (see :func:`load_file`)."""
    obj = load_file(path, "vehicle")
    assert isinstance(obj, VehicleConfig)
    return obj


def load_runway(path: Path | str) -> RunwayConfig:
    """Load a runway file (see :func:`load_file`)."""
    obj = load_file(path, "runway")
    assert isinstance(obj, RunwayConfig)
    return obj


def load_any(path: Path | str) -> ConfigModel:
    """Detect what a YAML file describes (see :func:`detect_kind`) and validate it.

    Parameters
    ----------
    path : Path or str
        A campaign, vehicle, runway, state, constraints, success, simulation or guidance file.

    Returns
    -------
    ConfigModel
        The validated object; :func:`kind_name` tells its kind.

    Raises
    ------
    ConfigError
        The kind cannot be told, or the file (or a file it names) is invalid.
    """
    doc = load_yaml(path)
    return _load_document(doc, detect_kind(doc))
